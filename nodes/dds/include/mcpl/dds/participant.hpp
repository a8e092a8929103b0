#pragma once
// A DDS domain participant (Eclipse Cyclone DDS) and the topics of the human-pose pipeline,
// named as ROS 2 names its topics on DDS ("rt/" + the ROS topic):
//
//   rt/slave_<camera>   hpe_msgs::msg::dds_::Slave_         a camera's 2D skeletons per frame
//   rt/hpe/calibration  hpe_msgs::msg::dds_::Calibration_   each camera's calibration (latched)
//   rt/hpe/people3d     geometry_msgs::msg::dds_::PoseArray_ the master's 3D joints per frame set
//
// and their QoS, which is the choice the Kahn model makes for each channel:
//   skeletons    reliable, KEEP_ALL, at most `queue` samples held by reader and writer: lossless
//                and bounded, so a master that falls behind blocks the camera's write (the
//                backpressure of a Kahn channel), and every frame of a recording is triangulated;
//   calibration  reliable, transient-local, KEEP_LAST(1): a master that starts late, or starts
//                again, still gets every camera's calibration (the seed's service, as a latched topic);
//   people3d     best-effort, KEEP_LAST(1): a viewer wants the newest frame set, and the master
//                must never wait for a viewer.
#include <chrono>
#include <stdexcept>
#include <string>

#include <dds/dds.h>

namespace mcpl::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  int domain = 0;
  // One machine: the loopback interface only, no multicast, discovery by unicast to 127.0.0.1
  // (what the tests and the demo use). false: Cyclone's own configuration ($CYCLONEDDS_URI, or
  // its defaults: every interface, multicast discovery), to run cameras on other machines.
  bool loopback = true;
};

// A DDS entity owned: deleted with its owner (and with it what DDS made from it), moved, never
// copied. Declare an endpoint after its topic, so that it goes first.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t h) : h_(h) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : h_(o.h_) { o.h_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = o.h_;
      o.h_ = 0;
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const { return h_; }

 private:
  void reset() {
    if (h_ > 0) dds_delete(h_);
    h_ = 0;
  }
  dds_entity_t h_ = 0;
};

// The configuration XML of a loopback-only domain.
std::string loopback_config();

class Participant {
 public:
  explicit Participant(const ParticipantOptions& o);
  dds_entity_t handle() const { return participant_.get(); }
  int domain() const { return domain_; }

 private:
  // Deleting the participant deletes its readers and writers: a writer's end disposes its
  // instance, which is how the other side tells a camera that ended from one that died.
  Entity domain_handle_, participant_;
  int domain_ = 0;
};

constexpr const char* kCalibrationTopic = "rt/hpe/calibration";
constexpr const char* kPeopleTopic = "rt/hpe/people3d";
std::string slave_topic(const std::string& camera);  // "rt/slave_" + camera
// A camera name must make a topic name: letters, digits and '_' (throws DdsError otherwise).
void check_camera_name(const std::string& camera);

// Throws DdsError naming `what` when rc is a DDS error code; returns rc.
dds_return_t check(dds_return_t rc, const std::string& what);

}  // namespace mcpl::dds
