// Mesh URIs as URDF authors write them: relative, absolute, file://, package://.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include "mcpl/model/error.hpp"
#include "mcpl/model/resolve.hpp"
#include "text.hpp"

namespace mcpl::model {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxSearchDepth = 4;

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The <name> in dir/package.xml, or "" when there is no readable package.xml.
std::string package_xml_name(const fs::path& dir) {
  std::error_code ec;
  const fs::path xml = dir / "package.xml";
  if (!fs::is_regular_file(xml, ec)) return {};
  std::ifstream in(xml);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return detail::element_text(text.str(), "name").value_or(std::string{});
}

bool has_package_xml(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "package.xml", ec);
}

std::optional<fs::path> search_below(const fs::path& dir, std::string_view name, int depth) {
  if (depth > kMaxSearchDepth) return std::nullopt;
  std::error_code ec;
  std::vector<fs::path> subdirs;
  for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string base = p.filename().string();
    if (base.empty() || base[0] == '.') continue;
    if (is_dir(p)) subdirs.push_back(p);
  }
  std::sort(subdirs.begin(), subdirs.end());  // deterministic, whatever the file system's order
  for (const auto& sub : subdirs) {
    if (has_package_xml(sub)) {
      if (package_xml_name(sub) == name) return sub;
      continue;  // a package: not searched below (as rospack does)
    }
    if (auto found = search_below(sub, name, depth + 1)) return found;
  }
  return std::nullopt;
}

std::string percent_decode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      const int hi = hex(s[i + 1]), lo = hex(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
        continue;
      }
    }
    out.push_back(s[i]);
  }
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

}  // namespace

std::vector<SearchRoot> package_search_roots(const PackageSearch& search) {
  std::vector<SearchRoot> roots;
  for (const auto& p : search.package_paths)
    if (!p.empty()) roots.push_back({p, "package path"});
  auto from_env = [&](const char* var, const char* suffix) {
    const char* env = std::getenv(var);
    if (env == nullptr) return;
    std::string_view rest(env);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string_view entry = rest.substr(0, colon);
      if (!entry.empty()) roots.push_back({*suffix ? fs::path(entry) / suffix : fs::path(entry), var});
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  };
  if (search.use_ros_package_path) from_env("ROS_PACKAGE_PATH", "");
  if (search.use_ament_prefix_path) from_env("AMENT_PREFIX_PATH", "share");
  return roots;
}

std::optional<fs::path> find_package(std::string_view name, const std::vector<SearchRoot>& roots) {
  if (name.empty()) return std::nullopt;
  for (const auto& root : roots) {
    fs::path dir = root.path.lexically_normal();
    if (!dir.has_filename() && dir.has_parent_path()) dir = dir.parent_path();  // "a/b/" -> "a/b"
    if (!is_dir(dir)) continue;
    if (dir.filename() == name || package_xml_name(dir) == name) return dir;
    if (is_dir(dir / name)) return dir / name;
    if (auto found = search_below(dir, name, 1)) return found;
  }
  return std::nullopt;
}

fs::path resolve_uri(std::string_view uri, const fs::path& base_dir, const PackageSearch& search) {
  const std::string what(uri);
  if (uri.empty()) throw ModelError(what, "", "empty mesh file name");

  if (starts_with(uri, "package://")) {
    const std::string_view rest = uri.substr(10);
    const std::size_t slash = rest.find('/');
    const std::string name(rest.substr(0, slash));
    const std::string_view file = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    if (name.empty()) throw ModelError(what, "", "package:// URI without a package name");
    if (file.empty()) throw ModelError(what, "", "package:// URI names no file inside package '" + name + "'");
    const fs::path rel(percent_decode(file));
    const auto roots = package_search_roots(search);
    if (auto dir = find_package(name, roots)) return (*dir / rel).lexically_normal();
    // Last resort: the URDF lies inside the package it names (pkg/urdf/robot.urdf).
    if (search.search_urdf_ancestors && !base_dir.empty()) {
      std::error_code ec;
      fs::path d = fs::absolute(base_dir, ec).lexically_normal();
      for (int up = 0; !ec && !d.empty() && up < 64; ++up) {
        if (d.has_filename() && (d.filename() == name || package_xml_name(d) == name)) return (d / rel).lexically_normal();
        if (d == d.root_path() || !d.has_parent_path()) break;
        d = d.parent_path();
      }
    }
    std::string looked;
    for (const auto& r : roots) {
      if (!looked.empty()) looked += ", ";
      looked += detail::cat(r.path.string(), " (", r.origin, is_dir(r.path) ? "" : ", not a directory", ")");
    }
    std::string why = detail::cat("package '", name, "' not found; ");
    if (roots.empty())
      why += "no package search path (ROS_PACKAGE_PATH and AMENT_PREFIX_PATH are not set and no package "
             "path / --package-path was given)";
    else
      why += detail::cat("looked in: ", looked, " (each as the package itself, ROOT/", name,
                         ", and below for a package.xml with <name>", name, "</name>)");
    if (search.search_urdf_ancestors) why += detail::cat(", and in the directories above ", base_dir.string());
    throw ModelError(what, "", why);
  }

  if (starts_with(uri, "file://")) {
    std::string rest = percent_decode(uri.substr(7));
    if (starts_with(rest, "localhost/")) rest.erase(0, 9);
    if (rest.empty()) throw ModelError(what, "", "file:// URI names no file");
    const fs::path p(rest);
    return (p.is_absolute() ? p : base_dir / p).lexically_normal();
  }

  if (const std::size_t colon = uri.find("://"); colon != std::string_view::npos) {
    throw ModelError(what, "", "unsupported URI scheme '" + std::string(uri.substr(0, colon)) +
                                   "://' (supported: relative and absolute paths, file://, package://)");
  }
  const fs::path p(what);
  return (p.is_absolute() ? p : base_dir / p).lexically_normal();
}

}  // namespace mcpl::model
