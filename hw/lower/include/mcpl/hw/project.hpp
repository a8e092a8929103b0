#pragma once
// What every lowered project has, whatever graph it lowers (docs/lowering.md): the folder written
// beside its target and renamed into place, the kernels copied from the source tree, the
// dataflow macros' header, the testbench's reader of a recorded CPU run (MCPLREC1), region.json
// and the Vitis script. graphs/pose and graphs/gaze lower their own regions through it.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mcpl/hw/dataflow.hpp"

namespace mcpl::hw {

// A project's folder, written under a temporary name beside `out` and renamed into place by
// commit(): a failed lowering never leaves a half-written project that looks complete, and the
// old project stays until the new one is whole. Refuses an `out` that is a file, or a folder
// that holds something other than a project of ours (no region.json).
class ProjectFolder {
 public:
  explicit ProjectFolder(std::filesystem::path out);
  ~ProjectFolder();  // removes the temporary folder when commit() was not reached
  ProjectFolder(const ProjectFolder&) = delete;
  ProjectFolder& operator=(const ProjectFolder&) = delete;

  // A file of the project, `relative` to its root.
  void write(const std::filesystem::path& relative, const std::string& text);
  // Every file under source_dir/from into the project's `to` (folder pairs), then single files.
  void copy_trees(const std::filesystem::path& source_dir, const std::vector<std::pair<std::string, std::string>>& trees,
                  const std::vector<std::pair<std::string, std::string>>& files = {});
  const std::filesystem::path& staging() const { return tmp_; }
  void commit();

 private:
  std::filesystem::path out_, tmp_;
  bool committed_ = false;
};

// src/mcpl_dataflow.h: the region's three macros as plain calls for Vitis (our hls_stream.h
// defines them for simulation).
extern const char* const kDataflowHeader;
// tb/record.h: the testbench's reader of a recording (RecordWriter's format).
extern const char* const kRecordHeader;

// The top function's declaration, for a testbench.
std::string top_declaration(const Region& r);
// The region as data (processes, streams, ports), as checked against the dataflow rules.
nlohmann::json region_json(const Region& r);

struct VitisScript {
  std::string project;          // open_project's name
  std::string part = "xczu9eg-ffvb1156-2-e";  // the ZCU102's
  double clock_mhz = 200;
  std::string numeric;          // the recording's formats, said in a comment
  std::string define;           // a -D the region is built with ("" for the design's formats)
};
// run_hls.tcl: C simulation, synthesis, co-simulation and the IP export of src/region.cpp with
// tb/tb.cpp on tb/record.bin.
std::string vitis_tcl(const VitisScript& s);

// A recording of a CPU run for a testbench: "MCPLREC1", then entries of a u32 name length, the
// name, a u64 byte count and the bytes (plain data, little-endian as the host that writes them:
// the testbench runs on the same kind of host). Entry names may hold the call's number.
class RecordWriter {
 public:
  explicit RecordWriter(const std::filesystem::path& file);
  ~RecordWriter();  // without close(): the temporary removed, the file as it was
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  template <class T>
  void put(const std::string& name, const T* data, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  template <class T>
  void put(const std::string& name, const T& one) {
    put(name, &one, 1);
  }
  template <class T>
  void put(const std::string& name, const std::vector<T>& v) {
    put(name, v.data(), v.size());
  }
  // The entries written so far (name, bytes): the manifest's.
  const nlohmann::json& entries() const { return entries_; }
  void close();

 private:
  void put_bytes(const std::string& name, const char* data, std::uint64_t bytes);
  std::filesystem::path file_, tmp_;
  std::ofstream out_;
  nlohmann::json entries_ = nlohmann::json::array();
  bool closed_ = false;
};

}  // namespace mcpl::hw
