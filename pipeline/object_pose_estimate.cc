#include "pipeline/object_pose_estimate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/eval/metrics.h"

namespace semrec {
namespace {

// Index of the cheapest label of voxel v in block b (lowest index on ties).
int Cheapest(const UnaryVolume& costs, int b, int v) {
  int best = 0;
  for (int l = 1; l < costs.num_labels; ++l)
    if (costs.BlockCosts(b, l)[v] < costs.BlockCosts(b, best)[v]) best = l;
  return best;
}

}  // namespace

ObjectPose EstimateObjectPose(const UnaryVolume& costs, int object_label, int ground_label,
                              const ObjectPrior& prior, std::string* how) {
  const BlockLayout& layout = costs.layout;
  const GridSpec& spec = layout.spec();
  const int up = spec.up_axis, h1 = (up + 1) % 3, h2 = (up + 2) % 3;
  std::vector<Eigen::Vector3d> object, ground;
  for (int b = 0; b < layout.num_blocks(); ++b)
    for (int v = 0; v < kDataBlockVoxels; ++v) {
      if (!layout.Inside(b, v) || (!costs.observed.empty() && !costs.observed[static_cast<size_t>(b) * kDataBlockVoxels + v]))
        continue;
      const int l = Cheapest(costs, b, v);
      if (l == object_label) object.push_back(spec.VoxelCenter(layout.Voxel(b, v)));
      else if (l == ground_label && ground_label >= 0) ground.push_back(spec.VoxelCenter(layout.Voxel(b, v)));
    }
  if (object.empty())
    throw ValueError(fmt::format("no voxel of the data term prefers label {}: cannot place the object prior; "
                                 "give --object-pose x,y,z,yaw_deg",
                                 object_label));
  // Horizontal position and heading.
  std::vector<double> a, c;
  for (const auto& p : object) a.push_back(p[h1]), c.push_back(p[h2]);
  const double ca = Percentile(a, 0.5), cc = Percentile(c, 0.5);
  double saa = 0, scc = 0, sac = 0;
  for (const auto& p : object) {
    const double da = p[h1] - ca, dc = p[h2] - cc;
    saa += da * da, scc += dc * dc, sac += da * dc;
  }
  double yaw = 0.5 * std::atan2(2.0 * sac, saa - scc) * 180.0 / 3.14159265358979323846;
  if (yaw <= -90.0) yaw += 180.0;

  // The prior's learned bottom: the voxel layer where a downward-facing
  // surface is cheapest (the smoothing spreads training surface a few voxels
  // beyond the mesh, so the lowest trained voxel lies below the real bottom);
  // and the horizontal radius of the trained voxels.
  const int down = prior.directions.Nearest(Eigen::Vector3d(0, 0, -1));
  double bottom_ref = 0, radius_ref = 0, cheapest_down = 0;
  bool any = false;
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(prior.slot.size()); ++i) {
    if (prior.slot[i] < 0) continue;
    const Eigen::Vector3d r = prior.grid.VoxelCenter(prior.grid.FromLinearIndex(i));
    const float d = prior.distances[static_cast<size_t>(prior.slot[i]) * prior.num_directions() + down];
    if (!any || d < cheapest_down || (d == cheapest_down && r.z() < bottom_ref)) bottom_ref = r.z(), cheapest_down = d;
    radius_ref = std::max(radius_ref, std::hypot(r.x(), r.y()));
    any = true;
  }

  // Support: the highest ground voxel per column in a ring just outside the object.
  std::map<std::pair<std::int64_t, std::int64_t>, double> tops;
  const double ring_in = radius_ref, ring_out = radius_ref + 1.5;
  for (const auto& p : ground) {
    const double d = std::hypot(p[h1] - ca, p[h2] - cc);
    if (d < ring_in || d > ring_out) continue;
    const auto key = std::make_pair(std::llround(p[h1] / spec.voxel_size_m), std::llround(p[h2] / spec.voxel_size_m));
    auto [it, inserted] = tops.emplace(key, p[up]);
    if (!inserted) it->second = std::max(it->second, p[up]);
  }
  double support = 0;
  std::string from;
  if (tops.size() >= 8) {
    std::vector<double> t;
    for (const auto& [k, z] : tops) t.push_back(z);
    support = Percentile(t, 0.5) + 0.5 * spec.voxel_size_m;
    from = fmt::format("ground top of {} columns around it", tops.size());
  } else {
    support = object.front()[up];
    for (const auto& p : object) support = std::min(support, p[up]);
    support -= 0.5 * spec.voxel_size_m;
    from = "its lowest voxel (too little ground around it)";
  }
  ObjectPose pose;
  pose.center_m[h1] = ca;
  pose.center_m[h2] = cc;
  pose.center_m[up] = support - bottom_ref;
  pose.yaw_deg = yaw;
  if (how)
    *how = fmt::format("{} voxels prefer the object; support at {:.3f} from the {}; pose {}", object.size(),
                       support, from, pose.ToString());
  return pose;
}

}  // namespace semrec
