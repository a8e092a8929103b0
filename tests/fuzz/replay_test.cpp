// Every input fuzzing has kept (tests/data/fuzz/<target>/: what once crashed, hung or leaked a
// reader, and the seeds) replayed through the same function the fuzz target calls: the reader
// refuses it with its own message or reads it, and nothing crashes (the ASan tree runs this too).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "harness.hpp"
#include "mcpl/model/model.hpp"

namespace mcpl::fuzz {
int urdf(const std::uint8_t*, std::size_t);
int mesh(const std::uint8_t*, std::size_t);
int design_yaml(const std::uint8_t*, std::size_t);

namespace {

namespace fs = std::filesystem;

using Target = int (*)(const std::uint8_t*, std::size_t);

std::size_t replay(const std::string& name, Target target) {
  const fs::path dir = fs::path(MCPL_SOURCE_DIR) / "tests/data/fuzz" / name;
  std::size_t n = 0;
  if (!fs::is_directory(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(e.path().string());
    EXPECT_EQ(target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
    ++n;
  }
  return n;
}

TEST(FuzzReplay, EveryKeptUrdfInputIsRefusedOrRead) { EXPECT_GE(replay("urdf", urdf), 3u); }
// The first finding (a UTF-8 lead byte at the end of a URDF walked TinyXML past the end of the
// text) and its neighbours: refused, naming what is wrong and the line.
TEST(FuzzReplay, AUrdfThatIsNotUtf8TextIsRefusedNamingTheLine) {
  const fs::path dir = fs::path(MCPL_SOURCE_DIR) / "tests/data/fuzz/urdf";
  const std::vector<std::pair<std::string, std::string>> cases{{"utf8_lead_byte_at_the_end.urdf", "not UTF-8 text: a malformed byte sequence"},
                                                               {"utf8_cut_sequence.urdf", "not UTF-8 text: a malformed byte sequence"},
                                                               {"nul_byte.urdf", "not XML text: a NUL byte"}};
  for (const auto& [file, want] : cases) {
    try {
      (void)model::load_urdf(dir / file);
      ADD_FAILURE() << file << " accepted";
    } catch (const model::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  }
}

TEST(FuzzReplay, EveryKeptMeshInputIsRefusedOrRead) { (void)replay("mesh", mesh); }
TEST(FuzzReplay, EveryKeptDesignFileIsRefusedOrRead) { (void)replay("design_yaml", design_yaml); }

}  // namespace
}  // namespace mcpl::fuzz
