#include "mvs/stereo/depth_filters.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/core/errors.h"

namespace semrec {

int RemoveSpeckles(FloatImage* depth, FloatImage* confidence, int max_region_px, double rel_depth) {
  SEMREC_CHECK(depth != nullptr && depth->channels() == 1, "RemoveSpeckles needs a depth map");
  if (max_region_px <= 0) return 0;
  const int w = depth->width, h = depth->height;
  std::vector<int> region(static_cast<size_t>(w) * h, -1);
  std::vector<int> stack, members;
  int cleared = 0, next_region = 0;
  auto joins = [&](float a, float b) {
    return b > 0 && std::abs(a - b) < rel_depth * std::min(a, b);
  };
  for (int start = 0; start < w * h; ++start) {
    if (region[start] >= 0 || depth->data[start] <= 0) continue;
    const int id = next_region++;
    members.clear();
    stack.assign(1, start);
    region[start] = id;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      members.push_back(p);
      const int x = p % w, y = p / w;
      const float z = depth->data[p];
      const int nb[4] = {x > 0 ? p - 1 : -1, x + 1 < w ? p + 1 : -1, y > 0 ? p - w : -1,
                         y + 1 < h ? p + w : -1};
      for (int q : nb) {
        if (q < 0 || region[q] >= 0 || !joins(z, depth->data[q])) continue;
        region[q] = id;
        stack.push_back(q);
      }
    }
    if (static_cast<int>(members.size()) <= max_region_px) {
      for (int p : members) {
        depth->data[p] = 0.0f;
        if (confidence) confidence->data[p] = 0.0f;
      }
      cleared += static_cast<int>(members.size());
    }
  }
  return cleared;
}

int FilterByConsistency(const Camera& camera, const Rigid3d& cam_from_world,
                        const std::vector<DepthView>& neighbors, int min_views, double rel_depth,
                        FloatImage* depth, FloatImage* confidence) {
  SEMREC_CHECK(depth != nullptr && depth->channels() == 1, "FilterByConsistency needs a depth map");
  if (min_views <= 0) return 0;
  const Rigid3d world_from_cam = cam_from_world.Inverse();
  std::vector<Rigid3d> n_from_ref;
  for (const DepthView& n : neighbors) n_from_ref.push_back(n.cam_from_world * world_from_cam);
  std::vector<int> cleared_rows(depth->height, 0);
  tbb::parallel_for(tbb::blocked_range<int>(0, depth->height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < depth->width; ++x) {
        const float z = depth->at(x, y);
        if (z <= 0) continue;
        const Eigen::Vector3d p = camera.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5), z);
        int agree = 0;
        for (size_t i = 0; i < neighbors.size() && agree < min_views; ++i) {
          const Eigen::Vector3d q = n_from_ref[i] * p;
          if (q.z() <= 0) continue;
          const Camera& nc = *neighbors[i].camera;
          const Eigen::Vector2d px = nc.Project(q);
          const int u = static_cast<int>(std::floor(px.x())), v = static_cast<int>(std::floor(px.y()));
          const FloatImage& nd = *neighbors[i].depth;
          if (u < 0 || v < 0 || u >= nd.width || v >= nd.height) continue;
          const float zn = nd.at(u, v);
          if (zn > 0 && std::abs(zn - q.z()) <= rel_depth * q.z()) ++agree;
        }
        if (agree < min_views) {
          depth->at(x, y) = 0.0f;
          if (confidence) confidence->at(x, y) = 0.0f;
          ++cleared_rows[y];
        }
      }
    }
  });
  int cleared = 0;
  for (int c : cleared_rows) cleared += c;
  return cleared;
}

}  // namespace semrec
