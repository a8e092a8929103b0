#pragma once
// A replicated stage as the graph holds it (replicate() declares it): its replicas and, with
// more than one, the distribute and collect around them. Shared by the graph and its profile.
#include <string>
#include <vector>

namespace mcpl {

struct ProcessGroup {
  std::string name;
  std::vector<std::string> replicas;
  std::string distribute, collect;  // empty with one replica
};

}  // namespace mcpl
