#include "mvs/stereo/view_selection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// Weight of a point seen from two centres under triangulation angle `deg`.
double AngleWeight(double deg, const PlaneSweepOptions& o) {
  if (deg > o.max_triangulation_angle_deg) return 0.0;
  return std::min(1.0, deg / o.min_triangulation_angle_deg);
}

const View& ViewAt(const Dataset& d, int v) {
  if (v < 0 || v >= static_cast<int>(d.views.size()))
    throw ValueError(fmt::format("view index {} out of range [0, {})", v, d.views.size()));
  return d.views[v];
}

bool SeenBy(const SparsePoint& p, std::uint32_t image_id) {
  for (const TrackElement& e : p.track)
    if (e.image_id == image_id) return true;
  return false;
}

double Percentile(std::vector<double> v, double q) {
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

std::vector<NeighborScore> FrustumScores(const Dataset& d, int ref, const PlaneSweepOptions& o) {
  const View& rv = d.views[ref];
  const Camera& rc = d.CameraOf(rv);
  const ViewDepthRange range = ComputeViewDepthRange(d, ref, o);
  const Rigid3d world_from_ref = rv.cam_from_world.Inverse();
  const Eigen::Vector3d c_ref = rv.cam_from_world.Center();
  const Eigen::Vector3d axis_ref = world_from_ref.rotation * Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> samples;
  for (int k = 0; k < 3; ++k) {
    const double z = range.min_depth * std::pow(range.max_depth / range.min_depth, (k + 0.5) / 3.0);
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) {
        const Eigen::Vector2d px((i + 0.5) / 5.0 * rc.width, (j + 0.5) / 5.0 * rc.height);
        samples.push_back(world_from_ref * rc.Unproject(px, z));
      }
  }
  std::vector<NeighborScore> out;
  for (int v = 0; v < static_cast<int>(d.views.size()); ++v) {
    if (v == ref) continue;
    const View& nv = d.views[v];
    const Camera& nc = d.CameraOf(nv);
    const Eigen::Vector3d c_n = nv.cam_from_world.Center();
    const Eigen::Vector3d axis_n = nv.cam_from_world.rotation.inverse() * Eigen::Vector3d::UnitZ();
    if (AngleDeg(axis_ref, axis_n) > o.max_view_angle_deg) continue;
    NeighborScore s{v, 0.0, 0};
    for (const Eigen::Vector3d& x : samples) {
      const Eigen::Vector3d xc = nv.cam_from_world * x;
      if (xc.z() <= 0) continue;
      const Eigen::Vector2d px = nc.Project(xc);
      if (px.x() < 0 || px.y() < 0 || px.x() >= nc.width || px.y() >= nc.height) continue;
      s.score += AngleWeight(AngleDeg(x - c_ref, x - c_n), o);
    }
    if (s.score > 0) out.push_back(s);
  }
  return out;
}

}  // namespace

std::vector<NeighborScore> ScoreNeighbors(const Dataset& d, int ref, const PlaneSweepOptions& o) {
  const View& rv = ViewAt(d, ref);
  std::map<std::uint32_t, int> view_of_id;
  for (int v = 0; v < static_cast<int>(d.views.size()); ++v) view_of_id[d.views[v].image_id] = v;
  std::vector<NeighborScore> scores(d.views.size());
  for (int v = 0; v < static_cast<int>(d.views.size()); ++v) scores[v].view = v;
  std::vector<Eigen::Vector3d> centres(d.views.size());
  for (size_t v = 0; v < d.views.size(); ++v) centres[v] = d.views[v].cam_from_world.Center();
  int shared_total = 0;
  std::vector<int> last_seen(d.views.size(), -1);  // one count per point and view
  for (int pi = 0; pi < static_cast<int>(d.points.size()); ++pi) {
    const SparsePoint& p = d.points[pi];
    if (!SeenBy(p, rv.image_id)) continue;
    for (const TrackElement& e : p.track) {
      const auto it = view_of_id.find(e.image_id);
      if (it == view_of_id.end() || it->second == ref || last_seen[it->second] == pi) continue;
      last_seen[it->second] = pi;
      NeighborScore& s = scores[it->second];
      s.shared_points += 1;
      s.score += AngleWeight(AngleDeg(p.xyz - centres[ref], p.xyz - centres[it->second]), o);
      ++shared_total;
    }
  }
  std::vector<NeighborScore> out;
  if (shared_total == 0) {
    out = FrustumScores(d, ref, o);
  } else {
    for (const NeighborScore& s : scores)
      if (s.view != ref && s.score > 0) out.push_back(s);
  }
  std::stable_sort(out.begin(), out.end(), [](const NeighborScore& a, const NeighborScore& b) {
    return a.score > b.score || (a.score == b.score && a.view < b.view);
  });
  return out;
}

std::vector<int> SelectNeighbors(const Dataset& d, int ref, const PlaneSweepOptions& o) {
  std::vector<int> out;
  for (const NeighborScore& s : ScoreNeighbors(d, ref, o)) {
    if (static_cast<int>(out.size()) >= o.num_neighbors) break;
    out.push_back(s.view);
  }
  return out;
}

ViewDepthRange ComputeViewDepthRange(const Dataset& d, int view, const PlaneSweepOptions& o) {
  const View& v = ViewAt(d, view);
  const Eigen::Vector3d centre = v.cam_from_world.Center();
  std::vector<double> depths, heights;
  for (const SparsePoint& p : d.points) {
    if (!SeenBy(p, v.image_id)) continue;
    const double z = (v.cam_from_world * p.xyz).z();
    if (!(z > 0) || !std::isfinite(z)) continue;
    depths.push_back(z);
    if (d.up) {
      const double h = (centre - p.xyz).dot(*d.up);
      if (h > 0) heights.push_back(h);
    }
  }
  ViewDepthRange r;
  const bool use_sparse = static_cast<int>(depths.size()) >= o.min_sparse_points;
  std::vector<Eigen::Vector3d> corners;
  if (!d.roi.isEmpty())
    for (int c = 0; c < 8; ++c)
      corners.push_back(d.roi.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  if (o.max_depth_m > 0) {
    r.min_depth = o.min_depth_m / d.scale_m_per_unit;
    r.max_depth = o.max_depth_m / d.scale_m_per_unit;
    r.source = "options";
  } else if (use_sparse) {
    r.min_depth = Percentile(depths, o.depth_percentile_low) / (1.0 + o.depth_margin);
    r.max_depth = Percentile(depths, o.depth_percentile_high) * (1.0 + o.depth_margin);
    r.source = "sparse";
  } else if (!corners.empty()) {
    double zmin = 1e300, zmax = -1e300;
    for (const Eigen::Vector3d& c : corners) {
      const double z = (v.cam_from_world * c).z();
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
    if (!(zmax > 0))
      throw ValueError(fmt::format("view '{}': the region of interest lies behind the camera; "
                                   "set min_depth_m / max_depth_m",
                                   v.name));
    r.max_depth = zmax;
    r.min_depth = std::max(zmin, o.roi_near_fraction * zmax);
    r.source = "roi";
    r.used_roi = true;
  } else {
    throw ValueError(fmt::format("view '{}': no depth range: it sees {} sparse points "
                                 "(min_sparse_points = {}) and the dataset has no region of "
                                 "interest; set min_depth_m / max_depth_m",
                                 v.name, depths.size(), o.min_sparse_points));
  }
  if (!(r.min_depth > 0 && r.max_depth > r.min_depth))
    throw ValueError(fmt::format("view '{}': empty depth range [{}, {}]", v.name, r.min_depth,
                                 r.max_depth));
  if (d.up) {
    double hmax = 0;
    if (static_cast<int>(heights.size()) >= o.min_sparse_points) {
      hmax = Percentile(heights, o.depth_percentile_high) * (1.0 + o.depth_margin);
      r.min_height = Percentile(heights, o.depth_percentile_low) / (1.0 + o.depth_margin);
    } else if (!corners.empty()) {
      double hmin = 1e300;
      for (const Eigen::Vector3d& c : corners) {
        const double h = (centre - c).dot(*d.up);
        hmax = std::max(hmax, h);
        hmin = std::min(hmin, h);
      }
      r.min_height = hmin;
      r.used_roi = r.used_roi || o.sweep_ground;  // the heights only matter to the ground sweep
    }
    if (hmax > 0) {
      // Planes through the camera centre are degenerate: keep them away.
      r.has_ground = true;
      r.max_height = hmax;
      r.min_height = std::max(r.min_height, 0.05 * hmax);
    }
  }
  return r;
}

bool DepthRangesUseRoi(const Dataset& d, const PlaneSweepOptions& o) {
  for (int v = 0; v < static_cast<int>(d.views.size()); ++v) {
    try {
      if (ComputeViewDepthRange(d, v, o).used_roi) return true;
    } catch (const ValueError&) {
      return true;
    }
  }
  return false;
}

}  // namespace semrec
