#include "engine/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/core/errors.h"
#include "engine/eval/nearest_neighbors.h"

namespace semrec {
namespace {

std::vector<double> Distances(const std::vector<Eigen::Vector3d>& from, const PointIndex& to) {
  std::vector<double> d(from.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, from.size(), 1024),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i < r.end(); ++i) d[i] = to.NearestDistance(from[i]);
                    });
  return d;
}

double ShareWithin(const std::vector<double>& d, double tau) {
  if (d.empty()) return 0.0;
  size_t n = 0;
  for (double x : d) n += x <= tau ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(d.size());
}

}  // namespace

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t n = values.size();
  size_t rank = static_cast<size_t>(std::ceil(q * static_cast<double>(n)));
  rank = std::clamp<size_t>(rank, 1, n);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                   values.end());
  return values[rank - 1];
}

DistanceStats Stats(const std::vector<double>& d) {
  DistanceStats s;
  s.count = static_cast<std::int64_t>(d.size());
  if (d.empty()) return s;
  double sum = 0;
  for (double x : d) sum += x;
  s.mean_m = sum / static_cast<double>(d.size());
  s.median_m = Percentile(d, 0.5);
  s.p90_m = Percentile(d, 0.9);
  return s;
}

SurfaceMetrics ComputeSurfaceMetrics(const std::vector<Eigen::Vector3d>& result,
                                     const std::vector<Eigen::Vector3d>& gt,
                                     const std::vector<double>& tau_m) {
  const PointIndex gt_index(gt), result_index(result);
  const std::vector<double> acc = Distances(result, gt_index);
  const std::vector<double> comp = Distances(gt, result_index);
  SurfaceMetrics m;
  m.accuracy = Stats(acc);
  m.completeness = Stats(comp);
  m.tau_m = tau_m;
  std::sort(m.tau_m.begin(), m.tau_m.end());
  for (double tau : m.tau_m) {
    const double p = ShareWithin(acc, tau), r = ShareWithin(comp, tau);
    m.precision.push_back(p);
    m.recall.push_back(r);
    m.f_score.push_back(p + r > 0 ? 2 * p * r / (p + r) : 0.0);
  }
  return m;
}

std::vector<int> MatchLabelsByName(const LabelSet& gt, const LabelSet& result) {
  std::vector<int> map(static_cast<size_t>(result.size()), -1);
  for (int r = 0; r < result.size(); ++r) map[r] = gt.Find(result[r].name);
  return map;
}

VolumeMetrics ComputeVolumeMetrics(const LabelSet& gt_labels, std::span<const std::int32_t> gt,
                                   const LabelSet& result_labels,
                                   std::span<const std::int32_t> result_on_gt) {
  SEMREC_CHECK(gt.size() == result_on_gt.size(), "{} GT voxels vs {} result voxels", gt.size(),
               result_on_gt.size());
  const int ng = gt_labels.size(), nr = result_labels.size();
  VolumeMetrics m;
  for (const auto& l : gt_labels.labels()) m.gt_names.push_back(l.name);
  for (const auto& l : result_labels.labels()) m.result_names.push_back(l.name);
  m.confusion.assign(static_cast<size_t>(ng), std::vector<std::int64_t>(static_cast<size_t>(nr), 0));
  for (size_t i = 0; i < gt.size(); ++i) {
    const int g = gt[i], r = result_on_gt[i];
    SEMREC_CHECK(g >= 0 && g < ng && r >= 0 && r < nr, "voxel {}: labels {} / {} out of range",
                 i, g, r);
    ++m.confusion[g][r];
  }
  const std::vector<int> match = MatchLabelsByName(gt_labels, result_labels);
  std::int64_t correct = 0, total = static_cast<std::int64_t>(gt.size());
  m.iou.assign(static_cast<size_t>(ng), std::nullopt);
  double sum = 0;
  int counted = 0;
  for (int g = 0; g < ng; ++g) {
    std::int64_t gt_count = 0, result_count = 0, both = 0;
    for (int r = 0; r < nr; ++r) {
      gt_count += m.confusion[g][r];
      if (match[r] == g) {
        both += m.confusion[g][r];
        for (int g2 = 0; g2 < ng; ++g2) result_count += m.confusion[g2][r];
      }
    }
    correct += both;
    const std::int64_t uni = gt_count + result_count - both;
    if (uni == 0) continue;
    m.iou[g] = static_cast<double>(both) / static_cast<double>(uni);
    if (g == 0) {
      m.free_iou = m.iou[g];
    } else {
      sum += *m.iou[g];
      ++counted;
    }
  }
  m.miou = counted > 0 ? sum / counted : 0.0;
  m.overall_accuracy = total > 0 ? static_cast<double>(correct) / static_cast<double>(total) : 0.0;
  return m;
}

HiddenRecallDetails HiddenRecallByPair(const std::vector<InterfaceSample>& gt,
                                       const std::vector<InterfaceSample>& result, double tau_m) {
  auto key = [](const InterfaceSample& s) { return std::minmax(s.label_lo, s.label_hi); };
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<Eigen::Vector3d>> by_pair;
  std::vector<Eigen::Vector3d> all;
  for (const auto& s : result) by_pair[key(s)].push_back(s.position_m), all.push_back(s.position_m);
  std::map<std::pair<std::int32_t, std::int32_t>, PointIndex> index;
  for (auto& [k, pts] : by_pair) index.emplace(k, PointIndex(std::move(pts)));
  const PointIndex any(std::move(all));
  std::map<std::pair<std::int32_t, std::int32_t>, std::pair<std::int64_t, std::int64_t>> counts;
  std::int64_t hidden = 0, found = 0, near_any = 0;
  for (const auto& s : gt) {
    if (s.visible) continue;
    ++hidden;
    auto& [h, f] = counts[key(s)];
    ++h;
    const auto it = index.find(key(s));
    if (it != index.end() && it->second.NearestDistance(s.position_m) <= tau_m) ++f, ++found;
    if (any.NearestDistance(s.position_m) <= tau_m) ++near_any;
  }
  HiddenRecallDetails out;
  for (const auto& [k, hf] : counts)
    out.per_pair.push_back({k.first, k.second, hf.first, static_cast<double>(hf.second) / hf.first});
  if (hidden > 0) {
    out.semantic = static_cast<double>(found) / static_cast<double>(hidden);
    out.geometric = static_cast<double>(near_any) / static_cast<double>(hidden);
  }
  return out;
}

}  // namespace semrec
