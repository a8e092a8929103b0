#include "mcpl/io/image_file.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cctype>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace mcpl::io {

namespace {

bool starts(const std::vector<unsigned char>& b, std::size_t at, const char* s) {
  const std::size_t n = std::strlen(s);
  return b.size() >= at + n && std::memcmp(b.data() + at, s, n) == 0;
}

// The formats mcpl reads images in, by their first bytes, exactly as OpenCV's decoders tell
// them; nullptr for any other. OpenCV would otherwise try every decoder it was built with on
// whatever a file holds (JPEG 2000, OpenEXR, GDCM's DICOM, GDAL's hundred raster formats on
// Debian), and fuzzing found two that fail badly: a 521-byte file GDAL took for a grid table and
// worked on for over a second, and a file with "DICM" at byte 128 that GDCM asserted on, which
// aborts the program. A file one of ours and DICOM at once is refused too: OpenCV would pick
// DICOM's decoder before some of ours.
const char* format_of(const std::vector<unsigned char>& b) {
  if (starts(b, 128, "DICM")) return nullptr;
  if (starts(b, 0, "\x89PNG\r\n\x1a\n")) return "PNG";
  if (starts(b, 0, "\xff\xd8\xff")) return "JPEG";
  if (starts(b, 0, "BM")) return "BMP";
  if ((b.size() >= 4 && b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) || (b.size() >= 4 && b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42))
    return "TIFF";
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2])) return "PNM";
  if (starts(b, 0, "RIFF") && starts(b, 8, "WEBP")) return "WebP";
  return nullptr;
}

}  // namespace

cv::Mat read_image(const std::filesystem::path& file, int flags) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw ImageFileError(file.string() + ": no such image file");
  std::ifstream in(file, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) throw ImageFileError(file.string() + ": cannot be read");
  const char* format = format_of(bytes);
  if (!format) throw ImageFileError(file.string() + ": not a PNG, JPEG, BMP, TIFF, PNM or WebP image (its first bytes are none of theirs)");
  if (std::strcmp(format, "PNG") == 0) {
    // A PNG cut short (a copy or a write that stopped) has no IEND chunk at its end: said here in
    // one message, before libpng prints its own error and OpenCV returns nothing.
    const std::size_t tail = bytes.size() < 1024 ? bytes.size() : 1024;
    const std::string end(reinterpret_cast<const char*>(bytes.data() + bytes.size() - tail), tail);
    if (end.find("IEND") == std::string::npos)
      throw ImageFileError(file.string() + ": a PNG cut short (" + std::to_string(bytes.size()) + " bytes and no IEND chunk at its end)");
  }
  if (std::strcmp(format, "PNG") == 0 && bytes.size() >= 24 && starts(bytes, 12, "IHDR")) {
    // The size IHDR claims, checked before OpenCV allocates it.
    const auto be32 = [&](std::size_t at) {
      return (std::uint64_t{bytes[at]} << 24) | (std::uint64_t{bytes[at + 1]} << 16) | (std::uint64_t{bytes[at + 2]} << 8) | std::uint64_t{bytes[at + 3]};
    };
    const std::uint64_t w = be32(16), h = be32(20);
    if (w * h > kMaxImagePixels)
      throw ImageFileError(file.string() + ": its header claims " + std::to_string(w) + " x " + std::to_string(h) +
                           " pixels, more than mcpl reads (" + std::to_string(kMaxImagePixels) + "): corrupt, or not a camera's image");
  }
  cv::Mat m;
  try {
    // imdecode, not imread: the bytes are read already, and it never hands a file to GDAL.
    m = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<unsigned char*>(bytes.data())), flags);
  } catch (const cv::Exception& e) {
    throw ImageFileError(file.string() + ": not a " + format + " image OpenCV reads (" + e.err + ")");
  }
  if (m.empty()) throw ImageFileError(file.string() + ": not a readable " + format + " image (corrupt or cut short)");
  return m;
}

}  // namespace mcpl::io
