#pragma once
// Images read whole or refused with one message; every image mcpl reads goes here. cv::imread
// alone returns an empty matrix for a file it cannot decode, but throws cv::Exception (not a
// std::runtime_error) for a header claiming more than 2^30 pixels and allocates whatever a header
// claims below that before it finds the data missing (a corrupt 40 000 x 40 000 PNG header made a
// reader throw OpenCV's assertion text: fuzzing found it; 30 000 x 30 000 allocates 1.8 GB), and
// it tries every decoder it has on any file, GDAL's too (image_file.cpp).
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <filesystem>
#include <stdexcept>

namespace mcpl::io {

class ImageFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The most pixels an image mcpl reads may have (16384 x 16384): a PNG claiming more is refused
// from its header, before anything is allocated.
constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 28;

// The image (PNG, JPEG, BMP, TIFF, PNM or WebP, told by its first bytes), decoded with
// cv::imread's flags. Throws ImageFileError naming the file when it is missing, another format,
// too large, or not decodable (corrupt, cut short).
cv::Mat read_image(const std::filesystem::path& file, int flags);

}  // namespace mcpl::io
