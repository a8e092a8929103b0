// Frames from an image folder, a video file or a V4L2 camera (mcpl/vision/frame_reader.hpp).
#include "mcpl/vision/frame_reader.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "mcpl/io/image_file.hpp"

namespace mcpl::vision {

namespace fs = std::filesystem;

FrameReader::FrameReader(const fs::path& p) : path_(p) {
  if (fs::is_directory(p)) {
    for (const auto& e : fs::directory_iterator(p)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff") files_.push_back(e.path());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw std::runtime_error(p.string() + ": a folder with no images (png, jpg, bmp, tif)");
  } else if (p.string().rfind("/dev/video", 0) == 0) {
    // A V4L2 camera: it gives frames at its own rate until the run stops.
    if (!fs::exists(p)) throw std::runtime_error(p.string() + ": no such camera (no V4L2 device at that path)");
    cap_ = std::make_unique<cv::VideoCapture>(p.string(), cv::CAP_V4L2);
    if (!cap_->isOpened()) throw std::runtime_error(p.string() + ": the V4L2 camera cannot be opened (in use, or no permission?)");
    cap_->set(cv::CAP_PROP_FRAME_WIDTH, 1280);
    cap_->set(cv::CAP_PROP_FRAME_HEIGHT, 720);
    live_ = true;
  } else {
    if (!fs::exists(p)) throw std::runtime_error(p.string() + ": no such video file or image folder");
    // FFmpeg reads video files; letting OpenCV try every backend in turn would also start
    // GStreamer and the camera back-ends, which probe USB devices and leak doing it.
    const int api = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
    cap_ = std::make_unique<cv::VideoCapture>(p.string(), api);
    if (!cap_->isOpened()) throw std::runtime_error(p.string() + ": cannot be opened as a video");
  }
}

FrameReader::~FrameReader() = default;
FrameReader::FrameReader(FrameReader&&) noexcept = default;
FrameReader& FrameReader::operator=(FrameReader&&) noexcept = default;

cv::Mat FrameReader::next() {
  cv::Mat m;
  if (cap_) {
    cap_->read(m);
    return m;
  }
  if (i_ >= files_.size()) return m;
  const fs::path& f = files_[i_++];
  return io::read_image(f, cv::IMREAD_COLOR);
}

std::optional<long> frame_number(const fs::path& image) {
  const std::string stem = image.stem().string();
  const auto cut = stem.find_last_of("_-");
  const std::string digits = cut == std::string::npos ? stem : stem.substr(cut + 1);
  if (digits.empty() || digits.size() > 15 || !std::all_of(digits.begin(), digits.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    return std::nullopt;
  return std::stol(digits);
}

std::optional<std::vector<long>> frame_numbers(const std::vector<fs::path>& images) {
  if (images.empty()) return std::nullopt;  // a video or a camera: numbered in order
  std::vector<long> out;
  std::set<long> seen;
  for (const fs::path& p : images) {
    const std::optional<long> n = frame_number(p);
    if (!n || !seen.insert(*n).second) return std::nullopt;
    out.push_back(*n);
  }
  return out;
}

}  // namespace mcpl::vision
