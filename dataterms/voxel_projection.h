// Projecting the voxels of one block into one view: the inner loop every
// data term shares. For each voxel of block b inside the grid whose centre
// lies in front of the camera and projects into the image, calls
// fn(v, z_m, pixel) with the local voxel index, the voxel's depth (camera z)
// and the index y·width + x of the pixel it falls in. Blocks that cannot be
// seen are skipped after testing their corners (BlockMayBeVisible).
//
//   const ViewProjector view(camera, cam_from_world);    // once per view
//   ForEachVoxelInView(layout, b, view, [&](int v, double z, int pixel) {
//     if (depth[pixel] > 0 && std::abs(z - depth[pixel]) < band) ...
//   });
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "dataterms/block_volume.h"
#include "engine/camera/camera.h"
#include "engine/camera/rigid3d.h"

namespace semrec {

// What the loop needs of a view, computed once per view rather than once per
// block: the pose as a matrix and, for pinhole cameras, K·R so that a voxel's
// homogeneous pixel coordinates advance by a constant step along each axis.
struct ViewProjector {
  ViewProjector(const Camera& camera, const Rigid3d& cam_from_world)
      : camera(&camera),
        rotation(cam_from_world.RotationMatrix()),
        translation(cam_from_world.translation),
        k(camera.PinholeK()),
        pinhole(!camera.HasDistortion()),
        width(camera.width),
        height(camera.height) {}
  const Camera* camera;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  Eigen::Matrix3d k;
  bool pinhole;
  int width, height;
};

// False when no part of block b can project into the image: all corners
// behind the camera, or (all in front) their pinhole projections all on one
// side of the image, with a margin of 10% of the image size for distortion.
inline bool BlockMayBeVisible(const BlockLayout& layout, int b, const ViewProjector& view) {
  const GridSpec& spec = layout.spec();
  const Eigen::Vector3d lo =
      spec.origin_m + spec.voxel_size_m * ((kDataBlockDim * layout.coord(b)).cast<double>() -
                                           Eigen::Vector3d::Constant(0.5));
  const double edge = kDataBlockDim * spec.voxel_size_m;
  double min_u = INFINITY, max_u = -INFINITY, min_v = INFINITY, max_v = -INFINITY;
  int in_front = 0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner =
        lo + edge * Eigen::Vector3d((c & 1) ? 1 : 0, (c & 2) ? 1 : 0, (c & 4) ? 1 : 0);
    const Eigen::Vector3d p = view.rotation * corner + view.translation;
    if (p.z() <= 1e-9) continue;
    ++in_front;
    const double u = view.k(0, 0) * p.x() / p.z() + view.k(0, 2);
    const double v = view.k(1, 1) * p.y() / p.z() + view.k(1, 2);
    min_u = std::min(min_u, u);
    max_u = std::max(max_u, u);
    min_v = std::min(min_v, v);
    max_v = std::max(max_v, v);
  }
  if (in_front == 0) return false;
  if (in_front < 8) return true;  // straddles the camera plane: cannot bound it cheaply
  const double mu = 0.1 * view.width, mv = 0.1 * view.height;
  return max_u >= -mu && min_u <= view.width + mu && max_v >= -mv && min_v <= view.height + mv;
}

// How many voxels of block b lie inside the grid along x, y, z (8 except
// at the grid's far edges).
inline Eigen::Vector3i BlockExtent(const BlockLayout& layout, int b) {
  return (layout.spec().dims - kDataBlockDim * layout.coord(b))
      .cwiseMin(Eigen::Vector3i::Constant(kDataBlockDim));
}

// Where the voxel centres of block b (those inside the grid) land in a
// pinhole view: since they lie in the convex hull of the extreme centres and
// a pinhole projects convex sets in front of the camera to convex sets, the
// extreme centres bound the pixel coordinates and (z being affine) the
// depths of all of them. `bounded` is false for cameras with distortion or
// blocks not wholly in front of the camera: then nothing is known.
struct BlockFootprint {
  bool bounded = false;
  double min_u = 0, max_u = 0, min_v = 0, max_v = 0;  // pixel coordinates
  double min_z = 0, max_z = 0;                        // camera depth, metres
};

inline BlockFootprint FootprintOf(const BlockLayout& layout, int b, const ViewProjector& view) {
  BlockFootprint f;
  if (!view.pinhole) return f;
  const GridSpec& spec = layout.spec();
  const Eigen::Vector3i lo = kDataBlockDim * layout.coord(b);
  const Eigen::Vector3i last = lo + BlockExtent(layout, b) - Eigen::Vector3i::Ones();
  f.min_u = f.min_v = f.min_z = INFINITY;
  f.max_u = f.max_v = f.max_z = -INFINITY;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3i ijk((c & 1) ? last.x() : lo.x(), (c & 2) ? last.y() : lo.y(),
                              (c & 4) ? last.z() : lo.z());
    const Eigen::Vector3d p =
        view.rotation * (spec.origin_m + spec.voxel_size_m * ijk.cast<double>()) + view.translation;
    if (p.z() <= 1e-9) return BlockFootprint{};
    const Eigen::Vector3d q = view.k * p;
    f.min_u = std::min(f.min_u, q.x() / q.z());
    f.max_u = std::max(f.max_u, q.x() / q.z());
    f.min_v = std::min(f.min_v, q.y() / q.z());
    f.max_v = std::max(f.max_v, q.y() / q.z());
    f.min_z = std::min(f.min_z, p.z());
    f.max_z = std::max(f.max_z, p.z());
  }
  f.bounded = true;
  return f;
}

// The voxel loop over block b, without the visibility test.
template <typename Fn>
void ForEachVoxelInBlock(const BlockLayout& layout, int b, const ViewProjector& view, Fn&& fn) {
  const GridSpec& spec = layout.spec();
  const Eigen::Vector3i first = kDataBlockDim * layout.coord(b);
  const Eigen::Vector3i extent = BlockExtent(layout, b);
  // Camera coordinates of the block's first voxel centre and their steps per
  // voxel along x, y, z; for pinhole cameras the same in K-space, where
  // (u, v) = (q_x / q_z, q_y / q_z) and q_z is the depth.
  const Eigen::Vector3d p0 =
      view.rotation * (spec.origin_m + spec.voxel_size_m * first.cast<double>()) + view.translation;
  const Eigen::Matrix3d step = view.rotation * spec.voxel_size_m;
  const Eigen::Matrix3d& m = view.k;
  const bool pinhole = view.pinhole;
  const Eigen::Vector3d q0 = pinhole ? Eigen::Vector3d(m * p0) : p0;
  const Eigen::Matrix3d q_step = pinhole ? Eigen::Matrix3d(m * step) : step;
  const double width = view.width, height = view.height;
  const int stride = view.width;
  const double dx = q_step(0, 0), dy = q_step(1, 0), dz = q_step(2, 0);
  for (int z = 0; z < extent.z(); ++z) {
    for (int y = 0; y < extent.y(); ++y) {
      const Eigen::Vector3d row = q0 + q_step.col(1) * y + q_step.col(2) * z;
      double qx = row.x(), qy = row.y(), qz = row.z();
      const int v0 = (z * kDataBlockDim + y) * kDataBlockDim;
      for (int x = 0; x < extent.x(); ++x, qx += dx, qy += dy, qz += dz) {
        if (qz <= 0) continue;
        double u, w;
        if (pinhole) {
          const double inv = 1.0 / qz;
          u = qx * inv;
          w = qy * inv;
        } else {
          const Eigen::Vector2d px = view.camera->Project(Eigen::Vector3d(qx, qy, qz));
          u = px.x();
          w = px.y();
        }
        if (!(u >= 0 && w >= 0 && u < width && w < height)) continue;
        fn(v0 + x, qz, static_cast<int>(w) * stride + static_cast<int>(u));
      }
    }
  }
}

template <typename Fn>
void ForEachVoxelInView(const BlockLayout& layout, int b, const ViewProjector& view, Fn&& fn) {
  if (!BlockMayBeVisible(layout, b, view)) return;
  ForEachVoxelInBlock(layout, b, view, std::forward<Fn>(fn));
}

// The same for one-off callers (tests, benchmarks' counters).
template <typename Fn>
void ForEachVoxelInView(const BlockLayout& layout, int b, const Camera& camera,
                        const Rigid3d& cam_from_world, Fn&& fn) {
  ForEachVoxelInView(layout, b, ViewProjector(camera, cam_from_world), std::forward<Fn>(fn));
}

}  // namespace semrec
