// The master's frame sets (mcpl/hpe/master.hpp).
#include "mcpl/hpe/master.hpp"

#include <algorithm>
#include <limits>

#include <nlohmann/json.hpp>

namespace mcpl::hpe {

using multiview::kJoints;

Master::Master(std::vector<multiview::Camera> cameras, MasterOptions o)
    : cameras_(std::make_shared<const std::vector<multiview::Camera>>(std::move(cameras))), o_(o) {
  if (!(o_.window_s > 0)) throw std::invalid_argument("hpe master: the synchronisation window must be positive");
  if (!(o_.smoothing >= 0 && o_.smoothing < 1)) throw std::invalid_argument("hpe master: the smoothing must lie in [0, 1)");
}

int Master::add_camera(const multiview::Camera& c) {
  // A new list: the sets already on their way keep the one they were made with.
  auto next = std::make_shared<std::vector<multiview::Camera>>(*cameras_);
  int at = -1;
  for (std::size_t i = 0; i < next->size(); ++i)
    if ((*next)[i].name == c.name) {
      (*next)[i] = c;  // a camera that starts again may bring a new calibration
      at = static_cast<int>(i);
    }
  if (at < 0) {
    next->push_back(c);
    at = static_cast<int>(next->size()) - 1;
  }
  cameras_ = std::move(next);
  return at;
}

MasterStats Master::stats() const {
  MasterStats s = selected_;
  s.people = followed_.people;
  s.unmatched = followed_.unmatched;
  s.duplicates = followed_.duplicates;
  return s;
}

FrameSet Master::step(long frame, const std::vector<Detection>& views) {
  FrameSet f = select(frame, views);
  triangulate(f, *cameras_, o_);
  follow(f);
  return f;
}

void Master::triangulate(FrameSet& f, const std::vector<multiview::Camera>& cameras, const MasterOptions& o) {
  f.reconstruction = multiview::reconstruct(cameras, f.views, o.reconstruction);
}

namespace {

double mean_distance(const multiview::Person3d& a, const multiview::Person3d& b) {
  double sum = 0;
  int n = 0;
  for (int k = 0; k < kJoints; ++k)
    if (a.joints[static_cast<std::size_t>(k)] && b.joints[static_cast<std::size_t>(k)]) {
      sum += (*a.joints[static_cast<std::size_t>(k)] - *b.joints[static_cast<std::size_t>(k)]).norm();
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::infinity();
}

}  // namespace

FrameSet Master::select(long frame, const std::vector<Detection>& views) {
  FrameSet f;
  f.frame = frame;
  ++selected_.frame_sets;
  double newest = -std::numeric_limits<double>::infinity();
  for (const Detection& d : views) newest = std::max(newest, d.stamp);
  f.stamp = views.empty() ? 0 : newest;
  std::vector<multiview::CameraView> cv;
  for (const Detection& d : views) {
    ++selected_.views;
    const auto last = last_stamp_.find(d.camera);
    if (last != last_stamp_.end() && d.stamp < last->second) {
      ++selected_.backwards;
      f.backwards.push_back(d.camera);
      continue;
    }
    last_stamp_[d.camera] = d.stamp;
    if (d.stamp < newest - o_.window_s) {
      ++selected_.stale;
      f.stale.push_back(d.camera);
      continue;
    }
    f.used.push_back(d.camera);
    ++selected_.views_per_camera[d.camera];
    cv.push_back({d.camera_index, d.people});
  }
  f.views = std::move(cv);
  return f;
}

void Master::follow(FrameSet& f) {
  followed_.unmatched += static_cast<std::size_t>(f.reconstruction.unmatched);
  followed_.duplicates += static_cast<std::size_t>(f.reconstruction.duplicates);
  followed_.people += f.reconstruction.people.size();
  // Follow the people: each takes the id of the nearest person of the last set (closest pairs
  // first), or a new one.
  struct Pair {
    double d;
    std::size_t p, t;
  };
  std::vector<Pair> pairs;
  for (std::size_t p = 0; p < f.reconstruction.people.size(); ++p)
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const double d = mean_distance(f.reconstruction.people[p], tracks_[t].person);
      if (d < o_.follow_mm) pairs.push_back({d, p, t});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  f.ids.assign(f.reconstruction.people.size(), -1);
  std::vector<bool> taken(tracks_.size(), false);
  for (const Pair& pr : pairs) {
    if (f.ids[pr.p] >= 0 || taken[pr.t]) continue;
    f.ids[pr.p] = tracks_[pr.t].id;
    taken[pr.t] = true;
    if (o_.smoothing > 0) {
      multiview::Person3d& now = f.reconstruction.people[pr.p];
      const multiview::Person3d& before = tracks_[pr.t].person;
      for (int k = 0; k < kJoints; ++k) {
        auto& j = now.joints[static_cast<std::size_t>(k)];
        const auto& b = before.joints[static_cast<std::size_t>(k)];
        if (j && b) *j = o_.smoothing * *b + (1 - o_.smoothing) * *j;
      }
    }
  }
  std::vector<Track> next;
  for (std::size_t p = 0; p < f.reconstruction.people.size(); ++p) {
    if (f.ids[p] < 0) f.ids[p] = next_id_++;
    next.push_back({f.ids[p], f.reconstruction.people[p]});
  }
  tracks_ = std::move(next);
}

std::string frame_set_json(const FrameSet& f, const std::vector<multiview::Camera>& cameras) {
  nlohmann::json j;
  j["frame"] = f.frame;
  j["stamp"] = f.stamp;
  j["people"] = nlohmann::json::array();
  for (std::size_t p = 0; p < f.reconstruction.people.size(); ++p) {
    const multiview::Person3d& person = f.reconstruction.people[p];
    nlohmann::json pj;
    pj["id"] = f.ids[p];
    pj["joints"] = nlohmann::json::array();
    pj["cameras"] = nlohmann::json::array();
    pj["reprojection_px"] = nlohmann::json::array();
    pj["confidence"] = nlohmann::json::array();
    pj["mm_per_px"] = nlohmann::json::array();
    for (int k = 0; k < kJoints; ++k) {
      const auto& x = person.joints[static_cast<std::size_t>(k)];
      if (x) {
        pj["joints"].push_back({(*x).x(), (*x).y(), (*x).z()});
        nlohmann::json names = nlohmann::json::array();
        for (int c : person.cameras[static_cast<std::size_t>(k)]) names.push_back(cameras[static_cast<std::size_t>(c)].name);
        pj["cameras"].push_back(names);
        pj["reprojection_px"].push_back(person.reprojection_px[static_cast<std::size_t>(k)]);
        pj["mm_per_px"].push_back(person.mm_per_px[static_cast<std::size_t>(k)]);
      } else {
        pj["joints"].push_back(nullptr);
        pj["cameras"].push_back(nlohmann::json::array());
        pj["reprojection_px"].push_back(nullptr);
        pj["mm_per_px"].push_back(nullptr);
      }
      pj["confidence"].push_back(f.reconstruction.confidence[p][static_cast<std::size_t>(k)]);
    }
    j["people"].push_back(pj);
  }
  j["cameras_used"] = f.used;
  j["stale"] = f.stale;
  j["backwards"] = f.backwards;
  j["unmatched"] = f.reconstruction.unmatched;
  return j.dump();
}

}  // namespace mcpl::hpe
