// `semrec eval`: a result volume against a synthetic GT folder (or any GT
// volume), metrics as defined in docs/evaluation.md.
//
//   EvalOptions o;  o.gt = "D";  o.result = "D/gt_labels.vdb";  o.json_out = "e.json";
//   EvalReport r = RunEval(o);          // r.surface.f_score[...], r.volume.miou, ...
//   fmt::print("{}", FormatEvalTable(r));
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/eval/interface_samples.h"
#include "engine/eval/metrics.h"
#include "engine/eval/reproj.h"
#include "engine/volume/labeled_volume.h"

namespace semrec {

struct EvalOptions {
  // GT: a synthetic dataset folder (gt_labels.vdb + gt_samples.ply) or a .vdb.
  // May be empty when reproj.views is set: real photos have label images but
  // no 3D ground truth, and only reproj_miou is computed.
  std::filesystem::path gt;
  // The result volume (.vdb).
  std::filesystem::path result;
  // Where to write the JSON report (empty = none).
  std::filesystem::path json_out;
  // Distance threshold of precision / recall / F / hidden_recall in metres; 0 = 2 GT voxels.
  double tau_m = 0.0;
  // Thresholds of the curves, in GT voxels.
  std::vector<double> curve_tau_voxels = {0.5, 1, 1.5, 2, 3, 4, 6, 8};
  // reproj_miou: the result rendered into these views (reproj.views empty = skipped).
  ReprojOptions reproj;
  bool Check(std::string* why) const;
};

struct EvalReport {
  // False when no GT volume was given: only `reproj` holds results, and the
  // JSON and the table leave the volume and surface metrics out.
  bool has_gt = true;
  double tau_m = 0;
  double gt_voxel_size_m = 0;
  SurfaceMetrics surface;            // curves over curve thresholds (tau_m included)
  double precision = 0, recall = 0, f_score = 0;  // at tau_m
  VolumeMetrics volume;
  std::optional<double> hidden_recall;
  std::int64_t num_hidden_samples = 0;
  HiddenRecallDetails hidden;  // per GT label pair, and geometric (any labels)
  std::optional<ReprojReport> reproj;  // with options.reproj.views
  nlohmann::json ToJson() const;
};

// Metrics of `result` against `gt` (volume + its interface samples with
// visibility). The result is sampled at GT voxel centres; its own interface
// samples inside the GT grid bounds are the result surface.
EvalReport Evaluate(const LabeledVolume& gt, const std::vector<InterfaceSample>& gt_samples,
                    const LabeledVolume& result, const EvalOptions& options);

// Loads, evaluates (reprojection too when options.reproj.views is set), writes options.json_out (atomically) when set.
EvalReport RunEval(const EvalOptions& options);

std::string FormatEvalTable(const EvalReport& report);

}  // namespace semrec
