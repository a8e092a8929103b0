#include "mcpl/io/atomic_file.hpp"

#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <stdexcept>
#include <system_error>

namespace mcpl::io {

namespace fs = std::filesystem;

fs::path temporary_for(const fs::path& file) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of operator+ here.
  std::string name = ".";
  name += file.filename().string();
  name += ".part-";
  name += std::to_string(::getpid());
  return file.has_parent_path() ? file.parent_path() / name : fs::path(name);
}

namespace {

void make_parent(const fs::path& file) {
  if (!file.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot write '" + file.string() + "': cannot create the folder '" + file.parent_path().string() + "': " + ec.message());
}

void rename_into_place(const fs::path& tmp, const fs::path& file) {
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write '" + file.string() + "': " + ec.message());
  }
}

}  // namespace

void write_file(const fs::path& file, std::string_view bytes) {
  AtomicFile f(file);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

void write_image(const fs::path& file, const cv::Mat& image, const std::vector<int>& params) {
  if (image.empty()) throw std::runtime_error("cannot write '" + file.string() + "': the picture is empty");
  std::vector<unsigned char> buf;
  bool ok = false;
  try {
    ok = cv::imencode(file.extension().string(), image, buf, params);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write '" + file.string() + "': cannot encode the picture: " + e.what());
  }
  if (!ok) throw std::runtime_error("cannot write '" + file.string() + "': no picture format for the extension '" + file.extension().string() + "'");
  write_file(file, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

AtomicFile::AtomicFile(fs::path file) : file_(std::move(file)), tmp_(temporary_for(file_)) {
  make_parent(file_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write '" + file_.string() + "': cannot create a file in its folder");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void AtomicFile::commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good || out_.fail()) {
    std::error_code ec;
    fs::remove(tmp_, ec);
    throw std::runtime_error("cannot write '" + file_.string() + "': the write failed (is the disk full?)");
  }
  rename_into_place(tmp_, file_);
  committed_ = true;
}

}  // namespace mcpl::io
