// Shared helpers of the object prior tests: a UV sphere mesh and an
// independent per-voxel area-weighted mean normal by exact clipping of the
// triangles against the voxel cells.
#pragma once

#include <map>
#include <vector>

#include <Eigen/Geometry>

#include "engine/mesh/tri_mesh.h"
#include "engine/volume/grid_spec.h"

namespace semrec::testing {

// Sphere (or ellipsoid with radii r) of `rings` x 2·rings quads, outward CCW.
inline TriMesh UvEllipsoid(const Eigen::Vector3d& r, int rings) {
  TriMesh m;
  const int seg = 2 * rings;
  m.vertices.push_back({0, 0, r.z()});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < seg; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / seg;
      m.vertices.push_back({r.x() * std::sin(th) * std::cos(ph), r.y() * std::sin(th) * std::sin(ph),
                            r.z() * std::cos(th)});
    }
  m.vertices.push_back({0, 0, -r.z()});
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto at = [&](int i, int j) { return 1 + (i - 1) * seg + (j % seg); };
  for (int j = 0; j < seg; ++j) m.triangles.emplace_back(0, at(1, j), at(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < seg; ++j) {
      m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  for (int j = 0; j < seg; ++j) m.triangles.emplace_back(south, at(rings - 1, j + 1), at(rings - 1, j));
  return m;
}

struct VoxelNormal {
  double area = 0;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();  // Σ area · n
};

// Sutherland–Hodgman clip of a polygon by {x : s·x[axis] <= s·c}.
inline std::vector<Eigen::Vector3d> Clip(const std::vector<Eigen::Vector3d>& poly, int axis,
                                         double c, double s) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const double da = s * (a[axis] - c), db = s * (b[axis] - c);
    if (da <= 0) out.push_back(a);
    if ((da < 0) != (db < 0) && da != db) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

// Per voxel (linear index) of `g`: the exact area of the (transformed,
// outward) triangles inside its cell and their area-weighted normal.
inline std::map<std::int64_t, VoxelNormal> ExactVoxelNormals(const std::vector<Eigen::Vector3d>& v,
                                                             const std::vector<Eigen::Vector3i>& tris,
                                                             bool flip, const GridSpec& g) {
  std::map<std::int64_t, VoxelNormal> out;
  for (const auto& t : tris) {
    std::vector<Eigen::Vector3d> tri = {v[t[0]], v[t[1]], v[t[2]]};
    if (flip) std::swap(tri[1], tri[2]);
    const Eigen::Vector3d cr = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
    if (cr.norm() == 0) continue;
    const Eigen::Vector3d n = cr.normalized();
    Eigen::AlignedBox3d box;
    for (const auto& p : tri) box.extend(p);
    const Eigen::Vector3i lo = g.WorldToVoxel(box.min()), hi = g.WorldToVoxel(box.max());
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          if (!g.Contains({i, j, k})) continue;
          const Eigen::Vector3d c = g.VoxelCenter({i, j, k});
          std::vector<Eigen::Vector3d> poly = tri;
          for (int a = 0; a < 3 && poly.size() >= 3; ++a) {
            poly = Clip(poly, a, c[a] + 0.5 * g.voxel_size_m, 1);
            if (poly.size() >= 3) poly = Clip(poly, a, c[a] - 0.5 * g.voxel_size_m, -1);
          }
          if (poly.size() < 3) continue;
          Eigen::Vector3d s = Eigen::Vector3d::Zero();
          for (size_t q = 1; q + 1 < poly.size(); ++q) s += (poly[q] - poly[0]).cross(poly[q + 1] - poly[0]);
          const double area = 0.5 * s.norm();
          VoxelNormal& vn = out[g.LinearIndex({i, j, k})];
          vn.area += area;
          vn.weighted += area * n;
        }
  }
  return out;
}

}  // namespace semrec::testing
