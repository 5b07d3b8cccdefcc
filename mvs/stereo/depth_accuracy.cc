#include "mvs/stereo/depth_accuracy.h"

#include <cmath>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/map_io.h"

namespace semrec {
namespace fs = std::filesystem;

DepthAccuracy& DepthAccuracy::operator+=(const DepthAccuracy& o) {
  gt_px += o.gt_px;
  valid_px += o.valid_px;
  within_1pct += o.within_1pct;
  within_5pct += o.within_5pct;
  views += o.views;
  return *this;
}

DepthAccuracy CompareDepthMaps(const FloatImage& depth, const FloatImage& truth) {
  if (depth.width != truth.width || depth.height != truth.height || depth.channels() != 1 ||
      truth.channels() != 1)
    throw ValueError(fmt::format("depth map {}x{}x{} and truth {}x{}x{} differ in size", depth.width,
                                 depth.height, depth.channels(), truth.width, truth.height,
                                 truth.channels()));
  DepthAccuracy a;
  a.views = 1;
  for (size_t i = 0; i < truth.data.size(); ++i) {
    const double t = truth.data[i], z = depth.data[i];
    if (!(t > 0)) continue;
    ++a.gt_px;
    if (!(z > 0)) continue;
    ++a.valid_px;
    const double rel = std::abs(z - t) / t;
    a.within_1pct += rel <= 0.01 ? 1 : 0;
    a.within_5pct += rel <= 0.05 ? 1 : 0;
  }
  return a;
}

DepthAccuracy EvaluateDepthMaps(const Dataset& dataset, const fs::path& result_root,
                                const fs::path& gt_dir) {
  DepthAccuracy total;
  for (const View& v : dataset.views) {
    const fs::path result = SemrecMapPath(result_root, MapKind::kDepth, v.name);
    if (!fs::exists(result)) continue;
    const fs::path truth = gt_dir / fs::path(v.name).replace_extension(".exr");
    if (!fs::exists(truth)) throw IoError(truth, "no true depth map for view " + v.name);
    total += CompareDepthMaps(ReadDepthMap(result), ReadDepthMap(truth));
  }
  return total;
}

}  // namespace semrec
