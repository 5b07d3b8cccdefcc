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

bool AddViewCosts(const ViewEvidence& ev, int pixel, double z_m, double voxel_size_m,
                  const DataTermOptions& options, int num_labels, float* out, size_t stride) {
  const double d = ev.depth[pixel];
  if (d <= 0) {
    // No depth: only sky says something, and it says "free" along the whole ray.
    if (ev.sky_cost.empty() || ev.sky_cost[pixel] == 0.0f) return false;
    out[0] += ev.sky_cost[pixel];
    return true;
  }
  const double w = ev.weight[pixel];
  if (w <= 0) return false;
  const double band = options.BandM(d, voxel_size_m);
  if (z_m < d - band) {
    out[0] -= static_cast<float>(options.free_space_weight * w);
    return true;
  }
  bool said = false;
  if (z_m <= d + band) {
    // TV-Flux band: occupied is penalised in front of the surface, rewarded behind.
    const float band_cost = static_cast<float>((z_m < d ? 1.0 : -1.0) * options.beta * w);
    for (int l = 1; l < num_labels; ++l) out[l * stride] += band_cost;
    said = true;
  }
  const double class_begin = d + options.ClassOffsetM(d, voxel_size_m);
  if (ev.has_classes() && z_m > class_begin &&
      z_m <= class_begin + options.class_depth_voxels * voxel_size_m) {
    const float cw = static_cast<float>(options.class_weight * w *
                                        options.ClassPrecisionWeight(d, voxel_size_m));
    const float* sigma = &ev.class_cost[static_cast<size_t>(pixel) * ev.num_labels];
    for (int l = 0; l < num_labels; ++l) out[l * stride] += cw * sigma[l];
    said = true;
  }
  return said;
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
    tbb::parallel_for(tbb::blocked_range<int>(0, out.layout.num_blocks()),
                      [&](const tbb::blocked_range<int>& range) {
      for (int b = range.begin(); b < range.end(); ++b) {
        float* block = &out.costs[static_cast<size_t>(b) * n * kDataBlockVoxels];
        std::uint8_t* seen = &out.observed[static_cast<size_t>(b) * kDataBlockVoxels];
        ForEachVoxelInView(out.layout, b, camera, view.cam_from_world,
                           [&](int v, double z, int pixel) {
          if (AddViewCosts(ev, pixel, z, spec.voxel_size_m, options, n, block + v,
                           kDataBlockVoxels))
            seen[v] = 1;
        });
      }
    });
    if (progress) progress(vi + 1, total);
  }
  return out;
}

}  // namespace semrec
