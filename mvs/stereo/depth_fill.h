// Depth completion inside class segments: stereo leaves most of a
// textureless road, a facade in shadow or a tree crown without depth, and a
// pixel without depth gives the semantic data term no class evidence at all.
// Where a pixel has no depth, its best class is an occupied label, and nearby
// pixels of the same class do have depths that lie on one plane, the hole gets
// that plane's depth at a reduced confidence. Measured depths are never
// changed; filled ones never support further fills (no drift).
//
//   LabelImage labels = BestLabels(scores, dataset.labels, "scores/0001.exr");
//   DepthFillStats s = FillDepthInSegments(labels, DepthFillOptions{}, &depth, &confidence);
//
// Why a plane in inverse depth: for a pinhole camera the inverse depth 1/z of
// a 3D plane is an affine function of the pixel (u, v), so fitting
// 1/z = a·u + b·v + c to the support needs no intrinsics and is linear.
// Per pass k the image is cut into tiles of tile_px·2^k pixels; a tile's holes
// of label l are filled from the measured pixels of label l within
// radius_px·2^k of the tile: a robust fit (inliers within max_rel_residual,
// refitted), accepted when at least min_support inliers make at least
// min_inlier_share of the support, and a filled depth must lie within the
// inliers' depth range widened by max_extrapolation. Later passes reach the
// holes the earlier ones could not. Each tile writes only its own pixels and
// reads only measured depths, so the result does not depend on thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/core/label_set.h"
#include "engine/dataset/dataset.h"
#include "engine/image/image.h"

namespace semrec {

class Progress;

struct DepthFillOptions {
  // Fill at all (the photo pipeline's `fill` stage is skipped when false).
  bool enabled = true;
  // Tile side of the first pass in pixels; doubles every pass.
  int tile_px = 8;
  // Support radius around a tile in the first pass, pixels; doubles every pass.
  int radius_px = 16;
  // Passes (each with twice the tile and radius of the one before).
  int passes = 3;
  // Fewest inlier support pixels for a fit.
  int min_support = 24;
  // Inliers: |1/z − fit| / fit at most this (relative depth error).
  double max_rel_residual = 0.05;
  // Inliers must be at least this share of the tile's support of that label.
  double min_inlier_share = 0.6;
  // A filled depth must lie in [z_min / (1 + e), z_max · (1 + e)] of the inliers.
  double max_extrapolation = 0.25;
  // Filled confidence = this × the inliers' mean confidence.
  double confidence_scale = 0.5;

  bool Check(std::string* why) const;
};

struct DepthFillStats {
  std::int64_t pixels = 0;    // all pixels
  std::int64_t measured = 0;  // pixels with a depth before filling
  std::int64_t holes = 0;     // pixels without depth whose best label is occupied
  std::int64_t filled = 0;    // holes that got a depth
  DepthFillStats& operator+=(const DepthFillStats& o);
};

// Per pixel the label (index into `labels`) with the largest summed class
// score, 0 (free) where sky wins, kNoLabel where an ignored class wins. The
// score channels are mapped as the data terms map them (LabelSet::Find, the
// label set's external names, "sky"); ValueError names `source` and the
// channel that maps to nothing.
inline constexpr std::uint16_t kNoLabel = 0xffff;
LabelImage BestLabels(const FloatImage& scores, const LabelSet& labels, const std::string& source);

// Fills holes of `depth` (0 = missing) whose label is occupied (neither 0 nor
// kNoLabel) as described above, and sets their confidence. `confidence` may
// be empty (then 1 is taken for measured pixels and it stays empty).
// ValueError when the sizes differ or options.Check() fails.
DepthFillStats FillDepthInSegments(const LabelImage& labels, const DepthFillOptions& options,
                                   FloatImage* depth, FloatImage* confidence);

// Every view of `dataset` with a depth and a score map: reads them (and its
// confidence map), fills, and writes depth/ and confidence/ under `out_root`
// (SemrecMapPath; each file atomically, confidence first), replacing what is
// there: the photo pipeline clears the folder before, because maps of other
// depths or scores would be stale. Views run in parallel. `progress` (may be
// null) advances once per view. When `cancel` (may be null) turns true, views
// not yet begun are not filled and CancelledError says how many were; the
// folder then holds some views' maps, and the caller must not take it as done.
// A fill whose every view finished returns normally, whenever the flag turned.
DepthFillStats FillDepthMaps(const Dataset& dataset, const std::filesystem::path& out_root,
                             const DepthFillOptions& options, Progress* progress,
                             const std::atomic<bool>* cancel = nullptr);

}  // namespace semrec
