#include <cmath>

#include <fmt/format.h>

#include "pipeline/reconstruct.h"

namespace semrec {

bool ReconstructOptions::Check(std::string* why) const {
  std::string sub;
  if (!dataterm.Check(&sub)) return why ? (*why = sub, false) : false;
  if (!grid.Check(&sub)) return why ? (*why = "GridChoiceOptions." + sub, false) : false;
  if (!solver.Check(&sub)) return why ? (*why = sub, false) : false;
  if (!(std::isfinite(smoothness) && smoothness > 0)) {
    if (why) *why = fmt::format("ReconstructOptions.smoothness = {} must be > 0", smoothness);
    return false;
  }
  if (coarse_levels < 0 || coarse_levels > 4) {
    if (why) *why = fmt::format("ReconstructOptions.coarse_levels = {} must be in [0, 4]", coarse_levels);
    return false;
  }
  if (coarse_iterations < 1) {
    if (why)
      *why = fmt::format("ReconstructOptions.coarse_iterations = {} must be >= 1", coarse_iterations);
    return false;
  }
  if (!object_prior.empty()) {
    if (dataterm.kind == DataTermKind::kTsdf) {
      if (why) *why = "ReconstructOptions.object_prior needs a solver data term (tvflux or semantic), not tsdf";
      return false;
    }
    if (!(std::isfinite(object_prior_scale) && object_prior_scale > 0)) {
      if (why)
        *why = fmt::format("ReconstructOptions.object_prior_scale = {} must be > 0", object_prior_scale);
      return false;
    }
    if (object_pose && !(object_pose->center_m.allFinite() && std::isfinite(object_pose->yaw_deg) &&
                         object_pose->scale > 0 && std::isfinite(object_pose->scale))) {
      if (why) *why = fmt::format("ReconstructOptions.object_pose = {} must be finite with scale > 0",
                                  object_pose->ToString());
      return false;
    }
  }
  if (checkpoint_interval < 0) {
    if (why)
      *why = fmt::format("ReconstructOptions.checkpoint_interval = {} must be >= 0",
                         checkpoint_interval);
    return false;
  }
  return true;
}

nlohmann::json ReconstructOptions::ToJson() const {
  nlohmann::json roi = nullptr;
  if (!grid.roi.isEmpty())
    roi = {{grid.roi.min().x(), grid.roi.min().y(), grid.roi.min().z()},
           {grid.roi.max().x(), grid.roi.max().y(), grid.roi.max().z()}};
  return {{"dataterm", dataterm.ToJson()},
          {"grid",
           {{"voxel_size_m", grid.voxel_size_m},
            {"max_voxels", grid.max_voxels},
            {"roi", roi},
            {"point_percentile", grid.point_percentile},
            {"point_margin", grid.point_margin}}},
          {"prior", prior},
          {"smoothness", smoothness},
          {"ground_below_grid", ground_below_grid},
          {"solver",
           {{"max_iterations", solver.max_iterations},
            {"gap_tolerance", solver.gap_tolerance},
            {"residual_tolerance", solver.residual_tolerance},
            {"check_interval", solver.check_interval},
            {"relaxation_theta", solver.relaxation_theta}}},
          {"coarse_levels", coarse_levels},
          {"coarse_iterations", coarse_iterations},
          {"checkpoint_interval", checkpoint_interval},
          {"resume", resume},
          {"max_memory_bytes", max_memory_bytes},
          {"object_prior",
           object_prior.empty() ? nlohmann::json(nullptr)
                                : nlohmann::json{{"file", object_prior.string()},
                                                 {"label", object_label},
                                                 {"transitions", object_transitions},
                                                 {"pose", object_pose ? nlohmann::json(object_pose->ToString())
                                                                      : nlohmann::json("estimated")},
                                                 {"scale", object_prior_scale}}}};
}

nlohmann::json ReconstructOptions::ResultSignature() const {
  nlohmann::json j = ToJson();
  j["dataterm"].erase("evidence_budget_mib");
  j.erase("checkpoint_interval");
  j.erase("resume");
  j.erase("max_memory_bytes");
  return j;
}

}  // namespace semrec
