#pragma once
// What every fuzz target shares. A target is a function `int NAME(const uint8_t*, size_t)` that
// feeds one input to one of mcpl's readers; MCPL_FUZZ_TARGET(NAME) makes it libFuzzer's entry
// point in a fuzzing build (scripts/fuzz.sh) and leaves it a plain function for the test that
// replays the kept inputs (tests/fuzz). A reader may refuse an input with its own error (a
// std::runtime_error: ModelError, ConfigError, SceneError, ...), which names what is wrong; an
// internal error escaping it (a std::logic_error: out_of_range, invalid_argument, a failed stoi)
// says nothing a user can act on and is a finding, as is any crash, hang or sanitizer report.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mcpl::fuzz {

// A folder of this process's own for the files a reader needs (under TMPDIR, or /tmp), removed
// when the process exits.
inline const std::filesystem::path& scratch() {
  struct Folder {
    std::filesystem::path path;
    Folder() : path(std::filesystem::temp_directory_path() / ("mcpl_fuzz_" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder dir;
  return dir.path;
}

// Writes the bytes to NAME under the scratch folder (its folders made), replacing what was there.
inline std::filesystem::path write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto f = scratch() / name;
  std::filesystem::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return f;
}

// Runs the reader: its own refusals are fine, an internal error is reported and aborts.
template <class F>
int guarded(const char* target, F&& read) {
  try {
    read();
  } catch (const std::logic_error& e) {
    std::fprintf(stderr, "fuzz %s: an internal error escaped the reader: %s\n", target, e.what());
    std::abort();
  } catch (const std::runtime_error&) {
    // refused, with the reader's message
  }
  return 0;
}

}  // namespace mcpl::fuzz

#ifdef MCPL_FUZZ_ENTRY
#define MCPL_FUZZ_TARGET(fn) \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return fn(data, size); }
#else
#define MCPL_FUZZ_TARGET(fn)
#endif
