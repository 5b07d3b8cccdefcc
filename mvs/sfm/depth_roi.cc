#include "mvs/sfm/depth_roi.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/image/map_io.h"

namespace semrec {

Eigen::AlignedBox3d RoiFromDepthMaps(const Dataset& dataset, double percentile, double margin, int stride_px) {
  if (!(percentile >= 0 && percentile < 50))
    throw ValueError(fmt::format("RoiFromDepthMaps: percentile = {} must be in [0, 50)", percentile));
  if (!(margin >= 0)) throw ValueError(fmt::format("RoiFromDepthMaps: margin = {} must be >= 0", margin));
  if (stride_px < 1) throw ValueError(fmt::format("RoiFromDepthMaps: stride_px = {} must be >= 1", stride_px));
  std::vector<double> axis[3];
  for (const View& v : dataset.views) {
    if (v.depth_path.empty()) continue;
    const FloatImage depth = ReadDepthMap(v.depth_path);
    const Camera& cam = dataset.CameraOf(v);
    const Rigid3d world_from_cam = v.cam_from_world.Inverse();
    for (int y = stride_px / 2; y < depth.height; y += stride_px) {
      for (int x = stride_px / 2; x < depth.width; x += stride_px) {
        const float z = depth.at(x, y, 0);
        if (!(z > 0)) continue;
        const Eigen::Vector3d p = world_from_cam * cam.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5), z);
        for (int a = 0; a < 3; ++a) axis[a].push_back(p[a]);
      }
    }
  }
  if (axis[0].empty()) return Eigen::AlignedBox3d();
  Eigen::Vector3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& values = axis[a];
    std::sort(values.begin(), values.end());
    auto at = [&](double p) {
      const double pos = p / 100.0 * static_cast<double>(values.size() - 1);
      const std::size_t k = static_cast<std::size_t>(std::floor(pos));
      const std::size_t k1 = std::min(k + 1, values.size() - 1);
      return values[k] + (pos - static_cast<double>(k)) * (values[k1] - values[k]);
    };
    lo[a] = at(percentile);
    hi[a] = at(100.0 - percentile);
  }
  const Eigen::Vector3d grow = margin * (hi - lo);
  return Eigen::AlignedBox3d(lo - grow, hi + grow);
}

}  // namespace semrec
