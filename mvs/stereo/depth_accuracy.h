// Accuracy of depth maps against true depth (synthetic renders): the share
// of pixels with depth within 1% and 5% of the truth, and completeness.
//
//   DepthAccuracy a = EvaluateDepthMaps(dataset, "out", "synth/gt/depth");
//   fmt::print("{:.1f}% within 1%, {:.1f}% complete\n", 100 * a.Within1(), 100 * a.Completeness());
#pragma once

#include <cstdint>
#include <filesystem>

#include "engine/dataset/dataset.h"
#include "engine/image/image.h"

namespace semrec {

struct DepthAccuracy {
  std::int64_t gt_px = 0;        // pixels with true depth (> 0)
  std::int64_t valid_px = 0;     // of those, pixels the result has a depth for
  std::int64_t within_1pct = 0;  // of those, |z - z_true| <= 0.01 z_true
  std::int64_t within_5pct = 0;  // of those, |z - z_true| <= 0.05 z_true
  int views = 0;                 // maps compared

  // Shares of the valid pixels (0 when there are none) and of the GT pixels.
  double Within1() const { return valid_px ? double(within_1pct) / double(valid_px) : 0.0; }
  double Within5() const { return valid_px ? double(within_5pct) / double(valid_px) : 0.0; }
  double Completeness() const { return gt_px ? double(valid_px) / double(gt_px) : 0.0; }
  DepthAccuracy& operator+=(const DepthAccuracy& other);
};

// One map against its truth; ValueError when the sizes differ.
DepthAccuracy CompareDepthMaps(const FloatImage& depth, const FloatImage& truth);

// Every view whose map exists under result_root (depth/<stem>.exr) against
// gt_dir/<stem>.exr (the layout of `semrec synth`'s gt/depth). Views without
// a result map are left out (counted by `views`); a missing truth map raises
// IoError naming it.
DepthAccuracy EvaluateDepthMaps(const Dataset& dataset, const std::filesystem::path& result_root,
                                const std::filesystem::path& gt_dir);

}  // namespace semrec
