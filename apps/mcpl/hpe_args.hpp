#pragma once
// The calibration options every mcpl hpe command shares (the file, the Panoptic camera type,
// the units, a subset of cameras).
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "mcpl/commands.hpp"
#include "mcpl/hpe/camera_node.hpp"
#include "mcpl/multiview/calibration.hpp"

namespace mcpl::cli {

struct CalibrationArgs {
  std::string file, type = "hd";
  double mm_per_unit = 0;
  std::string cameras;  // comma separated names; empty: all
  std::vector<multiview::Camera> read() const;
};

// --calibration (required unless `required` is false), --camera-type, --mm-per-unit, --cameras.
void add_calibration_args(CLI::App* a, CalibrationArgs& c, bool required = true);

// The camera node's networks: --thunder, --detector centernet|hog, --min-score (hpe detect and
// hpe camera).
void add_camera_node_args(CLI::App* a, hpe::CameraNodeOptions& o);

// mcpl hpe camera and mcpl hpe master (cmd_hpe_nodes.cpp).
void add_hpe_nodes(CLI::App* hpe, Command& selected);
// mcpl hpe show (cmd_hpe_show.cpp).
void add_hpe_show(CLI::App* hpe, Command& selected);

}  // namespace mcpl::cli
