#include "mcpl/runtime/errors.hpp"

#include <cxxabi.h>

#include <cstdlib>
#include <memory>
#include <string_view>

namespace mcpl {

std::string demangle(const char* mangled) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> out(abi::__cxa_demangle(mangled, nullptr, nullptr, &status), std::free);
  std::string name = (status == 0 && out) ? std::string(out.get()) : std::string(mangled);
  // Shorten the standard library's spellings so messages stay readable.
  for (const std::string_view from : {std::string_view("std::__cxx11::"), std::string_view("std::__1::")}) {
    for (std::size_t at = name.find(from); at != std::string::npos; at = name.find(from)) name.replace(at, from.size(), "std::");
  }
  return name;
}

}  // namespace mcpl
