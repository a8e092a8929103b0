// MoveNet: the converted networks against the original graph's numpy reference, the decoding on
// hand-made heads, and a real photograph (opencv-doc's messi5.jpg): one person whose keypoints
// come out in the body's order from head to feet.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/imgproc.hpp>

#include "mcpl/dnn/movenet.hpp"
#include "mcpl/dnn/person_detector.hpp"

namespace mcpl::dnn {
namespace {

namespace fs = std::filesystem;

TEST(MoveNet, ConvertedModelsMatchTheOriginalGraph) {
  for (bool thunder : {false, true}) {
    const fs::path onnx = movenet_path(thunder);
    fs::path check = onnx;
    check.replace_extension(".check");
    ASSERT_TRUE(fs::exists(onnx) && fs::exists(check)) << onnx << ": missing; scripts/models.sh converts it (scripts/test.sh runs it)";
    MoveNet net(onnx);
    std::ifstream f(check, std::ios::binary);
    std::string header;
    std::getline(f, header);
    std::istringstream hs(header);
    std::string dims;
    std::vector<std::size_t> sizes;
    while (hs >> dims) {
      std::size_t n = 1;
      std::stringstream ds(dims);
      std::string d;
      while (std::getline(ds, d, 'x')) n *= static_cast<std::size_t>(std::stoul(d));
      sizes.push_back(n);
    }
    ASSERT_EQ(sizes.size(), 5u) << header;
    const int side = net.input_side();
    ASSERT_EQ(sizes[0], static_cast<std::size_t>(3 * side * side));
    const int shape[] = {1, 3, side, side};
    cv::Mat blob(4, shape, CV_32F);
    f.read(reinterpret_cast<char*>(blob.ptr<float>()), static_cast<std::streamsize>(sizes[0] * sizeof(float)));
    const MoveNetHeads h = net.heads(blob);
    const std::vector<float>* got[4] = {&h.heat, &h.centre, &h.regress, &h.offset};
    for (int i = 0; i < 4; ++i) {
      std::vector<float> ref(sizes[static_cast<std::size_t>(i) + 1]);
      f.read(reinterpret_cast<char*>(ref.data()), static_cast<std::streamsize>(ref.size() * sizeof(float)));
      ASSERT_TRUE(f) << check << ": shorter than its header says";
      ASSERT_EQ(got[i]->size(), ref.size());
      double worst = 0, scale = 0;
      for (std::size_t k = 0; k < ref.size(); ++k) {
        worst = std::max(worst, static_cast<double>(std::abs(ref[k] - (*got[i])[k])));
        scale = std::max(scale, static_cast<double>(std::abs(ref[k])));
      }
      EXPECT_LT(worst, 1e-4 * std::max(1.0, scale)) << onnx << " head " << i;
    }
  }
}

TEST(MoveNet, TheDecodingFindsThePlantedPerson) {
  MoveNetHeads h;
  h.side = 48;
  const std::size_t plane = 48 * 48;
  h.heat.assign(17 * plane, 0.01f);
  h.centre.assign(plane, 0.0f);
  h.regress.assign(34 * plane, 0.0f);
  h.offset.assign(34 * plane, 0.0f);
  const auto at = [](int y, int x) { return static_cast<std::size_t>(y) * 48 + x; };
  // Two centres: a strong one at a corner, a weaker one near the middle, which the distance
  // weighting prefers.
  h.centre[at(2, 2)] = 0.9f;
  h.centre[at(20, 26)] = 0.5f;
  for (int k = 0; k < 17; ++k) {
    // Keypoint k regressed to (20 + k - 8, 26 + (k % 3) - 1) from the middle centre; its heatmap
    // peaks one cell from there; a brighter decoy far away loses to the distance weighting.
    const int ry = 20 + k - 8, rx = 26 + (k % 3) - 1;
    h.regress[(2 * static_cast<std::size_t>(k)) * plane + at(20, 26)] = static_cast<float>(ry - 20);
    h.regress[(2 * static_cast<std::size_t>(k) + 1) * plane + at(20, 26)] = static_cast<float>(rx - 26);
    h.heat[static_cast<std::size_t>(k) * plane + at(ry + 1, rx)] = 0.6f;
    h.heat[static_cast<std::size_t>(k) * plane + at(45, 3)] = 0.95f;
    h.offset[(2 * static_cast<std::size_t>(k)) * plane + at(ry + 1, rx)] = 0.25f;
    h.offset[(2 * static_cast<std::size_t>(k) + 1) * plane + at(ry + 1, rx)] = -0.5f;
  }
  const Pose2d p = decode_movenet(h);
  for (int k = 0; k < 17; ++k) {
    const int ry = 20 + k - 8, rx = 26 + (k % 3) - 1;
    EXPECT_NEAR(p[static_cast<std::size_t>(k)].y * 48, ry + 1 + 0.25, 1e-4) << k;
    EXPECT_NEAR(p[static_cast<std::size_t>(k)].x * 48, rx - 0.5, 1e-4) << k;
    EXPECT_FLOAT_EQ(p[static_cast<std::size_t>(k)].score, 0.6f);
  }
  h.offset.pop_back();
  EXPECT_THROW((void)decode_movenet(h), std::invalid_argument);
}

TEST(MoveNet, APersonInARealPhotographFromHeadToFeet) {
  const cv::Mat img = cv::imread("/usr/share/doc/opencv-doc/examples/data/messi5.jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << "opencv-doc's messi5.jpg (package opencv-doc)";
  // The photograph padded to a square, as a detector's box would be.
  const int side = std::max(img.cols, img.rows);
  cv::Mat square(side, side, CV_8UC3, cv::Scalar(0, 0, 0));
  img.copyTo(square(cv::Rect((side - img.cols) / 2, (side - img.rows) / 2, img.cols, img.rows)));
  for (bool thunder : {false, true}) {
    MoveNet net(movenet_path(thunder));
    const Pose2d p = net.forward(square);
    const auto y = [&](int k) { return p[static_cast<std::size_t>(k)].y; };
    const auto mean_score = [&](std::initializer_list<int> ks) {
      float s = 0;
      for (int k : ks) s += p[static_cast<std::size_t>(k)].score;
      return s / static_cast<float>(ks.size());
    };
    std::printf("%s: nose (%.0f, %.0f) %.2f, shoulders %.2f, hips %.2f, knees %.2f, ankles %.2f\n", thunder ? "thunder" : "lightning", p[0].x, p[0].y,
                p[0].score, mean_score({5, 6}), mean_score({11, 12}), mean_score({13, 14}), mean_score({15, 16}));
    EXPECT_GT(mean_score({5, 6, 11, 12, 13, 14}), 0.3f);
    // Head above shoulders above hips above knees above ankles (image y grows downwards).
    EXPECT_LT(y(0), 0.5f * (y(5) + y(6)));
    EXPECT_LT(0.5f * (y(5) + y(6)), 0.5f * (y(11) + y(12)));
    EXPECT_LT(0.5f * (y(11) + y(12)), 0.5f * (y(13) + y(14)));
    EXPECT_LT(0.5f * (y(13) + y(14)), 0.5f * (y(15) + y(16)) + 5);
    for (const PoseKeypoint& k : p) {
      EXPECT_GE(k.x, 0);
      EXPECT_LE(k.x, side);
    }
  }
  EXPECT_THROW(MoveNet("/nonexistent/movenet-lightning.onnx"), std::runtime_error);
}

// CenterNet as the person detector: the photograph's one person found, the box around MoveNet's
// skeleton of it.
TEST(PersonDetector, FindsThePersonOfARealPhotograph) {
  const cv::Mat img = cv::imread("/usr/share/doc/opencv-doc/examples/data/messi5.jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  PersonDetector det(centernet_path());
  const std::vector<PersonBox> people = det.detect(img);
  ASSERT_GE(people.size(), 1u);
  const cv::Rect2f b = people[0].box;
  std::printf("person %.2f: %.0f, %.0f, %.0f, %.0f (image %d x %d)\n", people[0].score, b.x, b.y, b.x + b.width, b.y + b.height, img.cols, img.rows);
  EXPECT_GT(people[0].score, 0.5f);
  // The skeleton's keypoints lie in the box (a few pixels of slack).
  const int side = std::max(img.cols, img.rows);
  cv::Mat square(side, side, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Point at((side - img.cols) / 2, (side - img.rows) / 2);
  img.copyTo(square(cv::Rect(at.x, at.y, img.cols, img.rows)));
  const Pose2d p = MoveNet(movenet_path(false)).forward(square);
  int inside = 0;
  const cv::Rect2f slack(b.x - 15, b.y - 15, b.width + 30, b.height + 30);
  for (const PoseKeypoint& k : p) inside += slack.contains(cv::Point2f(k.x - static_cast<float>(at.x), k.y - static_cast<float>(at.y)));
  EXPECT_GE(inside, 15);
  EXPECT_LT(b.width * b.height, 0.9f * static_cast<float>(img.cols * img.rows));  // a box, not the frame
  EXPECT_TRUE(det.detect(cv::Mat(300, 300, CV_8UC3, cv::Scalar(200, 200, 200))).empty());  // nobody on a blank wall
  EXPECT_THROW(PersonDetector("/nonexistent/centernet-512.onnx"), std::runtime_error);
}

}  // namespace
}  // namespace mcpl::dnn

namespace mcpl::dnn {
namespace {

// OpenCV's HOG as the detector that needs no file: on a frame of opencv-doc's vtest.avi (people
// walking, what HOG was made for), a box on one of the people CenterNet finds, nobody on a blank
// wall, and no file is read.
TEST(PersonDetector, TheHogFallbackNeedsNoFileAndFindsPedestrians) {
  cv::VideoCapture video("/usr/share/doc/opencv-doc/examples/data/vtest.avi");
  ASSERT_TRUE(video.isOpened()) << "opencv-doc's vtest.avi";
  cv::Mat img;
  for (int f = 0; f <= 100; ++f) ASSERT_TRUE(video.read(img));
  PersonDetectorOptions o;
  o.kind = PersonDetectorKind::hog;
  o.min_score = 0.5f;
  PersonDetector hog("/nonexistent/centernet-512.onnx", o);
  const std::vector<PersonBox> found = hog.detect(img);
  ASSERT_GE(found.size(), 1u);
  const std::vector<PersonBox> net = PersonDetector(centernet_path()).detect(img);
  ASSERT_GE(net.size(), 2u);
  int matched = 0;
  for (const PersonBox& p : found) {
    float best = 0;
    for (const PersonBox& n : net) best = std::max(best, (p.box & n.box).area() / (p.box | n.box).area());
    matched += best > 0.3f ? 1 : 0;
  }
  EXPECT_GE(matched, 1) << found.size() << " HOG boxes, none on a person CenterNet finds";
  EXPECT_TRUE(hog.detect(cv::Mat(300, 300, CV_8UC3, cv::Scalar(200, 200, 200))).empty());
}

}  // namespace
}  // namespace mcpl::dnn
