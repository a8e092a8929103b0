#pragma once
// Files written whole or not at all: every file mcpl writes goes to a temporary name beside it
// and is renamed over it once complete, so a failed or interrupted command never leaves a
// truncated file that looks complete (a rename within a folder is atomic on POSIX), and an old
// file stays until its replacement is whole.
#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace mcpl::io {

// The temporary a file is written under before it is renamed: ".<name>.part-<pid>" in the same
// folder (hidden, and never a name mcpl reads).
std::filesystem::path temporary_for(const std::filesystem::path& file);

// Writes `bytes` to `file` (its folder created): through the temporary, then renamed. Throws
// std::runtime_error naming the file on any failure, leaving neither the temporary nor a partial
// file.
void write_file(const std::filesystem::path& file, std::string_view bytes);

// An image in the format of its extension (.png, .jpg, .exr, ...), with cv::imwrite's
// parameters, the same way.
void write_image(const std::filesystem::path& file, const cv::Mat& image, const std::vector<int>& params = {});

// A file written as a stream, for writers that do not hold it all in memory: write to stream(),
// then commit(). Destroyed without commit() (an exception, an interrupt), it removes its
// temporary and the file keeps what it held before.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path file);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ofstream& stream() { return out_; }
  void commit();

 private:
  std::filesystem::path file_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace mcpl::io
