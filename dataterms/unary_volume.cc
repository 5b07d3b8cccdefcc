#include "dataterms/unary_volume.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "dataterms/view_batches.h"
#include "dataterms/voxel_projection.h"
#include "engine/core/errors.h"

namespace semrec {

float UnaryVolume::Cost(const Eigen::Vector3i& ijk, int label) const {
  SEMREC_CHECK(label >= 0 && label < num_labels, "label {} out of range", label);
  const auto [b, v] = layout.Locate(ijk);
  return costs[(static_cast<size_t>(b) * num_labels + label) * kDataBlockVoxels + v];
}

namespace {

// What one pixel's measurement says along its ray, as thresholds on the
// camera depth z that the inner loop compares against: computed once per
// pixel and view (they depend on the pixel only), 32 bytes so that a block's
// footprint in the image stays in cache. A pixel that says nothing gets
// thresholds no z passes; a sky pixel without depth puts its whole ray in
// front of the band.
struct PixelRule {
  float depth = 0;                       // d: the band's sign flips here
  float band_front = -INFINITY;          // z < band_front: free_cost to free space
  float band_back = -INFINITY;           // band: [band_front, band_back]
  float class_begin = INFINITY;          // class layer: (class_begin, class_end]
  float solid_cost = 0;                  // deep part of the layer: every occupied label's cost
  float class_end = -INFINITY;
  float free_cost = 0;                   // −free_space_weight · w, or the sky cost
  float band_cost = 0;                   // β · w · s(d), the band's spread
};

// The deepest z the pixel says anything about: its band or layer; without a
// depth, how far its free space goes (sky: +∞; a silent pixel: −∞).
inline float ReachOf(const PixelRule& r) {
  return std::isfinite(r.band_back) ? std::max(r.band_back, r.class_end) : r.band_front;
}

// The free-space reward inside a view's clearance (z < near_free_depth):
// camera_free_weight · β times the view's median confidence. Far stronger
// than free_space_weight: a voxel that near is crossed by the rays of
// thousands of the view's pixels, though the projection samples it once.
float NearFreeCost(const ViewEvidence& ev, const DataTermOptions& options) {
  return -static_cast<float>(options.camera_free_weight * options.beta * ev.near_free_weight);
}

// The view-wide part of the rule: inside the clearance (z < near_depth) every
// pixel rewards free space by at least near_cost (−∞ depth: no clearance).
struct ViewRule {
  float near_depth = -INFINITY;
  float near_cost = 0;
  // The class layer's labelled part, metres: (class_begin, class_begin + label_depth]
  // has the labels' own costs, the rest of the layer solid_cost.
  float label_depth = 0;
};

ViewRule MakeViewRule(const ViewEvidence& ev, double voxel_size_m, const DataTermOptions& options) {
  ViewRule n;
  n.label_depth = static_cast<float>(options.LabelledClassDepthVoxels() * voxel_size_m);
  if (ev.near_free_depth > 0) {
    n.near_depth = ev.near_free_depth;
    n.near_cost = NearFreeCost(ev, options);
  }
  return n;
}

// The free-space reward of a pixel at depth z in front of its band.
inline float FreeCostAt(const PixelRule& r, const ViewRule& view, float z) {
  return z < view.near_depth ? std::min(view.near_cost, r.free_cost) : r.free_cost;
}

// The rule of one pixel and, when the view has classes, its class costs
// scaled by class_weight · w · π(d) into class_out[0..num_labels).
PixelRule MakePixelRule(const ViewEvidence& ev, int pixel, double voxel_size_m,
                        const DataTermOptions& options, float* class_out) {
  PixelRule r;
  const double d = ev.depth[pixel];
  const double w = ev.weight[pixel];
  if (d <= 0) {
    // No depth: sky says "free" along the whole ray; any other pixel says
    // "free" as near as its view measured nothing (near_free_depth).
    if (!ev.sky_cost.empty() && ev.sky_cost[pixel] != 0.0f) {
      r.band_front = INFINITY;
      r.free_cost = ev.sky_cost[pixel];
    } else if (ev.near_free_depth > 0) {
      r.band_front = ev.near_free_depth;
      r.free_cost = NearFreeCost(ev, options);
    }
    return r;
  }
  if (w <= 0) return r;  // weight 0: the pixel says nothing
  const double band = options.BandM(d, voxel_size_m);
  r.depth = static_cast<float>(d);
  r.band_front = static_cast<float>(d - band);
  r.band_back = static_cast<float>(d + band);
  r.free_cost = -static_cast<float>(options.free_space_weight * w);
  r.band_cost = static_cast<float>(options.beta * w * options.BandWeight(band, voxel_size_m));
  if (ev.has_classes()) {
    const double begin = d + options.ClassOffsetM(d, voxel_size_m);
    r.class_begin = static_cast<float>(begin);
    r.class_end = static_cast<float>(begin + options.class_depth_voxels * voxel_size_m);
    const float factor = static_cast<float>(options.class_weight * w *
                                            options.ClassPrecisionWeight(d, voxel_size_m));
    const float* sigma = &ev.class_cost[static_cast<size_t>(pixel) * ev.num_labels];
    for (int l = 0; l < ev.num_labels; ++l) class_out[l] = factor * sigma[l];
    // Deeper in the layer: solid, of no class in particular.
    r.solid_cost = INFINITY;
    for (int l = 1; l < ev.num_labels; ++l) r.solid_cost = std::min(r.solid_cost, class_out[l]);
  }
  return r;
}

// Adds the pixel's costs at depth z to out[l * stride]; false when the pixel
// says nothing there. `classes` holds the scaled class costs (unused when the
// rule has no class layer).
inline bool AddRuleCosts(const PixelRule& r, const ViewRule& view, const float* classes, float z,
                         int num_labels, float* out, size_t stride) {
  if (z < r.band_front) {
    out[0] += FreeCostAt(r, view, z);
    return true;
  }
  bool said = false;
  if (z <= r.band_back) {
    // TV-Flux band: occupied is penalised in front of the surface, rewarded behind.
    const float band_cost = z < r.depth ? r.band_cost : -r.band_cost;
    for (int l = 1; l < num_labels; ++l) out[l * stride] += band_cost;
    said = true;
  }
  if (z > r.class_begin && z <= r.class_end) {
    if (z <= r.class_begin + view.label_depth) {
      for (int l = 0; l < num_labels; ++l) out[l * stride] += classes[l];
    } else {
      out[0] += classes[0];
      for (int l = 1; l < num_labels; ++l) out[l * stride] += r.solid_cost;
    }
    said = true;
  }
  return said;
}

// What the rules of a kTile × kTile pixel tile have in common, so that a
// block can be settled for a view without visiting its voxels: wholly in
// front of every band it sees, it only collects free-space costs, and wholly
// behind everything it sees, nothing.
constexpr int kTile = 8;
struct TileSummary {
  float min_front = INFINITY;  // smallest band_front of the tile's pixels
  float max_reach = -INFINITY; // largest reach
  float free_cost = 0;         // the free cost of every pixel, when uniform
  bool uniform = true;         // every pixel has a depth and this same free cost
};

// One view of a batch in the form the inner loop reads.
struct PreparedView {
  std::vector<PixelRule> rules;  // per pixel
  std::vector<float> classes;    // per pixel, num_labels scaled class costs; empty without
  std::vector<TileSummary> tiles;  // tiles_x · tiles_y, row-major
  ViewRule shared;
  int width = 0, tiles_x = 0, tiles_y = 0;
  ViewEvidenceStats stats;
};

void SummarizeTiles(int width, int height, PreparedView* view) {
  view->width = width;
  view->tiles_x = (width + kTile - 1) / kTile;
  view->tiles_y = (height + kTile - 1) / kTile;
  view->tiles.assign(static_cast<size_t>(view->tiles_x) * view->tiles_y, TileSummary{});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const PixelRule& r = view->rules[static_cast<size_t>(y) * width + x];
      TileSummary& t = view->tiles[static_cast<size_t>(y / kTile) * view->tiles_x + x / kTile];
      const bool first = x % kTile == 0 && y % kTile == 0;
      if (first) t.free_cost = r.free_cost;
      t.min_front = std::min(t.min_front, r.band_front);
      t.max_reach = std::max(t.max_reach, ReachOf(r));
      // A depth pixel has a finite band front; sky (+inf) and silent (−inf) pixels do not.
      t.uniform = t.uniform && std::isfinite(r.band_front) && r.free_cost == t.free_cost;
    }
}

// What view k says about block b as a whole, when that can be told from the
// tiles its voxels fall in.
// kFreeOnly: every voxel projects inside the image, in front of the band of a
// pixel with the tile's uniform free cost; kFrontOnly: every voxel that
// projects inside is in front of its pixel's band (free cost per pixel).
enum class BlockCase { kVoxels, kNothing, kFreeOnly, kFrontOnly };

BlockCase Classify(const BlockFootprint& f, const PreparedView& view, int height,
                   float* free_cost) {
  if (!f.bounded) return BlockCase::kVoxels;
  // Margins cover the per-voxel arithmetic (incremental steps, float depth).
  constexpr double kPixelEps = 1e-4;
  const double z_eps = 1e-4 + 1e-6 * f.max_z;
  const double width = view.width;
  if (f.max_u < 0 || f.max_v < 0 || f.min_u >= width || f.min_v >= height)
    return BlockCase::kNothing;
  const int x0 = static_cast<int>(std::clamp(std::floor(f.min_u - kPixelEps), 0.0, width - 1));
  const int x1 = static_cast<int>(std::clamp(std::floor(f.max_u + kPixelEps), 0.0, width - 1));
  const int y0 = static_cast<int>(std::clamp(std::floor(f.min_v - kPixelEps), 0.0, height - 1.0));
  const int y1 = static_cast<int>(std::clamp(std::floor(f.max_v + kPixelEps), 0.0, height - 1.0));
  float min_front = INFINITY, max_reach = -INFINITY;
  bool uniform = true;
  const float first = view.tiles[static_cast<size_t>(y0 / kTile) * view.tiles_x + x0 / kTile].free_cost;
  for (int ty = y0 / kTile; ty <= y1 / kTile; ++ty)
    for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx) {
      const TileSummary& t = view.tiles[static_cast<size_t>(ty) * view.tiles_x + tx];
      min_front = std::min(min_front, t.min_front);
      max_reach = std::max(max_reach, t.max_reach);
      uniform = uniform && t.uniform && t.free_cost == first;
    }
  if (f.min_z > max_reach + z_eps) return BlockCase::kNothing;
  const bool inside = f.min_u >= kPixelEps && f.min_v >= kPixelEps &&
                      f.max_u < width - kPixelEps && f.max_v < height - kPixelEps;
  if (f.max_z < min_front - z_eps) {
    // Reaching into the clearance: the free cost depends on z, voxel by voxel.
    if (!inside || !uniform || f.min_z < view.shared.near_depth + z_eps) return BlockCase::kFrontOnly;
    *free_cost = first;
    return BlockCase::kFreeOnly;
  }
  return BlockCase::kVoxels;
}

PreparedView PrepareView(ViewEvidence ev, double voxel_size_m, const DataTermOptions& options) {
  PreparedView out;
  out.stats = ev.stats;
  const size_t pixels = ev.depth.size();
  out.rules.resize(pixels);
  // Each pixel's class costs are scaled where they are (MakePixelRule reads
  // σ_l before it writes l), then the array becomes the view's. Pixels without
  // a class layer keep their unscaled σ, which no voxel reads.
  for (size_t p = 0; p < pixels; ++p)
    out.rules[p] = MakePixelRule(ev, static_cast<int>(p), voxel_size_m, options,
                                 ev.has_classes() ? &ev.class_cost[p * ev.num_labels] : nullptr);
  out.classes = std::move(ev.class_cost);
  out.shared = MakeViewRule(ev, voxel_size_m, options);
  SummarizeTiles(ev.width, ev.height, &out);
  return out;
}

// Adds one view's costs to the voxels of block b (costs at
// block[l * kDataBlockVoxels + v]): settled as a whole from the tiles when
// the block's footprint allows it, else voxel by voxel. Every path adds what
// the voxel loop would add, voxel for voxel, so the sums do not depend on
// which one ran. (Settling the octants of unsettled blocks too was measured
// slower, 613 vs 560 ms at 0.25 m: docs/dataterms.md, "Accumulation".)
void AddBlockCosts(const BlockLayout& layout, int b, const ViewProjector& proj,
                   const PreparedView& view, int n, float* block, std::uint8_t* seen) {
  float free_cost = 0;
  const BlockFootprint footprint = FootprintOf(layout, b, proj);
  // A bounded footprint already tells whether the block can be seen (Classify:
  // kNothing when it lies beside the image); otherwise test its corners.
  if (!footprint.bounded && !BlockMayBeVisible(layout, b, proj)) return;
  const BlockCase settled = Classify(footprint, view, proj.height, &free_cost);
  const PixelRule* rules = view.rules.data();
  switch (settled) {
    case BlockCase::kNothing:
      return;
    case BlockCase::kFreeOnly: {
      const Eigen::Vector3i extent = BlockExtent(layout, b);
      for (int z = 0; z < extent.z(); ++z)
        for (int y = 0; y < extent.y(); ++y) {
          const int v0 = (z * kDataBlockDim + y) * kDataBlockDim;
          for (int x = 0; x < extent.x(); ++x) {
            block[v0 + x] += free_cost;
            seen[v0 + x] = 1;
          }
        }
      return;
    }
    case BlockCase::kFrontOnly:
      ForEachVoxelInBlock(layout, b, proj, [&](int v, double z, int pixel) {
        block[v] += FreeCostAt(rules[pixel], view.shared, static_cast<float>(z));
        seen[v] = 1;
      });
      return;
    case BlockCase::kVoxels:
      break;
  }
  const float* classes = view.classes.empty() ? nullptr : view.classes.data();
  ForEachVoxelInBlock(layout, b, proj, [&](int v, double z, int pixel) {
    const float* c = classes ? classes + static_cast<size_t>(pixel) * n : nullptr;
    if (AddRuleCosts(rules[pixel], view.shared, c, static_cast<float>(z), n, block + v,
                     kDataBlockVoxels))
      seen[v] = 1;
  });
}

// A camera is in free space: each view rewards free space by
// camera_free_weight · β at the voxels whose centres lie within
// camera_free_radius_voxels of its centre. Serial, in dataset order, after
// the views' costs: a few voxels per view, and the same sums for any thread
// count.
void AddCameraFreeSpace(const Dataset& dataset, const DataTermOptions& options,
                        UnaryVolume* out) {
  const GridSpec& spec = out->layout.spec();
  const double radius_m = options.camera_free_radius_voxels * spec.voxel_size_m;
  if (radius_m <= 0) return;
  const float reward = -static_cast<float>(options.camera_free_weight * options.beta);
  for (const View& view : dataset.views) {
    const Eigen::Vector3d c = view.cam_from_world.Center();
    const Eigen::Vector3d lo = spec.WorldToIndex(c - Eigen::Vector3d::Constant(radius_m));
    const Eigen::Vector3d hi = spec.WorldToIndex(c + Eigen::Vector3d::Constant(radius_m));
    Eigen::Vector3i a, z;
    for (int i = 0; i < 3; ++i) {
      // Clamped as doubles first: a camera far outside the grid must not overflow the int.
      const double top = spec.dims[i];
      a[i] = static_cast<int>(std::clamp(std::floor(std::min(lo[i], hi[i])), 0.0, top));
      z[i] = static_cast<int>(std::clamp(std::ceil(std::max(lo[i], hi[i])), -1.0, top - 1));
    }
    for (int k = a.z(); k <= z.z(); ++k)
      for (int j = a.y(); j <= z.y(); ++j)
        for (int i = a.x(); i <= z.x(); ++i) {
          const Eigen::Vector3i ijk(i, j, k);
          if ((spec.VoxelCenter(ijk) - c).norm() > radius_m) continue;
          const auto [blk, v] = out->layout.Locate(ijk);
          out->costs[static_cast<size_t>(blk) * out->num_labels * kDataBlockVoxels + v] += reward;
          out->observed[static_cast<size_t>(blk) * kDataBlockVoxels + v] = 1;
        }
  }
}

}  // namespace

bool AddViewCosts(const ViewEvidence& ev, int pixel, double z_m, double voxel_size_m,
                  const DataTermOptions& options, int num_labels, float* out, size_t stride) {
  std::vector<float> classes(static_cast<size_t>(std::max(ev.num_labels, num_labels)), 0.0f);
  const PixelRule r = MakePixelRule(ev, pixel, voxel_size_m, options, classes.data());
  return AddRuleCosts(r, MakeViewRule(ev, voxel_size_m, options), classes.data(), static_cast<float>(z_m),
                      num_labels, out, stride);
}

UnaryVolume AccumulateUnaries(const Dataset& dataset, const GridSpec& spec,
                              const DataTermOptions& options, const ViewProgress& progress,
                              const ViewMapSource& maps) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (!spec.Check(&why)) throw ValueError(why);
  if (options.kind == DataTermKind::kTsdf)
    throw ValueError("AccumulateUnaries: the TSDF term is not a unary cost (use IntegrateTsdf)");
  UnaryVolume out;
  out.layout = BlockLayout(spec);
  const bool semantic = options.kind == DataTermKind::kSemantic;
  out.num_labels = semantic ? dataset.labels.size() : 2;
  const int n = out.num_labels;
  const size_t blocks = static_cast<size_t>(out.layout.num_blocks());
  // Zeroed block by block in the first batch's parallel loop.
  out.costs.resize(blocks * n * kDataBlockVoxels);
  out.observed.assign(blocks * kDataBlockVoxels, 0);

  // Evidence per pixel while a batch is loaded: the rule and the scaled class
  // costs, plus, transiently, the maps they are made from (the score map's
  // channels, depth, weight, sky).
  const size_t bytes_per_pixel =
      sizeof(PixelRule) + (semantic ? 2 * n * sizeof(float) : 0) + 4 * sizeof(float);
  out.stats = AccumulateInBatches<PreparedView>(
      dataset, out.layout, bytes_per_pixel, options.evidence_budget_mib, progress,
      [&](int vi) { return PrepareView(EvidenceOf(dataset, vi, options, maps), spec.voxel_size_m, options); },
      [&](int b, bool first_batch, const std::vector<PreparedView>& batch,
          const std::vector<ViewProjector>& projectors) {
        float* block = &out.costs[static_cast<size_t>(b) * n * kDataBlockVoxels];
        if (first_batch) std::fill(block, block + static_cast<size_t>(n) * kDataBlockVoxels, 0.0f);
        std::uint8_t* seen = &out.observed[static_cast<size_t>(b) * kDataBlockVoxels];
        for (size_t k = 0; k < batch.size(); ++k)
          AddBlockCosts(out.layout, b, projectors[k], batch[k], n, block, seen);
      });
  AddCameraFreeSpace(dataset, options, &out);
  return out;
}

}  // namespace semrec
