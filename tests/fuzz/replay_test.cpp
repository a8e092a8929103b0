// Every input fuzzing has kept (tests/data/fuzz/<target>/: what once crashed, hung or leaked a
// reader, and the seeds) replayed through the same function the fuzz target calls: the reader
// refuses it with its own message or reads it, and nothing crashes (the ASan tree runs this too).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "harness.hpp"
#include "mcpl/io/image_file.hpp"
#include "mcpl/scene/bop.hpp"
#include "mcpl/hpe/detections.hpp"
#include "scene_files.hpp"
#include "mcpl/dnn/recognition_head.hpp"
#include "mcpl/gaze/gaze_file.hpp"
#include "mcpl/hpe/truth.hpp"
#include "mcpl/model/model.hpp"
#include "mcpl/multiview/calibration.hpp"

namespace mcpl::fuzz {
int urdf(const std::uint8_t*, std::size_t);
int mesh(const std::uint8_t*, std::size_t);
int design_yaml(const std::uint8_t*, std::size_t);
int toolparts(const std::uint8_t*, std::size_t);
int bop(const std::uint8_t*, std::size_t);
int depth_png(const std::uint8_t*, std::size_t);
int gaze_csv(const std::uint8_t*, std::size_t);
int calibration(const std::uint8_t*, std::size_t);
int detections(const std::uint8_t*, std::size_t);
int panoptic_bodies(const std::uint8_t*, std::size_t);
int head(const std::uint8_t*, std::size_t);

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
TEST(FuzzReplay, EveryKeptSceneInputIsRefusedOrRead) {
  (void)replay("toolparts", toolparts);
  (void)replay("bop", bop);
  EXPECT_GE(replay("depth_png", depth_png), 3u);
}
TEST(FuzzReplay, EveryKeptRecordingCsvIsRefusedOrRead) { EXPECT_GE(replay("gaze_csv", gaze_csv), 3u); }
TEST(FuzzReplay, EveryKeptHumanPoseInputIsRefusedOrRead) {
  EXPECT_GE(replay("calibration", calibration), 2u);
  EXPECT_GE(replay("detections", detections), 2u);
  EXPECT_GE(replay("panoptic_bodies", panoptic_bodies), 1u);
}
TEST(FuzzReplay, EveryKeptWeightsFileIsRefusedOrRead) { EXPECT_GE(replay("head", head), 1u); }

// What fuzzing found in the scene, human-pose and weights readers: each refused with what is
// wrong, where it once escaped as nlohmann's or OpenCV's own exception, converted a double out of
// int's range (undefined behaviour) or allocated what a corrupt header claimed.
template <class Error, class F>
void expect_refused(F&& read, const std::string& words) {
  try {
    read();
    ADD_FAILURE() << "accepted; expected: " << words;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(FuzzReplay, TheFindingsAreRefusedWithTheirReason) {
  const fs::path dir = fs::path(MCPL_SOURCE_DIR) / "tests/data/fuzz";
  expect_refused<multiview::CalibrationError>([&] { (void)multiview::read_calibration(dir / "calibration/number_beyond_double_range.json"); },
                                              "number overflow parsing '1e999'");
  expect_refused<hpe::TruthError>([&] { (void)hpe::read_panoptic_bodies(dir / "panoptic_bodies/number_beyond_double_range.json"); }, "number overflow");
  expect_refused<hpe::TruthError>([&] { (void)hpe::read_panoptic_bodies(dir / "panoptic_bodies/id_beyond_int.json"); },
                                  "a body whose id 1e+300 is not a whole number");
  const std::vector<multiview::Camera> cameras(1, [] {
    multiview::Camera c;
    c.name = "00_00";
    return c;
  }());
  std::size_t dropped = 0;
  expect_refused<hpe::DetectionError>([&] { (void)hpe::parse_detection(R"({"camera": "00_00", "frame": 1e999})", "d.json", cameras, dropped); },
                                      "d.json: not JSON ([json.exception.out_of_range.406] number overflow");
  expect_refused<hpe::DetectionError>([&] { (void)hpe::parse_detection(R"({"camera": "00_00", "frame": 1e300, "stamp": 0, "people": []})", "d.json", cameras, dropped); },
                                      "no 'frame' (a whole number >= 0)");
  expect_refused<io::ImageFileError>([&] { (void)io::read_image(dir / "depth_png/header_claims_40000x40000.png", -1); },
                                     "its header claims 40000 x 40000 pixels, more than mcpl reads");
  expect_refused<io::ImageFileError>([&] { (void)io::read_image(dir / "depth_png/gdal_grid_table_over_a_second", -1); },
                                     "not a PNG, JPEG, BMP, TIFF, PNM or WebP image");
  // Almost TIFF's first bytes, and DICOM's "DICM" at byte 128: GDCM asserted, aborting the program.
  expect_refused<io::ImageFileError>([&] { (void)io::read_image(dir / "depth_png/dicom_at_128_aborts_in_gdcm", -1); },
                                     "not a PNG, JPEG, BMP, TIFF, PNM or WebP image");
  expect_refused<io::ImageFileError>([&] { (void)io::read_image(dir / "depth_png/png_with_dicm_at_128", -1); },
                                     "not a PNG, JPEG, BMP, TIFF, PNM or WebP image");
  EXPECT_EQ(io::read_image(dir / "depth_png/seed_depth_16bit.png", -1).type(), CV_16UC1);
  expect_refused<dnn::HeadFileError>([&] { (void)dnn::load_head(dir / "head/sizes_needing_64_gb.bin"); }, "bytes of weights, but its header's sizes need");
  // The same header with nothing after it, not even its newline (the check was skipped).
  expect_refused<dnn::HeadFileError>([&] { (void)dnn::load_head(dir / "head/sizes_needing_64_gb_no_newline.bin"); },
                                     "holds 0 bytes of weights, but its header's sizes need");
  // BOP: obj_id 1e300, then 0 (not a label), then a depth_scale of 0.
  const fs::path scene = scratch() / "replay_bop/000000";
  write_depth_png(scene / "depth/000000.png");
  write_text(scene / "scene_camera.json", bop_camera_json());
  write_text(scene / "scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 1e300}]})");
  expect_refused<scene::SceneError>([&] { (void)scene::read_bop(scene, 0); }, "image 0: obj_id 1e+300 is not a whole number from 1 to 65535");
  write_text(scene / "scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 0}]})");
  expect_refused<scene::SceneError>([&] { (void)scene::read_bop(scene, 0); }, "obj_id 0 is not a whole number from 1 to 65535");
  write_text(scene / "scene_gt.json", R"({"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 3.0}]})");
  EXPECT_EQ(scene::read_bop(scene, 0).parts.at(0).label, 3);  // a whole number written as a float is one
  write_text(scene / "scene_camera.json", R"({"0": {"cam_K": [60, 0, 32, 0, 60, 24, 0, 0, 1], "depth_scale": 0}})");
  expect_refused<scene::SceneError>([&] { (void)scene::read_bop(scene, 0); }, "depth_scale 0.000000 is not positive");
}

// The committed seeds are inputs the readers take whole, so that fuzzing starts past the
// readers' first refusals.
TEST(FuzzReplay, TheSeedsAreRead) {
  const fs::path dir = fs::path(MCPL_SOURCE_DIR) / "tests/data/fuzz";
  // The CSV seeds start with the target's byte that picks the reader.
  const auto without_first_byte = [&](const fs::path& seed) {
    std::ifstream in(seed, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return write_input(seed.filename().string(), reinterpret_cast<const std::uint8_t*>(bytes.data()) + 1, bytes.size() - 1);
  };
  const gaze::GazeTrack g = gaze::read_gaze_csv(without_first_byte(dir / "gaze_csv/seed_gaze.csv"));
  EXPECT_EQ(g.rows, 4u);
  EXPECT_EQ(g.frames.size(), 3u);
  EXPECT_EQ(gaze::read_gaze_csv(without_first_byte(dir / "gaze_csv/seed_gaze_bom_crlf.csv")).rows, 1u);
  EXPECT_EQ(gaze::read_truth_csv(without_first_byte(dir / "gaze_csv/seed_truth.csv")).size(), 2u);
  EXPECT_EQ(multiview::read_calibration(dir / "calibration/seed_panoptic.json").size(), 2u);  // the HD cameras
  EXPECT_EQ(multiview::read_calibration(dir / "calibration/seed_own_format.json").size(), 2u);
  EXPECT_EQ(hpe::read_panoptic_bodies(dir / "panoptic_bodies/seed_bodies.json").size(), 2u);
  EXPECT_EQ(dnn::load_head(dir / "head/seed_tiny_head.bin").classes.size(), 2u);
}

}  // namespace
}  // namespace mcpl::fuzz
