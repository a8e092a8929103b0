#include "mcpl/pose/report.hpp"

#include "mcpl/io/atomic_file.hpp"

#include <opencv2/imgcodecs.hpp>
#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "mcpl/geometry/eigen.hpp"
#include "mcpl/viz/overlay.hpp"

namespace mcpl::pose {

Report make_report(const Problem& p, const EstimateResult& r) {
  return make_report(p, r, metrics::make_model_info(p.model));
}

Report make_report(const Problem& p, const EstimateResult& r, const std::vector<metrics::PartModelInfo>& info) {
  Report rep;
  rep.per_iteration_ms = steady_ms(r.iteration_ms);
  const auto poses = part_poses(p, r.estimates);
  rep.has_truth = true;
  bool all_found = true;
  for (std::size_t i = 0; i < p.parts.size(); ++i) {
    PartResult pr;
    pr.name = p.parts[i].name;
    pr.estimate = poses[i];
    pr.symmetric = info[i].symmetry.has_value();
    const PartMap& pm = p.parts[i];
    const raster::UnarySetup& unary = *p.nodes[pm.node].unary;
    raster::RasterMemory<double> mem(unary.window);
    pr.phi_estimate = raster::evaluate_unary(unary, {0, r.estimates[pm.node]}, mem).phi;
    if (const scene::PartAnnotation* a = p.frame.part(pr.name)) {
      pr.has_truth = true;
      const Eigen::Isometry3d node_truth = a->camera_T_part * pm.node_T_part.inverse();
      pr.phi_truth = raster::evaluate_unary(unary, {0, geometry::dual_quat_from_isometry(node_truth)}, mem).phi;
      pr.errors = metrics::part_errors(info[i], pr.estimate, a->camera_T_part);
      all_found = all_found && pr.errors.add_s_cm < kSuccessAddSCm;
    } else {
      rep.has_truth = false;
    }
    rep.parts.push_back(std::move(pr));
  }
  rep.success = rep.has_truth && all_found;
  return rep;
}

namespace {
std::vector<double> pose7(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.rotation());
  return {t.translation().x(), t.translation().y(), t.translation().z(), q.w(), q.x(), q.y(), q.z()};
}
std::string hex(std::uint64_t h) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}
}  // namespace

std::string report_text(const Problem& p, const EstimateResult& r, const Report& rep) {
  std::ostringstream s;
  s << std::fixed;
  s << to_string(p.design.synth.algorithm) << " on " << p.frame.id << ": " << p.iterations() << " iterations, " << p.particles()
    << " particles, " << std::setprecision(1) << rep.per_iteration_ms << " ms per iteration (steady state), " << r.renders << " renders\n";
  s << std::left << std::setw(30) << "part" << std::right << std::setw(44) << "pose [x y z qw qx qy qz]";
  if (rep.has_truth) s << std::setw(11) << "trans cm" << std::setw(11) << "rot deg" << std::setw(11) << "ADD-S cm" << std::setw(11) << "phi est" << std::setw(11) << "phi truth";
  s << "\n";
  for (const PartResult& pr : rep.parts) {
    s << std::left << std::setw(30) << pr.name << std::right << " ";
    std::ostringstream pose;
    pose << std::fixed << std::setprecision(3);
    for (double x : pose7(pr.estimate)) pose << std::setw(6) << x << " ";
    s << std::setw(43) << pose.str();
    if (pr.has_truth)
      s << std::setprecision(2) << std::setw(11) << pr.errors.trans_err_cm << std::setw(11) << pr.errors.rot_err_sym_deg
        << (pr.symmetric ? "*" : " ") << std::setw(10) << pr.errors.add_s_cm << std::scientific << std::setprecision(2) << std::setw(11)
        << pr.phi_estimate << std::setw(11) << pr.phi_truth << std::fixed;
    s << "\n";
  }
  if (rep.has_truth) {
    bool any_sym = false;
    for (const PartResult& pr : rep.parts) any_sym = any_sym || pr.symmetric;
    if (any_sym) s << "(* about the part's symmetry axis: turns about it are not an error)\n";
    s << (rep.success ? "found" : "not found") << ": every part's ADD-S " << (rep.success ? "is" : "is not all") << " under "
      << std::setprecision(0) << kSuccessAddSCm << " cm\n";
  }
  s << "output hash: " << hex(r.output_hash) << "\n";
  return s.str();
}

nlohmann::json report_json(const Problem& p, const EstimateResult& r, const Report& rep) {
  nlohmann::json j;
  j["algorithm"] = to_string(p.design.synth.algorithm);
  j["object"] = p.model.name();
  j["scene"] = p.frame.id;
  j["iterations"] = p.iterations();
  j["particles"] = p.particles();
  j["raster_cores"] = p.design.synth.raster_cores;
  j["pairwise_cores"] = p.design.synth.pairwise_cores;
  j["per_iteration_ms"] = rep.per_iteration_ms;
  j["iteration_ms"] = r.iteration_ms;
  j["renders"] = r.renders;
  j["output_hash"] = hex(r.output_hash);
  if (rep.has_truth) j["success"] = rep.success;
  nlohmann::json parts = nlohmann::json::array();
  for (const PartResult& pr : rep.parts) {
    nlohmann::json q;
    q["name"] = pr.name;
    q["pose"] = pose7(pr.estimate);
    q["symmetric"] = pr.symmetric;
    q["phi_estimate"] = pr.phi_estimate;
    if (pr.has_truth) {
      q["trans_err_cm"] = pr.errors.trans_err_cm;
      q["rot_err_deg"] = pr.errors.rot_err_sym_deg;
      q["rot_err_full_deg"] = pr.errors.rot_err_deg;
      q["add_s_cm"] = pr.errors.add_s_cm;
      q["add_cm"] = pr.errors.add_cm;
      q["phi_truth"] = pr.phi_truth;
    } else {
      q["trans_err_cm"] = nullptr;
      q["rot_err_deg"] = nullptr;
      q["add_s_cm"] = nullptr;
    }
    parts.push_back(q);
  }
  j["parts"] = parts;
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) == 0) j["peak_rss_mb"] = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
  if (r.run) {
    j["executor"] = r.run->profile.executor;
    j["threads"] = r.run->profile.threads;
  }
  return j;
}

void write_overlay(const Problem& p, const Report& rep, const std::string& png) {
  std::vector<viz::DrawnPart> drawn;
  for (std::size_t i = 0; i < rep.parts.size(); ++i) {
    const model::Part& part = p.model.parts()[i];
    drawn.push_back({part.name, part.mesh.vertices, part.mesh.triangles, rep.parts[i].estimate});
  }
  std::ostringstream title;
  title << p.frame.id << "  " << to_string(p.design.synth.algorithm) << " estimate";
  if (rep.has_truth) {
    double worst = 0;
    for (const PartResult& pr : rep.parts) worst = std::max(worst, pr.errors.add_s_cm);
    title << std::fixed << std::setprecision(2) << "  worst ADD-S " << worst << " cm";
  }
  const cv::Mat pic = viz::draw_overlay(p.picture, p.picture_camera, drawn, viz::OverlayStyle::wireframe, title.str());
  io::write_image(png, pic);
}

}  // namespace mcpl::pose
