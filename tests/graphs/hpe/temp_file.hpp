#pragma once
// A file of the given text in the temporary folder, removed with the object.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace mcpl::hpe::test {

struct TempFile {
  std::filesystem::path path;
  TempFile(const std::string& text, const std::string& name = "")
      : path(std::filesystem::temp_directory_path() / ("mcpl_hpe_" + std::to_string(::getpid()) + "_" + std::to_string(next()) + (name.empty() ? ".json" : "_" + name))) {
    std::ofstream(path) << text;
  }
  ~TempFile() { std::filesystem::remove(path); }
  static int next() {
    static int n = 0;
    return n++;
  }
};

}  // namespace mcpl::hpe::test
