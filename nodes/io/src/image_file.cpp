#include "mcpl/io/image_file.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <fstream>
#include <string>

namespace mcpl::io {

namespace {

// A PNG's size from its header (the signature, then IHDR: width and height, big-endian), or
// false when the file does not start as a PNG does (OpenCV then decides what it is).
bool png_size(const std::filesystem::path& file, std::uint64_t& width, std::uint64_t& height) {
  std::array<unsigned char, 24> h{};
  std::ifstream in(file, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()))) return false;
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (int i = 0; i < 8; ++i)
    if (h[static_cast<std::size_t>(i)] != signature[i]) return false;
  if (h[12] != 'I' || h[13] != 'H' || h[14] != 'D' || h[15] != 'R') return false;
  const auto be32 = [&](std::size_t at) {
    return (std::uint64_t{h[at]} << 24) | (std::uint64_t{h[at + 1]} << 16) | (std::uint64_t{h[at + 2]} << 8) | std::uint64_t{h[at + 3]};
  };
  width = be32(16);
  height = be32(20);
  return true;
}

}  // namespace

cv::Mat read_image(const std::filesystem::path& file, int flags) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw ImageFileError(file.string() + ": no such image file");
  std::uint64_t w = 0, h = 0;
  if (png_size(file, w, h) && w * h > kMaxImagePixels)
    throw ImageFileError(file.string() + ": its header claims " + std::to_string(w) + " x " + std::to_string(h) +
                         " pixels, more than mcpl reads (" + std::to_string(kMaxImagePixels) + "): corrupt, or not a camera's image");
  cv::Mat m;
  try {
    m = cv::imread(file.string(), flags);
  } catch (const cv::Exception& e) {
    throw ImageFileError(file.string() + ": not an image OpenCV reads (" + e.err + ")");
  }
  if (m.empty()) throw ImageFileError(file.string() + ": not a readable image (corrupt, cut short, or not a format OpenCV reads)");
  return m;
}

}  // namespace mcpl::io
