#pragma once
// Frames from a folder of images (by name), a video file, or a V4L2 camera (/dev/videoN): what
// the gaze pipeline and the human-pose camera nodes read. The folder's files are listed once,
// so a caller knows how many frames there are before reading them.
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
class VideoCapture;
}

namespace mcpl::vision {

class FrameReader {
 public:
  // Throws std::runtime_error naming the path when it is none of the three, or cannot be opened.
  explicit FrameReader(const std::filesystem::path& p);
  ~FrameReader();
  FrameReader(FrameReader&&) noexcept;
  FrameReader& operator=(FrameReader&&) noexcept;

  // The next frame (BGR), or an empty Mat at the end. Throws naming the file of an unreadable image.
  cv::Mat next();
  // A V4L2 camera: frames come at its own rate and never end.
  bool live() const { return live_; }
  // The image files of a folder (empty for a video or a camera).
  const std::vector<std::filesystem::path>& files() const { return files_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::vector<std::filesystem::path> files_;
  std::size_t i_ = 0;
  std::unique_ptr<cv::VideoCapture> cap_;
  bool live_ = false;
};

// The frame number in an image file's name: the digits after its last '_' or '-' (or the whole
// stem), as in 00_03_00004500.jpg; none when they are not all digits.
std::optional<long> frame_number(const std::filesystem::path& image);

// The frame numbers of a folder's images when every name has one and no two share one; none
// otherwise, and for no images (the frames are then numbered in order from 0).
std::optional<std::vector<long>> frame_numbers(const std::vector<std::filesystem::path>& images);

}  // namespace mcpl::vision
