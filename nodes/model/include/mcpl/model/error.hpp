#pragma once
// ModelError: bad input to the model loader (a URDF, a mesh, a package path, a joint
// configuration). Its message always names the file and, where there is one, the element:
//   "<file>[:<line>]: <element>: <what>"   e.g.  "clamp.urdf:12: joint 'slide': limit lower ..."
#include <stdexcept>
#include <string>

namespace mcpl::model {

class ModelError : public std::runtime_error {
 public:
  // file: the file at fault (the URDF, or a mesh when no URDF is involved); element: e.g.
  // "joint 'slide'" or "link 'jaw'", may be empty; line: 1-based line in file, 0 if unknown.
  ModelError(std::string file, std::string element, const std::string& what, int line = 0);

  const std::string& file() const noexcept { return file_; }
  const std::string& element() const noexcept { return element_; }
  int line() const noexcept { return line_; }
  // The message without the "<file>: <element>: " prefix.
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  std::string element_;
  std::string reason_;
  int line_ = 0;
};

}  // namespace mcpl::model
