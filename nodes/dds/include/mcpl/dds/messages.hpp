#pragma once
// The pipeline's writers and readers on DDS (topics and QoS: participant.hpp), with the
// conversions between the messages (idl/hpe_msgs.idl) and our cameras and skeletons:
//   Slave_        header.stamp = the frame's capture time, header.frame_id = the camera's name;
//                 per person a Joints2d_ of 17 COCO joints (x, y in the camera's own, distorted,
//                 pixels; confidence 0 for a joint not seen), dim = 17;
//   Calibration_  frame.child_frame_id = the camera, frame.header.frame_id = "world"; the
//                 transform is the camera's pose in the world as tf has it (translation = the
//                 camera's centre in metres, rotation = camera to world); K row-major; k1 k2 p1 p2 k3;
//   PoseArray_    header as Slave_'s (frame_id "world"); 17 poses per person, positions in
//                 metres, NaN for a missing joint, orientation the identity.
#include <optional>
#include <string>
#include <vector>

#include "mcpl/dds/participant.hpp"
#include "mcpl/multiview/camera.hpp"
#include "mcpl/multiview/skeleton.hpp"

namespace mcpl::dds {

// A camera's message, as read.
struct SkeletonMessage {
  std::string camera;  // header.frame_id
  double stamp = 0;
  std::vector<multiview::Skeleton2d> people;
};

class SkeletonWriter {
 public:
  // `queue`: the samples writer and reader may hold (the channel's depth).
  SkeletonWriter(Participant& p, const std::string& camera, int queue);
  // Blocks while the reader's queue is full (backpressure); throws DdsError when it stays full
  // for `max_blocking_s` or the write fails.
  void write(double stamp, const std::vector<multiview::Skeleton2d>& people);
  // Readers matched now.
  int readers() const;
  const std::string& camera() const { return camera_; }

 private:
  std::string camera_;
  Entity topic_, writer_;
};

// What a reader learnt of the writers on its topic since it last looked.
enum class WriterEnd { none, ended, gone };  // ended: disposed at a clean exit; gone: no writer left (died)

class SkeletonReader {
 public:
  SkeletonReader(Participant& p, const std::string& camera, int queue);
  // The messages that arrived, in order. `end` tells whether the writer ended or went away
  // after them. Messages whose frame_id is not this reader's camera are counted in `foreign`
  // and dropped; keypoints that are not finite are counted in `dropped` and left out
  // (confidence 0).
  std::vector<SkeletonMessage> take(WriterEnd& end, std::size_t& foreign, std::size_t& dropped);
  int writers() const;
  dds_entity_t handle() const { return reader_.get(); }

 private:
  std::string camera_;
  Entity topic_, reader_;
};

// The cameras that publish skeletons, from DDS's own discovery data (the built-in publication
// topic): how a master sees a camera that never sent a calibration.
class SkeletonWriterWatch {
 public:
  explicit SkeletonWriterWatch(Participant& p);
  // The cameras of the skeleton writers discovered since the last call.
  std::vector<std::string> take();

 private:
  Entity reader_;
};

class CalibrationWriter {
 public:
  explicit CalibrationWriter(Participant& p);
  void write(const multiview::Camera& c);

 private:
  Entity topic_, writer_;
};

// A calibration as read: the camera, or why it cannot be used.
struct CalibrationMessage {
  std::optional<multiview::Camera> camera;
  std::string name, problem;
};

class CalibrationReader {
 public:
  explicit CalibrationReader(Participant& p);
  std::vector<CalibrationMessage> take();
  dds_entity_t handle() const { return reader_.get(); }

 private:
  Entity topic_, reader_;
};

class PeopleWriter {
 public:
  explicit PeopleWriter(Participant& p);
  void write(double stamp, const std::vector<multiview::Person3d>& people);

 private:
  Entity topic_, writer_;
};

// A reader of the master's output (tests, viewers): per sample, the people's joints in mm.
class PeopleReader {
 public:
  explicit PeopleReader(Participant& p);
  // Each message: its stamp and 17 joints per person (none: missing).
  std::vector<std::pair<double, std::vector<multiview::Person3d>>> take();

 private:
  Entity topic_, reader_;
};

// The camera from a calibration message's fields (what CalibrationReader uses; tested alone).
// Throws DdsError naming the camera and the field when the message cannot be a camera.
multiview::Camera camera_of_pose(const std::string& name, const double translation_m[3], const double rotation_xyzw[4],
                                 const std::vector<double>& K, const std::vector<double>& distortion);

}  // namespace mcpl::dds
