// The pipeline's writers and readers on DDS, and the message conversions (mcpl/dds/messages.hpp).
#include "mcpl/dds/messages.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "hpe_msgs.h"

namespace mcpl::dds {

namespace {

using multiview::kJoints;

constexpr int kMaxTake = 64;  // samples taken per call

struct Qos {
  dds_qos_t* q = dds_create_qos();
  ~Qos() { dds_delete_qos(q); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos() = default;
};

// The skeletons' channel: lossless and bounded (participant.hpp).
void skeleton_qos(dds_qos_t* q, int queue) {
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_resource_limits(q, queue, 1, queue);
}

void calibration_qos(dds_qos_t* q) {
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
}

// The reader keeps every camera's calibration: one sample per writer.
void calibration_reader_qos(dds_qos_t* q) {
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
}

void people_qos(dds_qos_t* q) {
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
}

builtin_interfaces_msg_dds__Time_ time_of(double s) {
  builtin_interfaces_msg_dds__Time_ t;
  const double whole = std::floor(s);
  t.sec = static_cast<int32_t>(whole);
  t.nanosec = static_cast<uint32_t>(std::min(999999999.0, std::round((s - whole) * 1e9)));
  return t;
}

double seconds_of(const builtin_interfaces_msg_dds__Time_& t) { return static_cast<double>(t.sec) + static_cast<double>(t.nanosec) * 1e-9; }

template <class Seq, class T>
Seq view_of(std::vector<T>& v) {
  Seq s;
  s._maximum = static_cast<uint32_t>(v.size());
  s._length = static_cast<uint32_t>(v.size());
  s._buffer = v.data();
  s._release = false;
  return s;
}

Entity topic(Participant& p, const dds_topic_descriptor_t* d, const std::string& name) {
  return Entity(check(dds_create_topic(p.handle(), d, name.c_str(), nullptr, nullptr), "creating topic " + name));
}

// A writer or reader on `topic` with the QoS `set` makes.
template <class SetQos>
Entity endpoint(Participant& p, const Entity& topic, bool writer, SetQos set, const std::string& name) {
  Qos q;
  set(q.q);
  const dds_entity_t e = writer ? dds_create_writer(p.handle(), topic.get(), q.q, nullptr) : dds_create_reader(p.handle(), topic.get(), q.q, nullptr);
  return Entity(check(e, std::string(writer ? "creating the writer of " : "creating the reader of ") + name));
}

// Takes every sample waiting (loaned, returned after `each` has seen them): each(sample or
// nullptr for a change of state, its info).
template <class T, class Each>
void take_all(const Entity& reader, const std::string& name, Each each) {
  for (;;) {
    void* samples[kMaxTake] = {};
    dds_sample_info_t info[kMaxTake];
    const dds_return_t n = check(dds_take(reader.get(), samples, info, kMaxTake, kMaxTake), "taking from " + name);
    for (dds_return_t i = 0; i < n; ++i) each(info[i].valid_data ? static_cast<const T*>(samples[i]) : nullptr, info[i]);
    if (n > 0) dds_return_loan(reader.get(), samples, n);
    if (n < kMaxTake) break;
  }
}

int matched_publications(dds_entity_t reader) {
  dds_subscription_matched_status_t st;
  check(dds_get_subscription_matched_status(reader, &st), "reading a reader's matches");
  return static_cast<int>(st.current_count);
}

}  // namespace

// --- skeletons --------------------------------------------------------------------------------

SkeletonWriter::SkeletonWriter(Participant& p, const std::string& camera, int queue) : camera_(camera) {
  check_camera_name(camera);
  if (queue < 1) throw DdsError("dds: a skeleton queue holds at least 1 sample");
  topic_ = topic(p, &hpe_msgs_msg_dds__Slave__desc, slave_topic(camera));
  writer_ = endpoint(p, topic_, true, [queue](dds_qos_t* q) { skeleton_qos(q, queue); }, slave_topic(camera));
}

int SkeletonWriter::readers() const {
  dds_publication_matched_status_t st;
  check(dds_get_publication_matched_status(writer_.get(), &st), "reading a writer's matches");
  return static_cast<int>(st.current_count);
}

void SkeletonWriter::write(double stamp, const std::vector<multiview::Skeleton2d>& people) {
  // The message points into these vectors; DDS serialises it before write returns.
  std::vector<std::vector<float>> x(people.size()), y(people.size()), c(people.size());
  std::vector<hpe_msgs_msg_dds__Joints2d_> joints(people.size());
  for (std::size_t i = 0; i < people.size(); ++i) {
    for (const multiview::Keypoint& k : people[i].joints) {
      x[i].push_back(static_cast<float>(k.pixel.x()));
      y[i].push_back(static_cast<float>(k.pixel.y()));
      c[i].push_back(static_cast<float>(k.confidence));
    }
    joints[i].x = view_of<dds_sequence_float>(x[i]);
    joints[i].y = view_of<dds_sequence_float>(y[i]);
    joints[i].confidence = view_of<dds_sequence_float>(c[i]);
    joints[i].dim = kJoints;
  }
  std::string frame_id = camera_;
  hpe_msgs_msg_dds__Slave_ m;
  m.header.stamp = time_of(stamp);
  m.header.frame_id = frame_id.data();
  m.all_joints = view_of<dds_sequence_hpe_msgs_msg_dds__Joints2d_>(joints);
  m.skeletons_n = static_cast<int32_t>(people.size());
  check(dds_write(writer_.get(), &m), "writing to " + slave_topic(camera_) + " (the master's queue stayed full)");
}

SkeletonReader::SkeletonReader(Participant& p, const std::string& camera, int queue) : camera_(camera) {
  check_camera_name(camera);
  topic_ = topic(p, &hpe_msgs_msg_dds__Slave__desc, slave_topic(camera));
  reader_ = endpoint(p, topic_, false, [queue](dds_qos_t* q) { skeleton_qos(q, queue); }, slave_topic(camera));
}

int SkeletonReader::writers() const { return matched_publications(reader_.get()); }

std::vector<SkeletonMessage> SkeletonReader::take(WriterEnd& end, std::size_t& foreign, std::size_t& dropped) {
  std::vector<SkeletonMessage> out;
  end = WriterEnd::none;
  take_all<hpe_msgs_msg_dds__Slave_>(reader_, slave_topic(camera_), [&](const hpe_msgs_msg_dds__Slave_* m, const dds_sample_info_t& info) {
    if (!m) {
      // No data, a change of the instance's state: its writer disposed it (a clean end) or no
      // writer is left (the process died, its lease ran out).
      if (info.instance_state == DDS_NOT_ALIVE_DISPOSED_INSTANCE_STATE) end = WriterEnd::ended;
      else if (info.instance_state == DDS_NOT_ALIVE_NO_WRITERS_INSTANCE_STATE && end == WriterEnd::none) end = WriterEnd::gone;
      return;
    }
    if (!m->header.frame_id || camera_ != m->header.frame_id) {
      ++foreign;
      return;
    }
    SkeletonMessage s;
    s.camera = camera_;
    s.stamp = seconds_of(m->header.stamp);
    for (uint32_t k = 0; k < m->all_joints._length; ++k) {
      const hpe_msgs_msg_dds__Joints2d_& j = m->all_joints._buffer[k];
      multiview::Skeleton2d sk;
      const uint32_t dim = std::min({j.x._length, j.y._length, j.confidence._length, static_cast<uint32_t>(kJoints)});
      double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
      for (uint32_t q = 0; q < dim; ++q) {
        multiview::Keypoint& kp = sk.joints[q];
        kp.pixel = Eigen::Vector2d(j.x._buffer[q], j.y._buffer[q]);
        kp.confidence = j.confidence._buffer[q];
        if (!std::isfinite(kp.pixel.x()) || !std::isfinite(kp.pixel.y()) || !std::isfinite(kp.confidence)) {
          kp = {};
          ++dropped;
        }
        if (kp.confidence > 0) {
          x0 = std::min(x0, kp.pixel.x());
          y0 = std::min(y0, kp.pixel.y());
          x1 = std::max(x1, kp.pixel.x());
          y1 = std::max(y1, kp.pixel.y());
        }
      }
      if (x1 >= x0) sk.box = Eigen::Vector4d(x0, y0, x1, y1);
      s.people.push_back(sk);
    }
    out.push_back(std::move(s));
  });
  return out;
}

SkeletonWriterWatch::SkeletonWriterWatch(Participant& p)
    : reader_(check(dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr), "reading DDS's publications")) {}

std::vector<std::string> SkeletonWriterWatch::take() {
  std::vector<std::string> out;
  const std::string prefix = slave_topic("");
  take_all<dds_builtintopic_endpoint_t>(reader_, "DDS's publications", [&](const dds_builtintopic_endpoint_t* e, const dds_sample_info_t&) {
    const std::string topic_name = e && e->topic_name ? e->topic_name : "";
    if (topic_name.rfind(prefix, 0) == 0) out.push_back(topic_name.substr(prefix.size()));
  });
  return out;
}

// --- calibration ------------------------------------------------------------------------------

CalibrationWriter::CalibrationWriter(Participant& p) {
  topic_ = topic(p, &hpe_msgs_msg_dds__Calibration__desc, kCalibrationTopic);
  writer_ = endpoint(p, topic_, true, calibration_qos, kCalibrationTopic);
}

void CalibrationWriter::write(const multiview::Camera& c) {
  check_camera_name(c.name);
  const Eigen::Matrix3d to_world = c.R.transpose();
  const Eigen::Quaterniond q(to_world);
  const Eigen::Vector3d centre = c.centre() / 1000.0;
  std::vector<double> K(9), d(c.distortion.begin(), c.distortion.end());
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) K[static_cast<std::size_t>(3 * r + k)] = c.K(r, k);
  std::string world = "world", name = c.name;
  hpe_msgs_msg_dds__Calibration_ m;
  m.frame.header.stamp = time_of(0);
  m.frame.header.frame_id = world.data();
  m.frame.child_frame_id = name.data();
  m.frame.transform.translation = {centre.x(), centre.y(), centre.z()};
  m.frame.transform.rotation = {q.x(), q.y(), q.z(), q.w()};
  m.intrinsic_params.camera_matrix = view_of<dds_sequence_double>(K);
  m.intrinsic_params.distortion_coefficients = view_of<dds_sequence_double>(d);
  check(dds_write(writer_.get(), &m), std::string("writing to ") + kCalibrationTopic);
}

multiview::Camera camera_of_pose(const std::string& name, const double translation_m[3], const double rotation_xyzw[4], const std::vector<double>& K,
                                 const std::vector<double>& distortion) {
  const std::string where = "calibration of camera '" + name + "': ";
  check_camera_name(name);
  if (K.size() != 9) throw DdsError("dds: " + where + "camera_matrix holds " + std::to_string(K.size()) + " values, not 9");
  if (distortion.size() > 5) throw DdsError("dds: " + where + "distortion_coefficients holds more than 5 values");
  Eigen::Quaterniond q(rotation_xyzw[3], rotation_xyzw[0], rotation_xyzw[1], rotation_xyzw[2]);
  const double norm = q.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1) > 1e-3) throw DdsError("dds: " + where + "the rotation is not a unit quaternion");
  multiview::Camera c;
  c.name = name;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.K(r, k) = K[static_cast<std::size_t>(3 * r + k)];
  for (std::size_t k = 0; k < distortion.size(); ++k) c.distortion[k] = distortion[k];
  c.R = q.normalized().toRotationMatrix().transpose();
  const Eigen::Vector3d centre(translation_m[0] * 1000.0, translation_m[1] * 1000.0, translation_m[2] * 1000.0);
  c.t = -c.R * centre;
  if (const std::string why = multiview::camera_problem(c); !why.empty()) throw DdsError("dds: " + where + why);
  return c;
}

CalibrationReader::CalibrationReader(Participant& p) {
  topic_ = topic(p, &hpe_msgs_msg_dds__Calibration__desc, kCalibrationTopic);
  reader_ = endpoint(p, topic_, false, calibration_reader_qos, kCalibrationTopic);
}

std::vector<CalibrationMessage> CalibrationReader::take() {
  std::vector<CalibrationMessage> out;
  take_all<hpe_msgs_msg_dds__Calibration_>(reader_, kCalibrationTopic, [&out](const hpe_msgs_msg_dds__Calibration_* m, const dds_sample_info_t&) {
    if (!m) return;
    CalibrationMessage c;
    c.name = m->frame.child_frame_id ? m->frame.child_frame_id : "";
    try {
      const auto& tr = m->frame.transform;
      const double t[3] = {tr.translation.x, tr.translation.y, tr.translation.z};
      const double r[4] = {tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w};
      const auto& ip = m->intrinsic_params;
      c.camera = camera_of_pose(c.name, t, r, std::vector<double>(ip.camera_matrix._buffer, ip.camera_matrix._buffer + ip.camera_matrix._length),
                                std::vector<double>(ip.distortion_coefficients._buffer, ip.distortion_coefficients._buffer + ip.distortion_coefficients._length));
    } catch (const DdsError& e) {
      c.problem = e.what();
    }
    out.push_back(std::move(c));
  });
  return out;
}

// --- the master's people ----------------------------------------------------------------------

PeopleWriter::PeopleWriter(Participant& p) {
  topic_ = topic(p, &geometry_msgs_msg_dds__PoseArray__desc, kPeopleTopic);
  writer_ = endpoint(p, topic_, true, people_qos, kPeopleTopic);
}

void PeopleWriter::write(double stamp, const std::vector<multiview::Person3d>& people) {
  std::vector<geometry_msgs_msg_dds__Pose_> poses;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const multiview::Person3d& p : people)
    for (const auto& j : p.joints) {
      geometry_msgs_msg_dds__Pose_ pose;
      pose.position = j ? geometry_msgs_msg_dds__Point_{j->x() / 1000, j->y() / 1000, j->z() / 1000} : geometry_msgs_msg_dds__Point_{nan, nan, nan};
      pose.orientation = {0, 0, 0, 1};
      poses.push_back(pose);
    }
  std::string world = "world";
  geometry_msgs_msg_dds__PoseArray_ m;
  m.header.stamp = time_of(stamp);
  m.header.frame_id = world.data();
  m.poses = view_of<dds_sequence_geometry_msgs_msg_dds__Pose_>(poses);
  check(dds_write(writer_.get(), &m), std::string("writing to ") + kPeopleTopic);
}

PeopleReader::PeopleReader(Participant& p) {
  topic_ = topic(p, &geometry_msgs_msg_dds__PoseArray__desc, kPeopleTopic);
  reader_ = endpoint(p, topic_, false, people_qos, kPeopleTopic);
}

std::vector<std::pair<double, std::vector<multiview::Person3d>>> PeopleReader::take() {
  std::vector<std::pair<double, std::vector<multiview::Person3d>>> out;
  take_all<geometry_msgs_msg_dds__PoseArray_>(reader_, kPeopleTopic, [&out](const geometry_msgs_msg_dds__PoseArray_* m, const dds_sample_info_t&) {
    if (!m) return;
    std::vector<multiview::Person3d> people(m->poses._length / kJoints);
    for (std::size_t k = 0; k < people.size() * kJoints; ++k) {
      const auto& pos = m->poses._buffer[k].position;
      if (std::isfinite(pos.x)) people[k / kJoints].joints[k % kJoints] = Eigen::Vector3d(pos.x * 1000, pos.y * 1000, pos.z * 1000);
    }
    out.emplace_back(seconds_of(m->header.stamp), std::move(people));
  });
  return out;
}

}  // namespace mcpl::dds
