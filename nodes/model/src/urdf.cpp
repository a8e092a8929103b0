// URDF -> ArticulatedModel: the XML pre-pass (line numbers, non-finite numbers, material colours,
// document order), urdfdom's parse with its console output captured, and the contraction of the
// link tree into the parts-and-edges graph. See docs/model.md.
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>
#include <system_error>

#include "mcpl/model/model.hpp"
#include "text.hpp"

namespace mcpl::model {
namespace fs = std::filesystem;
namespace {

// XML is text: a NUL byte or a malformed UTF-8 sequence is refused before the XML parser sees it,
// naming the line. TinyXML (under urdfdom and our pre-pass) steps over a UTF-8 sequence by its
// lead byte's length, so a lead byte at the end of the text walks it past the terminator
// (found by fuzzing: a heap read past the buffer).
void check_utf8(const std::string& text, const std::string& file) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    if (c == 0) throw ModelError(file, "", "not XML text: a NUL byte", line);
    const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (n == 0 || i + n > text.size()) throw ModelError(file, "", "not UTF-8 text: a malformed byte sequence", line);
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) throw ModelError(file, "", "not UTF-8 text: a malformed byte sequence", line);
    i += n;
  }
}

std::string named(std::string_view kind, std::string_view name) {
  return std::string(kind) + " '" + std::string(name) + "'";
}

using detail::num;

std::vector<std::string_view> tokens(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (i < text.size()) {
    while (i < text.size() && space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !space(text[i])) ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

// "" when every token of text is a finite number, else what is wrong with the first bad one.
std::string bad_number(std::string_view text) {
  for (const std::string_view tok : tokens(text)) {
    std::string_view t = tok;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    const std::string q = detail::cat("'", tok, "'");
    if (ec == std::errc::result_out_of_range) return q + " is out of the range of a double";
    if (ec != std::errc{} || ptr != t.data() + t.size()) return q + " is not a number";
    if (!std::isfinite(v)) return q + " is not a finite number (NaN and infinity are not allowed)";
  }
  return {};
}

std::optional<Eigen::Vector4d> parse_rgba(const char* text) {
  if (text == nullptr) return std::nullopt;
  const auto toks = tokens(text);
  if (toks.size() != 4 || !bad_number(text).empty()) return std::nullopt;
  Eigen::Vector4d c;
  for (int i = 0; i < 4; ++i) {
    std::string_view t = toks[static_cast<std::size_t>(i)];
    if (t.front() == '+') t.remove_prefix(1);
    std::from_chars(t.data(), t.data() + t.size(), c[i]);
  }
  return c;
}

// Numeric attributes of URDF elements, checked for NaN and infinity before urdfdom sees them
// (urdfdom rejects some with a message that names no element, and drops a visual with a bad
// mesh scale without failing).
const std::map<std::string, std::vector<const char*>, std::less<>>& numeric_attributes() {
  static const std::map<std::string, std::vector<const char*>, std::less<>> table = {
      {"origin", {"xyz", "rpy"}},
      {"axis", {"xyz"}},
      {"mesh", {"scale"}},
      {"box", {"size"}},
      {"cylinder", {"radius", "length"}},
      {"sphere", {"radius"}},
      {"limit", {"lower", "upper", "effort", "velocity"}},
      {"color", {"rgba"}},
      {"mimic", {"multiplier", "offset"}},
      {"dynamics", {"damping", "friction"}},
      {"safety_controller", {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"}},
      {"calibration", {"rising", "falling"}},
      {"mass", {"value"}},
      {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}}};
  return table;
}

}  // namespace
// What the pre-pass learns from the XML that urdfdom does not keep. Named, not anonymous: a
// class outside this file's anonymous namespace holds one (a unity build puts several files in
// one translation unit, where that is an error).
namespace urdf_prepass {
struct XmlInfo {
  std::string robot_name;
  std::map<std::string, int, std::less<>> joint_order;  // document position
  std::map<std::string, int, std::less<>> joint_line;
  std::map<std::string, int, std::less<>> link_line;
  // Per link, per <visual> in document order: the colour its material gives, if any.
  std::map<std::string, std::vector<std::optional<Eigen::Vector4d>>, std::less<>> visual_rgba;
};
}  // namespace urdf_prepass
namespace {
using urdf_prepass::XmlInfo;

// The last <link name=...> or <joint name=...> opened before (row, col), for XML errors.
std::string element_near(const std::string& xml, int row, int col) {
  if (row <= 0) return {};
  std::size_t offset = 0;
  for (int r = 1; r < row && offset < xml.size(); ++r) {
    const std::size_t nl = xml.find('\n', offset);
    if (nl == std::string::npos) break;
    offset = nl + 1;
  }
  offset = std::min(xml.size(), offset + static_cast<std::size_t>(std::max(col, 0)));
  const std::string_view prefix = std::string_view(xml).substr(0, offset);
  std::size_t best = std::string_view::npos;
  std::string kind;
  for (const char* tag : {"link", "joint"}) {
    std::size_t last = std::string_view::npos;
    for (std::size_t at = detail::find_open_tag(prefix, tag); at != std::string_view::npos;
         at = detail::find_open_tag(prefix, tag, at + 1))
      last = at;
    if (last != std::string_view::npos && (best == std::string_view::npos || last > best)) {
      best = last;
      kind = tag;
    }
  }
  if (best == std::string_view::npos) return {};
  const auto name = detail::attribute_of_tag(prefix, best, "name");
  return name ? "near " + named(kind, *name) : std::string{};
}

void check_numbers(const TiXmlElement& parent, const std::string& file, const std::string& owner,
                   const std::string& path) {
  for (const TiXmlElement* e = parent.FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string& tag = e->ValueStr();
    const std::string where = path.empty() ? tag : path + "/" + tag;
    const auto& table = numeric_attributes();
    if (const auto it = table.find(tag); it != table.end()) {
      for (const char* attr : it->second) {
        const char* value = e->Attribute(attr);
        if (value == nullptr) continue;
        if (const std::string bad = bad_number(value); !bad.empty())
          throw ModelError(file, owner, where + " " + attr + "=\"" + value + "\": " + bad, e->Row());
      }
    }
    check_numbers(*e, file, owner, where);
  }
}

XmlInfo prescan(const std::string& xml, const std::string& file) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    const int row = doc.ErrorRow(), col = doc.ErrorCol();
    std::string what = std::string("malformed XML: ") + doc.ErrorDesc();
    if (row > 0) what += " (column " + std::to_string(col) + ")";
    throw ModelError(file, element_near(xml, row, col), what, row);
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr) throw ModelError(file, "", "not a URDF: the XML has no element");
  if (robot->ValueStr() != "robot")
    throw ModelError(file, "<" + robot->ValueStr() + ">",
                     "not a URDF: the root element is <" + robot->ValueStr() + ">, not <robot>",
                     robot->Row());
  XmlInfo info;
  if (const char* n = robot->Attribute("name")) info.robot_name = n;

  // Named materials: the top-level ones, and those defined inline with a colour.
  std::map<std::string, Eigen::Vector4d, std::less<>> materials;
  auto note_material = [&](const TiXmlElement& m) {
    const char* name = m.Attribute("name");
    const TiXmlElement* color = m.FirstChildElement("color");
    if (name == nullptr || color == nullptr) return;
    if (auto c = parse_rgba(color->Attribute("rgba"))) materials.emplace(name, *c);
  };
  for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string& tag = e->ValueStr();
    const char* name_attr = e->Attribute("name");
    const std::string name = name_attr ? name_attr : "";
    if (tag == "material") {
      check_numbers(*e, file, named("material", name), "");
      note_material(*e);
    } else if (tag == "link") {
      check_numbers(*e, file, named("link", name), "");
      info.link_line.emplace(name, e->Row());
      for (const TiXmlElement* v = e->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual"))
        if (const TiXmlElement* m = v->FirstChildElement("material")) note_material(*m);
    } else if (tag == "joint") {
      check_numbers(*e, file, named("joint", name), "");
      info.joint_line.emplace(name, e->Row());
      info.joint_order.emplace(name, static_cast<int>(info.joint_order.size()));
    }
  }
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (name == nullptr) continue;
    auto& colours = info.visual_rgba[name];
    for (const TiXmlElement* v = e->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual")) {
      std::optional<Eigen::Vector4d> c;
      if (const TiXmlElement* m = v->FirstChildElement("material")) {
        if (const TiXmlElement* color = m->FirstChildElement("color")) c = parse_rgba(color->Attribute("rgba"));
        if (!c)
          if (const char* mname = m->Attribute("name"))
            if (const auto it = materials.find(mname); it != materials.end()) c = it->second;
      }
      colours.push_back(c);
    }
  }
  return info;
}

// console_bridge output of one urdfdom parse. A static instance (guarded by the mutex), because
// console_bridge keeps a pointer to the handler it replaced.
class Capture : public console_bridge::OutputHandler {
 public:
  struct Entry {
    console_bridge::LogLevel level;
    std::string text;
  };
  std::vector<Entry> entries;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    entries.push_back({level, text});
  }
};

urdf::ModelInterfaceSharedPtr run_urdfdom(const std::string& xml, std::vector<Capture::Entry>& log) {
  static std::mutex mutex;
  static Capture capture;
  std::lock_guard lock(mutex);
  capture.entries.clear();
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&capture);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  struct Restore {
    console_bridge::OutputHandler* handler;
    console_bridge::LogLevel level;
    ~Restore() {
      console_bridge::useOutputHandler(handler);
      console_bridge::setLogLevel(level);
    }
  } restore{previous, level};
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.entries.push_back({console_bridge::CONSOLE_BRIDGE_LOG_ERROR, e.what()});
  } catch (...) {
    capture.entries.push_back({console_bridge::CONSOLE_BRIDGE_LOG_ERROR, "unknown exception"});
  }
  log = std::move(capture.entries);
  capture.entries.clear();
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

std::string_view urdf_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FIXED: return "fixed";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "unknown";
  }
}

}  // namespace

// Builds one ArticulatedModel (friend of it).
class UrdfLoader {
 public:
  UrdfLoader(const std::string& xml, const fs::path& source, const LoadOptions& options)
      : xml_text_(xml), file_(source.string()), options_(options) {
    std::error_code ec;
    const fs::path abs = fs::absolute(source, ec);
    base_dir_ = ec ? source.parent_path() : abs.parent_path();
    if (base_dir_.empty()) base_dir_ = ".";
  }

  ArticulatedModel load() {
    if (options_.primitive_segments < 4)
      throw ModelError(file_, "", "LoadOptions::primitive_segments must be at least 4");
    check_utf8(xml_text_, file_);
    xml_ = prescan(xml_text_, file_);
    parse();
    out_.name_ = urdf_->getName();
    out_.source_ = fs::path(file_);
    std::vector<const urdf::Joint*> joints;
    for (const auto& [name, joint] : urdf_->joints_) joints.push_back(joint.get());
    std::stable_sort(joints.begin(), joints.end(), [&](auto* a, auto* b) { return order(a) < order(b); });
    for (const urdf::Joint* j : joints) validate_joint(*j);

    const urdf::LinkConstSharedPtr root_link = urdf_->getRoot();
    if (!root_link) throw ModelError(file_, robot(), "the URDF has no root link");
    std::vector<const urdf::Link*> tops;
    find_tops(*root_link, tops);
    if (tops.empty())
      throw ModelError(file_, robot(),
                       "no link has a visual geometry (a <visual> with a mesh, box, cylinder or "
                       "sphere): the object has no part");
    if (tops.size() > 1) fail_components(tops);
    warn_above_root(*tops.front());

    add_part(*tops.front(), std::nullopt);
    visit(0, *tops.front());
    return std::move(out_);
  }

 private:
  std::string robot() const { return named("robot", xml_.robot_name); }
  int link_line(std::string_view name) const {
    const auto it = xml_.link_line.find(name);
    return it == xml_.link_line.end() ? 0 : it->second;
  }
  int joint_line(std::string_view name) const {
    const auto it = xml_.joint_line.find(name);
    return it == xml_.joint_line.end() ? 0 : it->second;
  }
  [[noreturn]] void fail_link(const std::string& link, const std::string& what) const {
    throw ModelError(file_, named("link", link), what, link_line(link));
  }
  [[noreturn]] void fail_joint(const std::string& joint, const std::string& what) const {
    throw ModelError(file_, named("joint", joint), what, joint_line(joint));
  }

  void parse() {
    std::vector<Capture::Entry> log;
    urdf_ = run_urdfdom(xml_text_, log);
    std::string errors;
    for (const auto& e : log) {
      if (e.level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
        if (!errors.empty()) errors += "; ";
        errors += e.text;
      } else {
        out_.warnings_.push_back("urdfdom: " + e.text);
      }
    }
    // Any error urdfdom reports is fatal, even when it returns a model: it skips a visual it
    // cannot parse and carries on.
    if (urdf_ && errors.empty()) return;
    if (errors.empty()) errors = "the parser gave no reason";
    // urdfdom names elements as "joint [x]" / "Link [x]": name the joint if there is one (in
    // "child link [c] of joint [j] not found" the joint is at fault), else the link, with its line.
    std::string element = robot();
    int line = 0;
    for (const char* kind : {"joint", "link", "material"}) {
      const auto name = detail::bracketed_after(errors, kind);
      if (!name) continue;
      element = named(kind, *name);
      line = std::string_view(kind) == "joint" ? joint_line(*name)
             : std::string_view(kind) == "link" ? link_line(*name)
                                                : 0;
      break;
    }
    throw ModelError(file_, element, "rejected by urdfdom: " + errors, line);
  }

  void validate_joint(const urdf::Joint& j) const {
    const Eigen::Isometry3d o = to_isometry(j.parent_to_joint_origin_transform);
    if (!o.matrix().allFinite()) fail_joint(j.name, "origin is not finite");
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite()) fail_joint(j.name, "axis is not finite");
    const bool movable = j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
                         j.type == urdf::Joint::PRISMATIC;
    if (movable && axis.norm() < 1e-12) fail_joint(j.name, "axis xyz is the zero vector");
    if (j.limits) {
      if (!std::isfinite(j.limits->lower) || !std::isfinite(j.limits->upper))
        fail_joint(j.name, "limit is not finite");
      if ((j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC) &&
          j.limits->lower > j.limits->upper)
        fail_joint(j.name, "inverted limits: lower " + num(j.limits->lower) + " > upper " +
                               num(j.limits->upper));
    } else if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC) {
      fail_joint(j.name, "a " + std::string(urdf_type_name(j.type)) + " joint needs a <limit>");
    }
  }

  std::vector<const urdf::Visual*> visuals(const urdf::Link& l) const {
    std::vector<const urdf::Visual*> out;
    for (const auto& v : l.visual_array)
      if (v && v->geometry) out.push_back(v.get());
    if (out.empty() && l.visual && l.visual->geometry) out.push_back(l.visual.get());
    return out;
  }
  bool has_visual(const urdf::Link& l) const { return !visuals(l).empty(); }
  int order(const urdf::Joint* j) const {
    const auto it = xml_.joint_order.find(j->name);
    return it == xml_.joint_order.end() ? 0 : it->second;
  }

  // The link's child joints in URDF document order (urdfdom keeps them ordered by name).
  std::vector<const urdf::Joint*> child_joints(const urdf::Link& l) const {
    std::vector<const urdf::Joint*> out;
    for (const auto& j : l.child_joints) out.push_back(j.get());
    std::stable_sort(out.begin(), out.end(), [&](auto* a, auto* b) { return order(a) < order(b); });
    return out;
  }
  const urdf::Link& child_link(const urdf::Joint& j) const {
    const urdf::LinkConstSharedPtr l = urdf_->getLink(j.child_link_name);
    if (!l) fail_joint(j.name, "child link '" + j.child_link_name + "' not found");
    return *l;
  }

  void find_tops(const urdf::Link& l, std::vector<const urdf::Link*>& tops) const {
    if (has_visual(l)) {
      tops.push_back(&l);
      return;
    }
    for (const urdf::Joint* j : child_joints(l)) find_tops(child_link(*j), tops);
  }

  [[noreturn]] void fail_components(const std::vector<const urdf::Link*>& tops) const {
    // The lowest common ancestor of the first two: a link without a visual.
    std::vector<const urdf::Link*> up;
    for (const urdf::Link* l = tops[0]; l; l = l->getParent().get()) up.push_back(l);
    const urdf::Link* common = nullptr;
    for (const urdf::Link* l = tops[1]; l && !common; l = l->getParent().get())
      if (std::find(up.begin(), up.end(), l) != up.end()) common = l;
    std::string list;
    for (const auto* t : tops) list += (list.empty() ? "'" : ", '") + t->name + "'";
    throw ModelError(file_, robot(),
                     "the links with a visual form " + std::to_string(tops.size()) +
                         " separate trees, topped by " + list + ", joined only through link '" +
                         (common ? common->name : std::string("?")) +
                         "', which has no visual; an edge is a joint chain from a part down to "
                         "a part, so the parts must form one tree: give '" +
                         (common ? common->name : std::string("?")) +
                         "' a visual, or describe each object in its own URDF",
                     link_line(tops[1]->name));
  }

  void warn_above_root(const urdf::Link& root_part) {
    for (const urdf::Link* l = &root_part; l != nullptr; l = l->getParent().get()) {
      const urdf::JointSharedPtr& pj = l->parent_joint;
      if (pj == nullptr) break;
      const urdf::Joint& j = *pj;
      if (j.type != urdf::Joint::FIXED)
        out_.warnings_.push_back("joint '" + j.name + "' (" + std::string(urdf_type_name(j.type)) +
                                 ") lies above the root part '" + root_part.name +
                                 "' and is ignored: the object frame is the root part's frame");
    }
  }

  std::size_t add_part(const urdf::Link& link, std::optional<std::size_t> parent_edge) {
    Part p;
    p.name = link.name;
    p.parent_edge = parent_edge;
    if (const auto it = xml_.visual_rgba.find(link.name); it != xml_.visual_rgba.end())
      for (const auto& c : it->second)
        if (c) {
          p.rgba = c;
          break;
        }
    load_geometry(link, p);
    out_.parts_.push_back(std::move(p));
    return out_.parts_.size() - 1;
  }

  // Depth first: the part of `link`, then each chain below it to the next parts.
  void visit(std::size_t part, const urdf::Link& link) {
    for (const urdf::Joint* j : child_joints(link)) {
      std::vector<const urdf::Joint*> chain{j};
      walk(part, chain);
    }
  }
  // chain: the joints from the parent part down to the link being looked at.
  void walk(std::size_t parent_part, std::vector<const urdf::Joint*>& chain) {
    const urdf::Link& c = child_link(*chain.back());
    if (has_visual(c)) {
      out_.edges_.push_back(make_edge(parent_part, chain));
      const std::size_t child = add_part(c, out_.edges_.size() - 1);
      visit(child, c);
      return;
    }
    for (const urdf::Joint* j : child_joints(c)) {
      chain.push_back(j);
      walk(parent_part, chain);
      chain.pop_back();
    }
  }

  Edge make_edge(std::size_t parent_part, const std::vector<const urdf::Joint*>& chain) const {
    Edge e;
    e.parent = parent_part;
    e.child = out_.parts_.size();  // the part added next
    e.chain.push_back(out_.parts_[parent_part].name);
    for (const urdf::Joint* j : chain) {
      e.chain.push_back(j->name);
      e.chain.push_back(j->child_link_name);
    }
    std::vector<std::size_t> movable;
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const int t = chain[i]->type;
      if (t == urdf::Joint::FLOATING || t == urdf::Joint::PLANAR || t == urdf::Joint::UNKNOWN)
        fail_joint(chain[i]->name, "type " + std::string(urdf_type_name(t)) +
                                       " is not supported between parts (chain " + e.chain_text() +
                                       "); an edge's joint is revolute, continuous, prismatic or fixed");
      if (t != urdf::Joint::FIXED) movable.push_back(i);
    }
    if (movable.size() > 1) {
      std::string list;
      for (const std::size_t i : movable)
        list += (list.empty() ? "" : ", ") + named("joint", chain[i]->name) + " (" +
                std::string(urdf_type_name(chain[i]->type)) + ")";
      throw ModelError(file_, "joint chain " + e.chain_text(),
                       "has " + std::to_string(movable.size()) + " movable joints: " + list +
                           "; an edge of the object's graph carries at most one: give an "
                           "intermediate link a visual (making it a part) or fix all but one",
                       joint_line(chain[movable[1]]->name));
    }
    // pre: parent part -> joint frame of the movable joint; post: joint frame -> child part.
    Eigen::Isometry3d pre = Eigen::Isometry3d::Identity(), post = Eigen::Isometry3d::Identity();
    const std::size_t k = movable.empty() ? chain.size() - 1 : movable.front();
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const Eigen::Isometry3d o = to_isometry(chain[i]->parent_to_joint_origin_transform);
      if (i <= k)
        pre = pre * o;
      else
        post = post * o;
    }
    e.origin = pre * post;
    const urdf::Joint& j = *chain[k];
    e.name = j.name;
    switch (j.type) {
      case urdf::Joint::REVOLUTE: e.type = JointType::revolute; break;
      case urdf::Joint::CONTINUOUS: e.type = JointType::continuous; break;
      case urdf::Joint::PRISMATIC: e.type = JointType::prismatic; break;
      default: e.type = JointType::fixed; break;
    }
    if (e.movable()) {
      const Eigen::Vector3d axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
      e.axis = post.linear().transpose() * axis;
      e.axis_point = -(post.linear().transpose() * post.translation());
    }
    if (e.type == JointType::revolute || e.type == JointType::prismatic) {
      e.lower = j.limits->lower;
      e.upper = j.limits->upper;
    } else if (e.type == JointType::continuous) {
      e.lower = -std::numbers::pi;
      e.upper = std::numbers::pi;
    }
    if (j.mimic && e.movable()) e.mimic = Mimic{j.mimic->joint_name, j.mimic->multiplier, j.mimic->offset};
    return e;
  }

  void load_geometry(const urdf::Link& link, Part& part) {
    for (const urdf::Visual* v : visuals(link)) {
      const Eigen::Isometry3d origin = to_isometry(v->origin);
      if (!origin.matrix().allFinite()) fail_link(link.name, "visual origin is not finite");
      const urdf::Geometry& g = *v->geometry;
      Mesh m;
      switch (g.type) {
        case urdf::Geometry::MESH: {
          const auto& mesh = dynamic_cast<const urdf::Mesh&>(g);
          const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
          if (!scale.allFinite()) fail_link(link.name, "mesh scale is not finite");
          if ((scale.array() == 0.0).any())
            fail_link(link.name, "mesh '" + mesh.filename + "': scale has a zero component");
          if (!options_.load_meshes) {
            part.sources.push_back(mesh.filename);
            continue;
          }
          fs::path file;
          try {
            file = resolve_uri(mesh.filename, base_dir_, options_.packages);
          } catch (const ModelError& e) {
            fail_link(link.name, "visual mesh '" + mesh.filename + "': " + e.reason());
          }
          try {
            m = load_mesh(file, scale, origin);
          } catch (const ModelError& e) {
            std::string what = "mesh '" + e.file() + "'";
            if (e.file() != mesh.filename) what += " (written '" + mesh.filename + "')";
            fail_link(link.name, what + ": " + e.reason());
          }
          part.sources.push_back(file.string());
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& box = dynamic_cast<const urdf::Box&>(g);
          const Eigen::Vector3d size(box.dim.x, box.dim.y, box.dim.z);
          if (!size.allFinite() || !(size.array() > 0.0).all())
            fail_link(link.name, "box size must be positive, got " + num(size.x()) + " " +
                                     num(size.y()) + " " + num(size.z()));
          m = make_box(size);
          part.sources.emplace_back("box");
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = dynamic_cast<const urdf::Cylinder&>(g);
          if (!(cyl.radius > 0.0) || !(cyl.length > 0.0) || !std::isfinite(cyl.radius) ||
              !std::isfinite(cyl.length))
            fail_link(link.name, "cylinder radius and length must be positive, got radius " +
                                     num(cyl.radius) + " length " + num(cyl.length));
          m = make_cylinder(cyl.radius, cyl.length, options_.primitive_segments);
          part.sources.emplace_back("cylinder");
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sph = dynamic_cast<const urdf::Sphere&>(g);
          if (!(sph.radius > 0.0) || !std::isfinite(sph.radius))
            fail_link(link.name, "sphere radius must be positive, got " + num(sph.radius));
          m = make_sphere(sph.radius, options_.primitive_segments);
          part.sources.emplace_back("sphere");
          break;
        }
        default:
          fail_link(link.name, "unsupported visual geometry type " + std::to_string(static_cast<int>(g.type)));
      }
      if (g.type != urdf::Geometry::MESH) m.transform(origin);
      part.mesh.append(m);
    }
    part.source_triangles = part.mesh.triangle_count();
    if (options_.mesh_tolerance > 0) (void)simplify_to_tolerance(part.mesh, options_.mesh_tolerance);
    if (options_.triangle_budget > 0 && part.mesh.triangle_count() > options_.triangle_budget) {
      const SimplifyResult r = simplify(part.mesh, options_.triangle_budget, options_.simplify);
      if (r.after > options_.triangle_budget)
        out_.warnings_.push_back("part '" + part.name + "': simplification stopped at " +
                                 std::to_string(r.after) + " triangles, above the budget of " +
                                 std::to_string(options_.triangle_budget) + " (from " +
                                 std::to_string(r.before) + ")");
    }
  }

  const std::string& xml_text_;
  std::string file_;
  fs::path base_dir_;
  const LoadOptions& options_;
  XmlInfo xml_;
  urdf::ModelInterfaceSharedPtr urdf_;
  ArticulatedModel out_;
};

ArticulatedModel parse_urdf(const std::string& xml, const fs::path& source, const LoadOptions& options) {
  return UrdfLoader(xml, source, options).load();
}

ArticulatedModel load_urdf(const fs::path& file, const LoadOptions& options) {
  const std::string name = file.string();
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (ec || !fs::exists(st)) throw ModelError(name, "", "URDF file not found");
  if (fs::is_directory(st)) throw ModelError(name, "", "is a directory, not a URDF file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ModelError(name, "", "URDF file cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ModelError(name, "", "URDF file cannot be read");
  return parse_urdf(text.str(), file, options);
}

}  // namespace mcpl::model
