#include "dataterms/unary_volume.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "dataterms/voxel_projection.h"
#include "engine/core/errors.h"

namespace semrec {

float UnaryVolume::Cost(const Eigen::Vector3i& ijk, int label) const {
  SEMREC_CHECK(label >= 0 && label < num_labels, "label {} out of range", label);
  const auto [b, v] = layout.Locate(ijk);
  return costs[(static_cast<size_t>(b) * num_labels + label) * kDataBlockVoxels + v];
}

namespace {

// What one pixel's measurement says along its ray, in camera depth: the
// thresholds and weights of AddViewCosts, which depend on the pixel only, so
// the accumulation computes them once per pixel instead of once per voxel.
struct PixelRule {
  double depth = 0;        // d (0 = none)
  bool weighted = false;   // d > 0 and a weight w > 0: the band and layer apply
  double band_front = 0;   // d − δ(d)
  double band_back = 0;    // d + δ(d)
  double class_begin = 0;  // the class layer (class_begin, class_end]
  double class_end = 0;
  float free_reward = 0;   // free_space_weight · w
  float band_cost = 0;     // β · w
  float class_factor = 0;  // class_weight · w · π(d)
};

PixelRule MakePixelRule(const ViewEvidence& ev, int pixel, double voxel_size_m,
                        const DataTermOptions& options) {
  PixelRule r;
  r.depth = ev.depth[pixel];
  const double w = ev.weight[pixel];
  if (r.depth <= 0 || w <= 0) return r;
  r.weighted = true;
  const double d = r.depth;
  const double band = options.BandM(d, voxel_size_m);
  r.band_front = d - band;
  r.band_back = d + band;
  r.class_begin = d + options.ClassOffsetM(d, voxel_size_m);
  r.class_end = r.class_begin + options.class_depth_voxels * voxel_size_m;
  r.free_reward = static_cast<float>(options.free_space_weight * w);
  r.band_cost = static_cast<float>(options.beta * w);
  r.class_factor =
      static_cast<float>(options.class_weight * w * options.ClassPrecisionWeight(d, voxel_size_m));
  return r;
}

bool AddPixelCosts(const ViewEvidence& ev, const PixelRule& r, int pixel, double z_m,
                   int num_labels, float* out, size_t stride) {
  if (r.depth <= 0) {
    // No depth: only sky says something, and it says "free" along the whole ray.
    if (ev.sky_cost.empty() || ev.sky_cost[pixel] == 0.0f) return false;
    out[0] += ev.sky_cost[pixel];
    return true;
  }
  if (!r.weighted) return false;  // weight 0: the pixel says nothing
  if (z_m < r.band_front) {
    out[0] -= r.free_reward;
    return true;
  }
  bool said = false;
  if (z_m <= r.band_back) {
    // TV-Flux band: occupied is penalised in front of the surface, rewarded behind.
    const float band_cost = z_m < r.depth ? r.band_cost : -r.band_cost;
    for (int l = 1; l < num_labels; ++l) out[l * stride] += band_cost;
    said = true;
  }
  if (ev.has_classes() && z_m > r.class_begin && z_m <= r.class_end) {
    const float* sigma = &ev.class_cost[static_cast<size_t>(pixel) * ev.num_labels];
    for (int l = 0; l < num_labels; ++l) out[l * stride] += r.class_factor * sigma[l];
    said = true;
  }
  return said;
}

}  // namespace

bool AddViewCosts(const ViewEvidence& ev, int pixel, double z_m, double voxel_size_m,
                  const DataTermOptions& options, int num_labels, float* out, size_t stride) {
  return AddPixelCosts(ev, MakePixelRule(ev, pixel, voxel_size_m, options), pixel, z_m,
                       num_labels, out, stride);
}

UnaryVolume AccumulateUnaries(const Dataset& dataset, const GridSpec& spec,
                              const DataTermOptions& options, const ViewProgress& progress) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (!spec.Check(&why)) throw ValueError(why);
  if (options.kind == DataTermKind::kTsdf)
    throw ValueError("AccumulateUnaries: the TSDF term is not a unary cost (use IntegrateTsdf)");
  UnaryVolume out;
  out.layout = BlockLayout(spec);
  out.num_labels = options.kind == DataTermKind::kTvFlux ? 2 : dataset.labels.size();
  const int n = out.num_labels;
  const size_t blocks = static_cast<size_t>(out.layout.num_blocks());
  out.costs.assign(blocks * n * kDataBlockVoxels, 0.0f);
  out.observed.assign(blocks * kDataBlockVoxels, 0);

  const int total = static_cast<int>(dataset.views.size());
  for (int vi = 0; vi < total; ++vi) {
    const View& view = dataset.views[vi];
    const ViewEvidence ev = PrepareViewEvidence(dataset, view, options);
    out.stats += ev.stats;
    const Camera& camera = dataset.CameraOf(view);
    std::vector<PixelRule> rules(ev.depth.size());
    for (size_t p = 0; p < rules.size(); ++p)
      rules[p] = MakePixelRule(ev, static_cast<int>(p), spec.voxel_size_m, options);
    tbb::parallel_for(tbb::blocked_range<int>(0, out.layout.num_blocks()),
                      [&](const tbb::blocked_range<int>& range) {
      for (int b = range.begin(); b < range.end(); ++b) {
        float* block = &out.costs[static_cast<size_t>(b) * n * kDataBlockVoxels];
        std::uint8_t* seen = &out.observed[static_cast<size_t>(b) * kDataBlockVoxels];
        ForEachVoxelInView(out.layout, b, camera, view.cam_from_world,
                           [&](int v, double z, int pixel) {
          if (AddPixelCosts(ev, rules[pixel], pixel, z, n, block + v, kDataBlockVoxels))
            seen[v] = 1;
        });
      }
    });
    if (progress) progress(vi + 1, total);
  }
  return out;
}

}  // namespace semrec
