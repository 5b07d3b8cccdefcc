#include "dataterms/tsdf.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "dataterms/view_batches.h"
#include "dataterms/voxel_projection.h"
#include "engine/core/errors.h"

namespace semrec {

TsdfVolume IntegrateTsdf(const Dataset& dataset, const GridSpec& spec,
                         const DataTermOptions& options, const ViewProgress& progress,
                         const ViewMapSource& maps) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (!spec.Check(&why)) throw ValueError(why);
  TsdfVolume out;
  out.layout = BlockLayout(spec);
  out.truncation_m = options.tsdf_truncation_voxels * spec.voxel_size_m;
  const size_t voxels = static_cast<size_t>(out.layout.num_blocks()) * kDataBlockVoxels;
  // Initialized block by block in the first batch's parallel loop.
  out.tsdf.resize(voxels);
  out.weight.resize(voxels);
  DataTermOptions depth_only = options;
  depth_only.kind = DataTermKind::kTvFlux;  // no score maps needed
  depth_only.near_free_fraction = 0;        // nor the views' clearance (a unary cue)
  const double mu = out.truncation_m;
  const bool carve = options.tsdf_space_carving;
  out.space_carving = carve;
  // Per pixel while a batch is loaded: depth and weight, plus the transient
  // ViewEvidence they are taken from.
  struct DepthView {
    std::vector<float> depth, weight;
    ViewEvidenceStats stats;
  };
  const size_t bytes_per_pixel = 4 * sizeof(float);
  out.stats = AccumulateInBatches<DepthView>(
      dataset, out.layout, bytes_per_pixel, options.evidence_budget_mib, progress,
      [&](int vi) {
        ViewEvidence ev = EvidenceOf(dataset, vi, depth_only, maps);
        return DepthView{std::move(ev.depth), std::move(ev.weight), ev.stats};
      },
      [&](int b, bool first_batch, const std::vector<DepthView>& batch,
          const std::vector<ViewProjector>& projectors) {
        float* t = &out.tsdf[static_cast<size_t>(b) * kDataBlockVoxels];
        float* w = &out.weight[static_cast<size_t>(b) * kDataBlockVoxels];
        if (first_batch) {
          std::fill(t, t + kDataBlockVoxels, 1.0f);
          std::fill(w, w + kDataBlockVoxels, 0.0f);
        }
        for (size_t k = 0; k < batch.size(); ++k) {
          const float* depth = batch[k].depth.data();
          const float* weight = batch[k].weight.data();
          ForEachVoxelInView(out.layout, b, projectors[k], [&](int v, double z, int pixel) {
            const double d = depth[pixel];
            const double wp = weight[pixel];
            if (d <= 0 || wp <= 0) return;
            const double sdf = d - z;
            // Space carving (VDBFusion): everything between the camera and the
            // band is observed free space, integrated as +1.
            if (sdf < -mu || (sdf > mu && !carve)) return;
            const double value = std::clamp(sdf / mu, -1.0, 1.0);
            const double w_new = w[v] + wp;
            t[v] = static_cast<float>((t[v] * w[v] + value * wp) / w_new);
            w[v] = static_cast<float>(w_new);
          });
        }
      });
  return out;
}

LabeledVolume TsdfToVolume(const TsdfVolume& tsdf, const std::string& occupied_name) {
  const GridSpec& spec = tsdf.layout.spec();
  LabelSet labels;
  labels.Add(occupied_name, {200, 200, 200});
  const size_t n = static_cast<size_t>(spec.num_voxels());
  std::vector<std::int32_t> dense_labels(n, 0);
  std::vector<std::vector<float>> occupancy(2, std::vector<float>(n, 0.0f));
  for (int b = 0; b < tsdf.layout.num_blocks(); ++b) {
    for (int v = 0; v < kDataBlockVoxels; ++v) {
      const Eigen::Vector3i ijk = tsdf.layout.Voxel(b, v);
      if (!spec.Contains(ijk)) continue;
      const size_t i = static_cast<size_t>(spec.LinearIndex(ijk));
      const size_t k = static_cast<size_t>(b) * kDataBlockVoxels + v;
      const bool observed = tsdf.weight[k] > 0;
      // Carved: a voxel no view saw through is inside a solid (or hidden).
      float x = tsdf.space_carving ? 1.0f : 0.0f;
      if (observed) x = std::clamp(0.5f - 0.5f * tsdf.tsdf[k], 0.0f, 1.0f);
      occupancy[1][i] = x;
      occupancy[0][i] = 1.0f - x;
      dense_labels[i] = observed ? (tsdf.tsdf[k] < 0 ? 1 : 0) : (tsdf.space_carving ? 1 : 0);
    }
  }
  return LabeledVolume::FromDense(spec, dense_labels, labels, occupancy);
}

}  // namespace semrec
