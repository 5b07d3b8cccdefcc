#include "mvs/stereo/depth_fill.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "dataterms/view_evidence.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/core/parallel.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/exr_io.h"
#include "engine/image/map_io.h"

namespace semrec {
namespace fs = std::filesystem;

bool DepthFillOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  // Bounded so that tile_px · 2^(passes − 1) stays far from int overflow.
  if (tile_px < 1 || tile_px > 1024) return fail(fmt::format("fill tile_px = {} must be in [1, 1024]", tile_px));
  if (radius_px < 0 || radius_px > 1024)
    return fail(fmt::format("fill radius_px = {} must be in [0, 1024]", radius_px));
  if (passes < 1 || passes > 8) return fail(fmt::format("fill passes = {} must be in [1, 8]", passes));
  if (min_support < 3) return fail(fmt::format("fill min_support = {} must be >= 3 (a plane)", min_support));
  if (!(max_rel_residual > 0 && max_rel_residual < 1))
    return fail(fmt::format("fill max_rel_residual = {} must be in (0, 1)", max_rel_residual));
  if (!(min_inlier_share >= 0 && min_inlier_share <= 1))
    return fail(fmt::format("fill min_inlier_share = {} must be in [0, 1]", min_inlier_share));
  if (!(max_extrapolation >= 0 && max_extrapolation <= 10))
    return fail(fmt::format("fill max_extrapolation = {} must be in [0, 10]", max_extrapolation));
  if (!(confidence_scale > 0 && confidence_scale <= 1))
    return fail(fmt::format("fill confidence_scale = {} must be in (0, 1]", confidence_scale));
  return true;
}

DepthFillStats& DepthFillStats::operator+=(const DepthFillStats& o) {
  pixels += o.pixels;
  measured += o.measured;
  holes += o.holes;
  filled += o.filled;
  return *this;
}

LabelImage BestLabels(const FloatImage& scores, const LabelSet& labels, const std::string& source) {
  const std::vector<int> channel_map = MapScoreChannels(scores.channel_names, labels, source);
  const int num_labels = labels.size();
  const int channels = scores.channels();
  LabelImage best(scores.width, scores.height, kNoLabel);
  // Summed scores per label, then sky (index num_labels) and ignored (num_labels + 1).
  std::vector<float> sum(static_cast<size_t>(num_labels) + 2);
  const size_t pixels = static_cast<size_t>(scores.width) * static_cast<size_t>(scores.height);
  for (size_t p = 0; p < pixels; ++p) {
    std::fill(sum.begin(), sum.end(), 0.0f);
    const float* s = &scores.data[p * static_cast<size_t>(channels)];
    for (int c = 0; c < channels; ++c) {
      const int m = channel_map[c];
      sum[m >= 0 ? m : (m == kSkyChannel ? num_labels : num_labels + 1)] += s[c];
    }
    // Ties go to the lower index: labels before sky before ignored.
    const int arg = static_cast<int>(std::max_element(sum.begin(), sum.end()) - sum.begin());
    best.data[p] = arg < num_labels ? static_cast<std::uint16_t>(arg) : arg == num_labels ? 0 : kNoLabel;
  }
  return best;
}

namespace {

struct Support {
  std::vector<double> u, v, w, conf;  // pixel (centred, scaled), inverse depth, confidence
  void clear() { u.clear(), v.clear(), w.clear(), conf.clear(); }
};

// Plane 1/z = a·u + b·v + c through the support points flagged in `use`, by
// least squares; their mean inverse depth (a fronto-parallel patch) when they
// do not span a plane. Returns false when fewer than 3 points are used.
bool FitPlane(const Support& s, const std::vector<char>& use, Eigen::Vector3d* abc) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < s.w.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d a(s.u[i], s.v[i], 1.0);
    ata += a * a.transpose();
    atb += a * s.w[i];
    ++n;
  }
  if (n < 3) return false;
  // Points on a line (or one spot) leave the plane's tilt undetermined:
  // fall back to a fronto-parallel patch rather than extrapolate a guess.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(ata / n);
  if (eig.eigenvalues()(0) < 1e-4) {
    *abc = Eigen::Vector3d(0, 0, atb(2) / n);
    return true;
  }
  *abc = ata.ldlt().solve(atb);
  return true;
}

// Marks the inliers of `abc` in `use`; returns their number.
int MarkInliers(const Support& s, const Eigen::Vector3d& abc, double tol, std::vector<char>* use) {
  int n = 0;
  for (size_t i = 0; i < s.w.size(); ++i) {
    const double fit = abc(0) * s.u[i] + abc(1) * s.v[i] + abc(2);
    const bool in = fit > 0 && std::abs(s.w[i] - fit) <= tol * fit;
    (*use)[i] = in ? 1 : 0;
    n += in ? 1 : 0;
  }
  return n;
}

// One pass over the tiles of side `tile` with support radius `radius`.
void FillPass(const LabelImage& labels, const std::vector<float>& measured, const std::vector<float>& measured_conf,
              int tile, int radius, const DepthFillOptions& o, std::vector<float>* depth,
              std::vector<float>* conf, std::atomic<std::int64_t>* filled) {
  const int width = labels.width, height = labels.height;
  const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_y), [&](const tbb::blocked_range<int>& rows) {
    Support s;
    std::vector<double> sorted;  // the median's scratch, reused across fits
    std::vector<char> use;
    std::vector<std::uint16_t> pending;
    std::int64_t local_filled = 0;
    for (int ty = rows.begin(); ty < rows.end(); ++ty) {
      for (int tx = 0; tx < tiles_x; ++tx) {
        const int x0 = tx * tile, y0 = ty * tile;
        const int x1 = std::min(width, x0 + tile), y1 = std::min(height, y0 + tile);
        // Labels of the tile's holes, each once, in ascending order.
        pending.clear();
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const size_t p = static_cast<size_t>(y) * width + x;
            const std::uint16_t l = labels.data[p];
            if ((*depth)[p] > 0 || l == 0 || l == kNoLabel) continue;
            if (std::find(pending.begin(), pending.end(), l) == pending.end()) pending.push_back(l);
          }
        std::sort(pending.begin(), pending.end());
        const int wx0 = std::max(0, x0 - radius), wy0 = std::max(0, y0 - radius);
        const int wx1 = std::min(width, x1 + radius), wy1 = std::min(height, y1 + radius);
        const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
        const double scale = 1.0 / (tile + 2.0 * radius);
        for (std::uint16_t l : pending) {
          s.clear();
          for (int y = wy0; y < wy1; ++y)
            for (int x = wx0; x < wx1; ++x) {
              const size_t p = static_cast<size_t>(y) * width + x;
              if (labels.data[p] != l || !(measured[p] > 0)) continue;
              s.u.push_back((x - cx) * scale);
              s.v.push_back((y - cy) * scale);
              s.w.push_back(1.0 / measured[p]);
              s.conf.push_back(measured_conf.empty() ? 1.0 : measured_conf[p]);
            }
          const int support = static_cast<int>(s.w.size());
          if (support < o.min_support) continue;
          // Start from the median inverse depth (robust to a minority of
          // outliers), then refit on the inliers twice.
          sorted.assign(s.w.begin(), s.w.end());
          std::nth_element(sorted.begin(), sorted.begin() + support / 2, sorted.end());
          Eigen::Vector3d abc(0, 0, sorted[support / 2]);
          use.assign(support, 1);
          int inliers = MarkInliers(s, abc, 3 * o.max_rel_residual, &use);
          bool ok = true;
          for (int round = 0; round < 2 && ok; ++round) {
            ok = FitPlane(s, use, &abc);
            if (ok) inliers = MarkInliers(s, abc, o.max_rel_residual, &use);
          }
          if (!ok || inliers < o.min_support || inliers < o.min_inlier_share * support) continue;
          double w_min = 1e300, w_max = 0, conf_sum = 0;
          for (int i = 0; i < support; ++i) {
            if (!use[i]) continue;
            w_min = std::min(w_min, s.w[i]);
            w_max = std::max(w_max, s.w[i]);
            conf_sum += s.conf[i];
          }
          // In inverse depth: z ≤ z_max·(1+e) ⇔ w ≥ w_min/(1+e), and z ≥ z_min/(1+e) ⇔ w ≤ w_max·(1+e).
          const double lo = w_min / (1 + o.max_extrapolation), hi = w_max * (1 + o.max_extrapolation);
          const float c = static_cast<float>(o.confidence_scale * conf_sum / inliers);
          for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
              const size_t p = static_cast<size_t>(y) * width + x;
              if (labels.data[p] != l || (*depth)[p] > 0) continue;
              const double w = abc(0) * (x - cx) * scale + abc(1) * (y - cy) * scale + abc(2);
              if (!(w >= lo && w <= hi)) continue;
              (*depth)[p] = static_cast<float>(1.0 / w);
              if (conf) (*conf)[p] = c;
              ++local_filled;
            }
        }
      }
    }
    *filled += local_filled;
  });
}

}  // namespace

DepthFillStats FillDepthInSegments(const LabelImage& labels, const DepthFillOptions& options, FloatImage* depth,
                                   FloatImage* confidence) {
  SEMREC_CHECK(depth != nullptr && depth->channels() == 1, "FillDepthInSegments needs a one-channel depth map");
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (depth->width != labels.width || depth->height != labels.height)
    throw ValueError(fmt::format("depth fill: depth map is {}x{} but the label image {}x{}", depth->width,
                                 depth->height, labels.width, labels.height));
  const bool with_conf = confidence != nullptr && !confidence->empty();
  if (with_conf && (confidence->width != depth->width || confidence->height != depth->height ||
                    confidence->channels() != 1))
    throw ValueError(fmt::format("depth fill: confidence map is {}x{}x{} but the depth map {}x{}",
                                 confidence->width, confidence->height, confidence->channels(), depth->width,
                                 depth->height));
  DepthFillStats stats;
  stats.pixels = static_cast<std::int64_t>(depth->data.size());
  for (size_t p = 0; p < depth->data.size(); ++p) {
    if (depth->data[p] > 0) {
      ++stats.measured;
    } else if (labels.data[p] != 0 && labels.data[p] != kNoLabel) {
      ++stats.holes;
    }
  }
  const std::vector<float> measured = depth->data;
  const std::vector<float> measured_conf = with_conf ? confidence->data : std::vector<float>{};
  std::atomic<std::int64_t> filled{0};
  for (int k = 0; k < options.passes; ++k)
    FillPass(labels, measured, measured_conf, options.tile_px << k, options.radius_px << k, options,
             &depth->data, with_conf ? &confidence->data : nullptr, &filled);
  stats.filled = filled.load();
  return stats;
}

DepthFillStats FillDepthMaps(const Dataset& dataset, const fs::path& out_root, const DepthFillOptions& options,
                             Progress* progress, const std::atomic<bool>* cancel) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  const int n = static_cast<int>(dataset.views.size());
  std::vector<DepthFillStats> per_view(static_cast<size_t>(n));
  // Only views with both maps are work; the others are done as they are.
  std::vector<int> todo;
  for (int i = 0; i < n; ++i)
    if (!dataset.views[i].depth_path.empty() && !dataset.views[i].scores_path.empty()) todo.push_back(i);
  if (progress) progress->Advance(static_cast<std::uint64_t>(n) - todo.size());
  const int skipped = ParallelForEachIndexUntilCancelled(static_cast<int>(todo.size()), cancel, [&](int k) {
    const int i = todo[static_cast<size_t>(k)];
    const View& view = dataset.views[i];
    FloatImage depth = ReadDepthMap(view.depth_path);
    FloatImage confidence = view.confidence_path.empty() ? FloatImage(depth.width, depth.height, {"confidence"}, 0.0f)
                                                         : ReadConfidenceMap(view.confidence_path);
    if (view.confidence_path.empty())
      for (size_t p = 0; p < depth.data.size(); ++p) confidence.data[p] = depth.data[p] > 0 ? 1.0f : 0.0f;
    const FloatImage scores = ReadExr(view.scores_path);
    if (scores.width != depth.width || scores.height != depth.height)
      throw ValueError(fmt::format("depth fill: score map {} is {}x{} but depth map {} is {}x{}",
                                   view.scores_path.string(), scores.width, scores.height,
                                   view.depth_path.string(), depth.width, depth.height));
    const LabelImage labels = BestLabels(scores, dataset.labels, view.scores_path.string());
    per_view[i] = FillDepthInSegments(labels, options, &depth, &confidence);
    WriteConfidenceMap(SemrecMapPath(out_root, MapKind::kConfidence, view.name), confidence);
    WriteDepthMap(SemrecMapPath(out_root, MapKind::kDepth, view.name), depth);
    if (progress) progress->Advance();
  });
  if (skipped > 0)
    throw CancelledError(fmt::format("depth fill: cancelled; {} of {} views filled",
                                     static_cast<int>(todo.size()) - skipped, n));
  DepthFillStats total;
  for (const DepthFillStats& s : per_view) total += s;
  return total;
}

}  // namespace semrec
