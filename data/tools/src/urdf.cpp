#include "mcpl/datagen/urdf.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mcpl::datagen {

namespace {
void check_name(const std::string& what, const std::string& s) {
  const bool ok = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-' ||
           c == '/';
  });
  if (!ok) throw std::invalid_argument("urdf: " + what + " '" + s + "' must be a non-empty name of [A-Za-z0-9_.-/]");
}
void check_comment(const std::string& s) {
  if (s.find("--") != std::string::npos) throw std::invalid_argument("urdf: a comment must not contain '--'");
}
std::string trim_zeros(std::string s) {
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}
std::string vec(const Eigen::Vector3d& v, int decimals) {
  return format_fixed(v.x(), decimals) + " " + format_fixed(v.y(), decimals) + " " + format_fixed(v.z(), decimals);
}
std::string origin(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  return "<origin xyz=\"" + vec(xyz, 6) + "\" rpy=\"" + vec(rpy, 9) + "\"/>";
}
}  // namespace

std::string format_fixed(double v, int decimals) {
  if (!std::isfinite(v)) throw std::invalid_argument("urdf: a number is not finite");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc{}) throw std::invalid_argument("urdf: number out of range");
  return trim_zeros(std::string(buf, r.ptr));
}

std::string format_general(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("urdf: a number is not finite");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 7);
  if (r.ec != std::errc{}) throw std::invalid_argument("urdf: number out of range");
  std::string s(buf, r.ptr);
  return s == "-0" ? "0" : s;
}

std::string urdf_xml(const UrdfRobot& robot) {
  check_name("robot name", robot.name);
  check_comment(robot.comment);
  std::set<std::string> links;
  for (const auto& l : robot.links) {
    check_name("link name", l.name);
    check_name("mesh file name", l.mesh);
    check_name("material name", l.material);
    check_comment(l.comment);
    if (!links.insert(l.name).second) throw std::invalid_argument("urdf: link '" + l.name + "' is defined twice");
  }
  std::set<std::string> joints;
  for (const auto& j : robot.joints) {
    check_name("joint name", j.name);
    check_comment(j.comment);
    if (!joints.insert(j.name).second) throw std::invalid_argument("urdf: joint '" + j.name + "' is defined twice");
    for (const auto* end : {&j.parent, &j.child})
      if (!links.count(*end)) throw std::invalid_argument("urdf: joint '" + j.name + "' names unknown link '" + *end + "'");
    if (j.type != "fixed" && j.type != "revolute" && j.type != "continuous" && j.type != "prismatic")
      throw std::invalid_argument("urdf: joint '" + j.name + "' has unknown type '" + j.type + "'");
    if (j.type != "fixed" && !(j.axis.norm() > 0)) throw std::invalid_argument("urdf: joint '" + j.name + "' has a zero axis");
    if ((j.type == "revolute" || j.type == "prismatic") && !(j.lower <= j.upper))
      throw std::invalid_argument("urdf: joint '" + j.name + "' has inverted limits");
  }

  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n";
  if (!robot.comment.empty()) o << "<!-- " << robot.comment << " -->\n";
  o << "<robot name=\"" << robot.name << "\">\n";
  for (const auto& l : robot.links) {
    if (!l.comment.empty()) o << "  <!-- " << l.comment << " -->\n";
    o << "  <link name=\"" << l.name << "\">\n";
    if (l.inertial) {
      const auto& in = *l.inertial;
      const auto& I = in.inertia;
      o << "    <inertial>\n"
        << "      " << origin(in.centre, Eigen::Vector3d::Zero()) << "\n"
        << "      <mass value=\"" << format_general(in.mass) << "\"/>\n"
        << "      <inertia ixx=\"" << format_general(I(0, 0)) << "\" ixy=\"" << format_general(I(0, 1)) << "\" ixz=\""
        << format_general(I(0, 2)) << "\" iyy=\"" << format_general(I(1, 1)) << "\" iyz=\"" << format_general(I(1, 2))
        << "\" izz=\"" << format_general(I(2, 2)) << "\"/>\n"
        << "    </inertial>\n";
    }
    const std::string zero = origin(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    o << "    <visual>\n"
      << "      " << zero << "\n"
      << "      <geometry><mesh filename=\"" << l.mesh << "\"/></geometry>\n"
      << "      <material name=\"" << l.material << "\"><color rgba=\"" << format_fixed(l.rgba[0], 3) << " "
      << format_fixed(l.rgba[1], 3) << " " << format_fixed(l.rgba[2], 3) << " " << format_fixed(l.rgba[3], 3)
      << "\"/></material>\n"
      << "    </visual>\n";
    if (l.collision)
      o << "    <collision>\n"
        << "      " << zero << "\n"
        << "      <geometry><mesh filename=\"" << l.mesh << "\"/></geometry>\n"
        << "    </collision>\n";
    o << "  </link>\n";
  }
  for (const auto& j : robot.joints) {
    if (!j.comment.empty()) o << "  <!-- " << j.comment << " -->\n";
    o << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
      << "    <parent link=\"" << j.parent << "\"/>\n"
      << "    <child link=\"" << j.child << "\"/>\n"
      << "    " << origin(j.origin.xyz, j.origin.rpy) << "\n";
    if (j.type != "fixed") o << "    <axis xyz=\"" << vec(j.axis.normalized(), 9) << "\"/>\n";
    if (j.type == "revolute" || j.type == "prismatic")
      o << "    <limit lower=\"" << format_fixed(j.lower, 9) << "\" upper=\"" << format_fixed(j.upper, 9) << "\" effort=\""
        << format_fixed(j.effort, 6) << "\" velocity=\"" << format_fixed(j.velocity, 6) << "\"/>\n";
    else if (j.type == "continuous")
      o << "    <limit effort=\"" << format_fixed(j.effort, 6) << "\" velocity=\"" << format_fixed(j.velocity, 6) << "\"/>\n";
    o << "  </joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace mcpl::datagen
