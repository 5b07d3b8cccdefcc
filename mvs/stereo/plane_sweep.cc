#include "mvs/stereo/plane_sweep.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include "engine/core/errors.h"
#include "mvs/stereo/depth_filters.h"
#include "mvs/stereo/homography_warp.h"
#include "mvs/stereo/stereo_io.h"
#include "mvs/stereo/zncc_cv.h"

namespace semrec {
namespace {

using stereo_detail::ReferenceStats;
using stereo_detail::WindowMoments;
using stereo_detail::WarpBilinear;
using stereo_detail::WindowStats;

// Rows per parallel task. Fixed (not derived from the thread count) so that
// the box filters' running sums start at the same rows for any thread count.
constexpr int kStripRows = 64;
constexpr float kNoCost = 4.0f;  // a neighbour that does not see the pixel on this plane
constexpr float kBadAgg = 2.0f;  // aggregated cost when no neighbour sees it (ZNCC = -1)
constexpr float kHuge = 1e9f;

// A family of parallel planes n·X = d in the reference camera frame.
struct PlaneFamily {
  Eigen::Vector3d normal;  // unit
  bool inverse = true;     // plane parameter is 1 / d (fronto-parallel) or d (ground)
  double p0 = 0, dp = 0;   // parameter of plane k: p0 + k * dp
  // s(x, y) = normal · K⁻¹ (x + 0.5, y + 0.5, 1) = sa x + sb y + sc; depth z = d / s.
  double sa = 0, sb = 0, sc = 1;
  double min_depth = 0, max_depth = 0;
  double Distance(double k) const {
    const double p = p0 + k * dp;
    return inverse ? 1.0 / p : p;
  }
};

struct Neighbor {
  Eigen::Matrix3d k;      // intrinsics (COLMAP pixel convention)
  Eigen::Matrix3d r;      // rotation neighbour-from-reference
  Eigen::Vector3d t;      // translation neighbour-from-reference
  cv::Mat image;          // CV_32F
};

cv::Mat AsMat(const FloatImage& img) {
  return cv::Mat(img.height, img.width, CV_32F, const_cast<float*>(img.data.data()));
}

void CheckView(const StereoView& v, const char* role) {
  if (v.camera.model != CameraModel::kPinhole && v.camera.model != CameraModel::kSimplePinhole)
    throw ValueError(fmt::format("{} view: camera model must be PINHOLE or SIMPLE_PINHOLE "
                                 "(undistort first)",
                                 role));
  if (v.grey.channels() != 1 || v.grey.width != v.camera.width || v.grey.height != v.camera.height)
    throw ValueError(fmt::format("{} view: grey image is {}x{}x{}, camera is {}x{} (one channel "
                                 "expected)",
                                 role, v.grey.width, v.grey.height, v.grey.channels(),
                                 v.camera.width, v.camera.height));
}

// Homography reference OpenCV pixel (x, y_local + row0) -> neighbour OpenCV pixel.
cv::Mat StripHomography(const Neighbor& n, const Eigen::Matrix3d& k_ref_inv,
                        const Eigen::Vector3d& normal, double d, int row0) {
  const Eigen::Matrix3d h = n.k * (n.r + n.t * normal.transpose() / d) * k_ref_inv;
  Eigen::Matrix3d to_colmap = Eigen::Matrix3d::Identity(), to_cv = Eigen::Matrix3d::Identity();
  to_colmap(0, 2) = 0.5;
  to_colmap(1, 2) = 0.5 + row0;
  to_cv(0, 2) = -0.5;
  to_cv(1, 2) = -0.5;
  const Eigen::Matrix3d m = to_cv * h * to_colmap;
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

struct SweepContext {
  const PlaneSweepOptions* o = nullptr;
  int width = 0, height = 0, radius = 0;
  cv::Mat ref;
  WindowStats stats;
  Eigen::Matrix3d k_ref_inv;
  std::vector<Neighbor> neighbors;
  std::vector<PlaneFamily> families;
};

// Sweeps rows [y0, y1) over every family; writes the best depth, its cost and
// confidence per pixel into the strip outputs.
void SweepStrip(const SweepContext& ctx, int y0, int y1, float* out_depth, float* out_conf) {
  const PlaneSweepOptions& o = *ctx.o;
  const int w = ctx.width, r = ctx.radius;
  const int e0 = std::max(0, y0 - r), e1 = std::min(ctx.height, y1 + r);
  const int rows = y1 - y0, n_px = rows * w;
  const int num_k = o.best_k, num_planes = o.num_planes;
  const cv::Mat ref_ext = ctx.ref.rowRange(e0, e1);
  cv::Mat warped, products, moments;
  std::vector<float> best(static_cast<size_t>(num_k) * n_px), agg(n_px), cnt(n_px), cost_row(w);
  std::vector<float> p2(n_px), p1(n_px), m1(n_px), m2(n_px), lo(n_px), hi(n_px);
  std::vector<int> idx(n_px);
  std::vector<float> best_cost(n_px, kHuge);
  std::fill(out_depth, out_depth + n_px, 0.0f);
  std::fill(out_conf, out_conf + n_px, 0.0f);

  // Update of the two lowest local minima without a branch per pixel (GCC 12
  // leaves it scalar; written with `&` it vectorised but the frame took as
  // long, 18 Dec, so the plain form stays).
  auto wta_step = [&](int k, const float* c) {
    for (int i = 0; i < n_px; ++i) {
      const bool is_min = p1[i] < p2[i] && p1[i] <= c[i];  // local minimum at plane k - 1
      const bool better = is_min && p1[i] < m1[i];
      const bool second = is_min && !better && p1[i] < m2[i];
      m2[i] = better ? m1[i] : (second ? p1[i] : m2[i]);
      m1[i] = better ? p1[i] : m1[i];
      idx[i] = better ? k - 1 : idx[i];
      lo[i] = better ? p2[i] : lo[i];
      hi[i] = better ? c[i] : hi[i];
      p2[i] = p1[i];
      p1[i] = c[i];
    }
  };

  for (const PlaneFamily& f : ctx.families) {
    std::fill(p2.begin(), p2.end(), kHuge);
    std::fill(p1.begin(), p1.end(), kHuge);
    std::fill(m1.begin(), m1.end(), kHuge);
    std::fill(m2.begin(), m2.end(), kHuge);
    std::fill(idx.begin(), idx.end(), -1);
    for (int k = 0; k < num_planes; ++k) {
      const double d = f.Distance(k);
      std::fill(best.begin(), best.end(), kNoCost);
      for (const Neighbor& n : ctx.neighbors) {
        const cv::Mat m = StripHomography(n, ctx.k_ref_inv, f.normal, d, e0);
        WarpBilinear(n.image, m.ptr<double>(0), e1 - e0, w, &warped);
        WindowMoments(ref_ext, warped, o.window_px, &products, &moments);
        const double* h = m.ptr<double>(0);
        const float u_max = static_cast<float>(n.image.cols - 1 - r);
        const float v_max = static_cast<float>(n.image.rows - 1 - r);
        const float rf = static_cast<float>(r);
        for (int y = y0; y < y1; ++y) {
          const int ly = y - e0;
          const float* mean_i = ctx.stats.mean.ptr<float>(y);
          const float* inv_std = ctx.stats.inv_std.ptr<float>(y);
          const float* mom = moments.ptr<float>(ly);
          const float hu = static_cast<float>(h[1] * ly + h[2]), hv = static_cast<float>(h[4] * ly + h[5]);
          const float hw = static_cast<float>(h[7] * ly + h[8]);
          const float h0 = static_cast<float>(h[0]), h3 = static_cast<float>(h[3]);
          const float h6 = static_cast<float>(h[6]);
          for (int x = 0; x < w; ++x) {
            const float xf = static_cast<float>(x);
            const float uw = h0 * xf + hu, vw = h3 * xf + hv, ww = h6 * xf + hw;
            const float m0 = mom[x], m1w = mom[w + x], m2w = mom[2 * w + x];
            const float var_j = m1w - m0 * m0;
            // `&`, not `&&`: no control flow, so that the loop vectorises.
            const bool ok = (ww > 1e-9f) & (uw >= rf * ww) & (uw <= u_max * ww) & (vw >= rf * ww) &
                            (vw <= v_max * ww) & (var_j > stereo_detail::kMinVariance) &
                            (inv_std[x] != 0.0f);
            const float z = (m2w - mean_i[x] * m0) * inv_std[x] /
                            std::sqrt(std::max(var_j, stereo_detail::kMinVariance));
            cost_row[x] = ok ? 1.0f - std::clamp(z, -1.0f, 1.0f) : kNoCost;
          }
          // Insertion network: best[0..K) stays sorted ascending per pixel.
          const size_t off = static_cast<size_t>(y - y0) * w;
          for (int j = 0; j < num_k; ++j) {
            float* b = best.data() + static_cast<size_t>(j) * n_px + off;
            for (int x = 0; x < w; ++x) {
              const float lo_v = std::min(b[x], cost_row[x]);
              cost_row[x] = std::max(b[x], cost_row[x]);
              b[x] = lo_v;
            }
          }
        }
      }
      // Mean of the best K valid costs; planes outside the family's depth
      // range at a pixel (ground planes above the horizon) are invalid.
      const float s_lo = static_cast<float>(d / f.max_depth), s_hi = static_cast<float>(d / f.min_depth);
      std::fill(agg.begin(), agg.end(), 0.0f);
      std::fill(cnt.begin(), cnt.end(), 0.0f);
      for (int j = 0; j < num_k; ++j) {
        const float* b = best.data() + static_cast<size_t>(j) * n_px;
        for (int i = 0; i < n_px; ++i) {
          agg[i] += b[i] < kNoCost ? b[i] : 0.0f;
          cnt[i] += b[i] < kNoCost ? 1.0f : 0.0f;
        }
      }
      for (int y = y0; y < y1; ++y) {
        float* a = agg.data() + static_cast<size_t>(y - y0) * w;
        const float* n = cnt.data() + static_cast<size_t>(y - y0) * w;
        const float sy = static_cast<float>(f.sb * y + f.sc), sa = static_cast<float>(f.sa);
        for (int x = 0; x < w; ++x) {
          const float s = sa * static_cast<float>(x) + sy;
          const bool in_range = f.inverse || (s >= s_lo && s <= s_hi);
          a[x] = (n[x] > 0.0f && in_range) ? a[x] / std::max(n[x], 1.0f) : kBadAgg;
        }
      }
      wta_step(k, agg.data());
    }
    std::fill(agg.begin(), agg.end(), kHuge);
    wta_step(num_planes, agg.data());
    for (int i = 0; i < n_px; ++i) {
      if (idx[i] <= 0 || idx[i] >= num_planes - 1 || m1[i] > o.max_cost || m1[i] >= best_cost[i])
        continue;
      const float denom = lo[i] - 2.0f * m1[i] + hi[i];
      float sub = denom > 1e-12f ? 0.5f * (lo[i] - hi[i]) / denom : 0.0f;
      sub = std::clamp(sub, -0.5f, 0.5f);
      const int x = i % w, y = y0 + i / w;
      const double s = f.sa * x + f.sb * y + f.sc;
      const double z = f.Distance(idx[i] + sub) / s;
      const float second = std::min(m2[i], kBadAgg);
      best_cost[i] = m1[i];
      out_depth[i] = static_cast<float>(z);
      out_conf[i] = second > 0 ? std::clamp(1.0f - m1[i] / second, 0.0f, 1.0f) : 0.0f;
    }
  }
  for (int i = 0; i < n_px; ++i) {
    const int x = i % w, y = y0 + i / w;
    if (ctx.stats.inv_std.at<float>(y, x) == 0.0f || out_conf[i] < o.min_confidence ||
        !(out_depth[i] > 0) || !std::isfinite(out_depth[i])) {
      out_depth[i] = 0.0f;
      out_conf[i] = 0.0f;
    }
  }
}

std::vector<PlaneFamily> MakeFamilies(const StereoView& ref, const ViewDepthRange& range,
                                      const std::optional<Eigen::Vector3d>& up,
                                      const PlaneSweepOptions& o) {
  std::vector<PlaneFamily> out;
  const double steps = o.num_planes - 1;
  if (o.sweep_fronto_parallel) {
    PlaneFamily f;
    f.normal = Eigen::Vector3d::UnitZ();
    f.inverse = true;
    f.p0 = 1.0 / range.max_depth;
    f.dp = (1.0 / range.min_depth - 1.0 / range.max_depth) / steps;
    f.min_depth = range.min_depth;
    f.max_depth = range.max_depth;
    out.push_back(f);
  }
  if (o.sweep_ground && up && range.has_ground) {
    PlaneFamily f;
    f.normal = -(ref.cam_from_world.rotation * up->normalized());  // "down" in the camera frame
    f.inverse = false;
    f.p0 = range.min_height;
    f.dp = (range.max_height - range.min_height) / steps;
    const Eigen::Matrix3d k_inv = ref.camera.PinholeK().inverse();
    const Eigen::Vector3d g = k_inv.transpose() * f.normal;  // s = g · (u, v, 1)
    f.sa = g.x();
    f.sb = g.y();
    f.sc = g.z() + 0.5 * g.x() + 0.5 * g.y();
    f.min_depth = range.min_depth;
    f.max_depth = range.max_depth;
    out.push_back(f);
  }
  if (out.empty() && !o.sweep_fronto_parallel)
    throw ValueError("sweep_ground is the only direction but the view has no ground range "
                     "(Dataset::up unknown or the camera is below every point)");
  return out;
}

}  // namespace

StereoResult ComputeDepthMap(const StereoView& ref, const std::vector<StereoView>& neighbors,
                             const ViewDepthRange& range,
                             const std::optional<Eigen::Vector3d>& up_world,
                             const PlaneSweepOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("plane-sweep options: " + why);
  CheckView(ref, "reference");
  for (const StereoView& n : neighbors) CheckView(n, "neighbour");
  if (neighbors.empty()) throw ValueError("plane sweep: no neighbour views");
  if (!(range.min_depth > 0 && range.max_depth > range.min_depth))
    throw ValueError(fmt::format("plane sweep: bad depth range [{}, {}]", range.min_depth,
                                 range.max_depth));
  if (ref.camera.width < options.window_px || ref.camera.height < options.window_px)
    throw ValueError(fmt::format("plane sweep: image {}x{} is smaller than window_px = {}",
                                 ref.camera.width, ref.camera.height, options.window_px));
  SweepContext ctx;
  ctx.o = &options;
  ctx.width = ref.camera.width;
  ctx.height = ref.camera.height;
  ctx.radius = options.window_px / 2;
  ctx.ref = AsMat(ref.grey);
  ctx.stats = ReferenceStats(ctx.ref, options.window_px, options.min_texture_std);
  ctx.k_ref_inv = ref.camera.PinholeK().inverse();
  const Rigid3d world_from_ref = ref.cam_from_world.Inverse();
  for (const StereoView& n : neighbors) {
    const Rigid3d rel = n.cam_from_world * world_from_ref;
    ctx.neighbors.push_back({n.camera.PinholeK(), rel.RotationMatrix(), rel.translation, AsMat(n.grey)});
  }
  // The best K of fewer neighbours is all of them.
  PlaneSweepOptions o = options;
  o.best_k = std::min<int>(o.best_k, static_cast<int>(neighbors.size()));
  ctx.o = &o;
  ctx.families = MakeFamilies(ref, range, up_world, o);

  StereoResult result;
  result.depth = FloatImage(ctx.width, ctx.height, {"Z"});
  result.confidence = FloatImage(ctx.width, ctx.height, {"confidence"});
  const int num_strips = (ctx.height + kStripRows - 1) / kStripRows;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, num_strips, 1),
      [&](const tbb::blocked_range<int>& strips) {
        for (int s = strips.begin(); s < strips.end(); ++s) {
          const int y0 = s * kStripRows, y1 = std::min(ctx.height, y0 + kStripRows);
          const size_t off = static_cast<size_t>(y0) * ctx.width;
          SweepStrip(ctx, y0, y1, result.depth.data.data() + off, result.confidence.data.data() + off);
        }
      },
      tbb::simple_partitioner());
  RemoveSpeckles(&result.depth, &result.confidence, o.speckle_max_px, o.speckle_rel_depth);
  for (float z : result.depth.data) result.num_valid_px += z > 0 ? 1 : 0;
  return result;
}

StereoResult ComputeDepthMap(const Dataset& dataset, int ref_view, const std::vector<int>& neighbors,
                             const PlaneSweepOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("plane-sweep options: " + why);
  const StereoView ref = LoadStereoView(dataset, ref_view);
  std::vector<StereoView> views;
  for (int n : neighbors) views.push_back(LoadStereoView(dataset, n));
  const ViewDepthRange range = ComputeViewDepthRange(dataset, ref_view, options);
  StereoResult r = ComputeDepthMap(ref, views, range, dataset.up, options);
  const Camera& camera = dataset.CameraOf(dataset.views[ref_view]);
  r.depth = ResampleToCamera(r.depth, camera);
  r.confidence = ResampleToCamera(r.confidence, camera);
  r.num_valid_px = 0;
  for (float z : r.depth.data) r.num_valid_px += z > 0 ? 1 : 0;
  return r;
}

}  // namespace semrec
