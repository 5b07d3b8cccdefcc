// The metrics of `semrec eval` (definitions in docs/evaluation.md): surface
// distances both ways (accuracy, completeness), precision / recall / F-score
// at distance thresholds, volumetric confusion and IoU per class, and the
// recall of interfaces that no camera sees.
//
//   SurfaceMetrics s = ComputeSurfaceMetrics(result_points, gt_points, {0.1, 0.25, 0.5});
//   VolumeMetrics v = ComputeVolumeMetrics(gt_labels_set, gt_dense, result_set, result_on_gt);
//   HiddenRecallDetails h = HiddenRecallByPair(gt_samples, result_samples_in_gt_ids, 0.5);
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/label_set.h"
#include "engine/eval/interface_samples.h"

namespace semrec {

struct DistanceStats {
  double median_m = 0, mean_m = 0, p90_m = 0;
  std::int64_t count = 0;
};

struct SurfaceMetrics {
  DistanceStats accuracy;      // result samples -> nearest GT sample
  DistanceStats completeness;  // GT samples -> nearest result sample
  std::vector<double> tau_m;   // thresholds, ascending
  std::vector<double> precision, recall, f_score;  // one per tau
};

// Percentile by the nearest-rank rule on sorted values: the ceil(q n)-th
// smallest (q = 0.5 gives the lower median). 0 for an empty set.
double Percentile(std::vector<double> values, double q);
DistanceStats Stats(const std::vector<double>& distances);

// Distances to an empty set are +infinity (precision / recall 0).
SurfaceMetrics ComputeSurfaceMetrics(const std::vector<Eigen::Vector3d>& result,
                                     const std::vector<Eigen::Vector3d>& gt,
                                     const std::vector<double>& tau_m);

struct VolumeMetrics {
  std::vector<std::string> gt_names, result_names;
  // confusion[g][r]: voxels with GT label g and result label r.
  std::vector<std::vector<std::int64_t>> confusion;
  // Per GT label (index = GT label, 0 = free); nullopt when the class is in
  // neither volume (union empty).
  std::vector<std::optional<double>> iou;
  // Mean IoU over occupied GT labels with a non-empty union (free excluded).
  double miou = 0;
  std::optional<double> free_iou;
  double overall_accuracy = 0;  // share of voxels whose label names agree
};

// `gt` and `result_on_gt` are labels of the same voxels (the result sampled at
// GT voxel centres). Result labels are matched to GT labels by name; a result
// label with no GT namesake is never correct.
VolumeMetrics ComputeVolumeMetrics(const LabelSet& gt_labels, std::span<const std::int32_t> gt,
                                   const LabelSet& result_labels,
                                   std::span<const std::int32_t> result_on_gt);

// GT label index of each result label by name, -1 when absent.
std::vector<int> MatchLabelsByName(const LabelSet& gt, const LabelSet& result);

// The GT samples with visible == 0 against the result samples (labels
// already in GT ids): `semantic` is the share that have a result sample with
// the same unordered label pair within tau_m (hidden_recall), per_pair the same
// per GT label pair (lo < hi), `geometric` the share with a result sample of
// any label pair within tau_m (the only hidden recall a two-label result can
// have). Both nullopt when no GT sample is hidden.
struct HiddenPairRecall {
  std::int32_t label_lo = 0, label_hi = 0;
  std::int64_t hidden = 0;
  double recall = 0;
};
struct HiddenRecallDetails {
  std::vector<HiddenPairRecall> per_pair;  // sorted by pair
  std::optional<double> semantic;
  std::optional<double> geometric;
};
HiddenRecallDetails HiddenRecallByPair(const std::vector<InterfaceSample>& gt,
                                       const std::vector<InterfaceSample>& result, double tau_m);

}  // namespace semrec
