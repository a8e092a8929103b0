#include "mcpl/model/error.hpp"

namespace mcpl::model {
namespace {

std::string compose(const std::string& file, const std::string& element, const std::string& what,
                    int line) {
  // Built with append (g++ 12 reports a false -Wrestrict on chains of operator+ here).
  std::string s;
  s.reserve(file.size() + element.size() + what.size() + 32);
  s.append(file.empty() ? "<no file>" : file.c_str());
  if (line > 0) s.append(":").append(std::to_string(line));
  s.append(": ");
  if (!element.empty()) s.append(element).append(": ");
  s.append(what);
  return s;
}

}  // namespace

ModelError::ModelError(std::string file, std::string element, const std::string& what, int line)
    : std::runtime_error(compose(file, element, what, line)),
      file_(std::move(file)),
      element_(std::move(element)),
      reason_(what),
      line_(line) {}

}  // namespace mcpl::model
