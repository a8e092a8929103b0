// The articulated model's graph queries and its kinematics.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "mcpl/model/model.hpp"
#include "text.hpp"

namespace mcpl::model {
namespace {

// Values this close outside a limit (rounding in a caller's arithmetic) are taken as the limit.
constexpr double kLimitTolerance = 1e-9;

using detail::num;

}  // namespace

std::string_view to_string(JointType type) noexcept {
  switch (type) {
    case JointType::revolute: return "revolute";
    case JointType::continuous: return "continuous";
    case JointType::prismatic: return "prismatic";
    case JointType::fixed: return "fixed";
  }
  return "?";
}

double Edge::default_value() const noexcept {
  if (!movable()) return 0.0;
  if (!bounded() || (lower <= 0.0 && 0.0 <= upper)) return 0.0;
  return 0.5 * (lower + upper);
}

Eigen::Isometry3d Edge::relative_pose(double q) const {
  switch (type) {
    case JointType::fixed: return origin;
    case JointType::prismatic: return origin * Eigen::Translation3d(q * axis);
    case JointType::revolute:
    case JointType::continuous:
      return origin * Eigen::Translation3d(axis_point) * Eigen::AngleAxisd(q, axis) *
             Eigen::Translation3d(-axis_point);
  }
  return origin;
}

std::pair<Eigen::Isometry3d, Eigen::Isometry3d> Edge::limit_poses() const {
  return {relative_pose(lower), relative_pose(upper)};
}

std::string Edge::chain_text() const {
  std::string s;
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (i > 0) s += " -> ";
    s += chain[i];
  }
  return s;
}

std::optional<std::size_t> ArticulatedModel::find_part(std::string_view link) const {
  for (std::size_t i = 0; i < parts_.size(); ++i)
    if (parts_[i].name == link) return i;
  return std::nullopt;
}

std::optional<std::size_t> ArticulatedModel::find_edge(std::string_view joint) const {
  for (std::size_t i = 0; i < edges_.size(); ++i)
    if (edges_[i].name == joint) return i;
  return std::nullopt;
}

const Part& ArticulatedModel::part(std::string_view link) const {
  if (const auto i = find_part(link)) return parts_[*i];
  throw ModelError(source_.string(), "link '" + std::string(link) + "'", "is not a part of the model");
}

const Edge& ArticulatedModel::edge(std::string_view joint) const {
  if (const auto i = find_edge(joint)) return edges_[*i];
  throw ModelError(source_.string(), "joint '" + std::string(joint) + "'", "is not an edge of the model");
}

std::vector<std::size_t> ArticulatedModel::neighbours(std::size_t part) const {
  std::vector<std::size_t> out;
  if (part >= parts_.size()) return out;
  if (parts_[part].parent_edge) out.push_back(edges_[*parts_[part].parent_edge].parent);
  for (const auto& e : edges_)
    if (e.parent == part) out.push_back(e.child);
  return out;
}

std::size_t ArticulatedModel::triangle_count() const {
  std::size_t n = 0;
  for (const auto& p : parts_) n += p.triangle_count();
  return n;
}

JointConfiguration ArticulatedModel::default_configuration() const {
  JointConfiguration q;
  for (const auto& e : edges_)
    if (e.movable()) q.emplace(e.name, e.default_value());
  return q;
}

void ArticulatedModel::check_configuration(const JointConfiguration& q, const FkOptions& o) const {
  if (o.allow_unknown_joints) return;
  for (const auto& [name, value] : q) {
    const auto e = find_edge(name);
    if (e && edges_[*e].movable()) continue;
    if (e) throw ModelError(source_.string(), "joint '" + name + "'", "is a fixed joint: it takes no value");
    std::string known;
    for (const auto& edge : edges_)
      if (edge.movable()) known += (known.empty() ? "" : ", ") + edge.name;
    throw ModelError(source_.string(), "joint '" + name + "'",
                     "is not a movable joint of the model (movable joints: " +
                         (known.empty() ? std::string("none") : known) + ")");
  }
}

double ArticulatedModel::joint_value(std::size_t index, const JointConfiguration& q, const FkOptions& o) const {
  // A mimic chain longer than the number of edges is a cycle.
  std::size_t hops = 0;
  std::size_t at = index;
  double multiplier = 1.0, offset = 0.0;  // value(index) = multiplier * value(at) + offset
  std::string via;
  double v = 0.0;
  for (;;) {
    const Edge& e = edges_.at(at);
    if (!e.movable()) {
      v = 0.0;
      break;
    }
    if (const auto it = q.find(e.name); it != q.end()) {
      v = it->second;
      break;
    }
    if (e.mimic) {
      if (++hops > edges_.size())
        throw ModelError(source_.string(), "joint '" + edges_[index].name + "'", "mimic joints form a cycle");
      via = e.mimic->joint;
      offset += multiplier * e.mimic->offset;
      multiplier *= e.mimic->multiplier;
      if (const auto next = find_edge(e.mimic->joint)) {
        at = *next;
        continue;
      }
      if (const auto it = q.find(e.mimic->joint); it != q.end()) {
        v = it->second;  // the mimicked joint is not an edge (e.g. above the root) but has a value
      } else {
        v = 0.0;
      }
      break;
    }
    v = e.default_value();
    break;
  }
  const Edge& e = edges_[index];
  const double value = multiplier * v + offset;
  const std::string who = "joint '" + e.name + "'";
  const std::string from = via.empty() ? "" : " (mimicking joint '" + via + "')";
  if (!std::isfinite(value)) throw ModelError(source_.string(), who, "value " + num(value) + " is not finite" + from);
  if (!e.bounded() || !e.movable()) return value;
  if (value < e.lower - kLimitTolerance || value > e.upper + kLimitTolerance) {
    if (!o.clamp)
      throw ModelError(source_.string(), who,
                       "value " + num(value) + from + " is outside the limits [" + num(e.lower) + ", " +
                           num(e.upper) + "] (FkOptions::clamp clamps it instead)");
  }
  return std::clamp(value, e.lower, e.upper);
}

std::vector<Eigen::Isometry3d> ArticulatedModel::forward_kinematics(const JointConfiguration& q,
                                                                    const FkOptions& o) const {
  check_configuration(q, o);
  std::vector<Eigen::Isometry3d> poses(parts_.size(), Eigen::Isometry3d::Identity());
  // Edge e's parent precedes its child (depth-first order), so one pass suffices.
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const Edge& e = edges_[i];
    poses[e.child] = poses[e.parent] * e.relative_pose(joint_value(i, q, o));
  }
  return poses;
}

std::string ArticulatedModel::summary() const {
  std::ostringstream s;
  s << "object '" << name_ << "' (" << source_.string() << "): " << parts_.size() << " parts, "
    << edges_.size() << " edges, " << triangle_count() << " triangles\n";
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const Part& p = parts_[i];
    s << "  part " << i << " '" << p.name << "': " << p.triangle_count() << " triangles";
    if (p.source_triangles != p.triangle_count()) s << " (of " << p.source_triangles << ")";
    for (const auto& src : p.sources) s << ", " << src;
    s << "\n";
  }
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const Edge& e = edges_[i];
    s << "  edge " << i << " '" << e.name << "' " << to_string(e.type) << ": '" << parts_[e.parent].name
      << "' -> '" << parts_[e.child].name << "'";
    if (e.movable()) s << ", limits [" << num(e.lower) << ", " << num(e.upper) << "]";
    s << "\n";
  }
  for (const auto& w : warnings_) s << "  warning: " << w << "\n";
  return s.str();
}

}  // namespace mcpl::model
