// Test scenes for the plane sweep: a plane with a random sinusoidal texture
// rendered exactly (per-pixel ray-plane intersection) into pinhole cameras.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "mvs/stereo/plane_sweep.h"

namespace semrec::testing {

struct TexturedPlane {
  Eigen::Vector3d normal;  // unit, world frame
  double offset = 0;       // plane: normal · X = offset
  std::vector<Eigen::Vector4d> waves;  // (kx, ky, phase, amplitude) in plane coordinates

  static TexturedPlane Make(const Eigen::Vector3d& normal, const Eigen::Vector3d& point,
                            unsigned seed) {
    TexturedPlane p;
    p.normal = normal.normalized();
    p.offset = p.normal.dot(point);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 24; ++i) {
      const double wavelength_m = 0.08 + 0.6 * u(rng), angle = 2 * M_PI * u(rng);
      const double k = 2 * M_PI / wavelength_m;
      p.waves.emplace_back(k * std::cos(angle), k * std::sin(angle), 2 * M_PI * u(rng), 0.04);
    }
    return p;
  }

  // Grey value in [0, 1] at a world point on the plane.
  double Texture(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
    const double a = x.dot(e1), b = x.dot(e2);
    double v = 0.5;
    for (const Eigen::Vector4d& w : waves) v += w[3] * std::sin(w[0] * a + w[1] * b + w[2]);
    return std::clamp(v, 0.0, 1.0);
  }

  // Renders the plane into a camera: grey image and true z-depth (0 = miss).
  StereoView Render(const Camera& camera, const Rigid3d& cam_from_world, FloatImage* depth) const {
    StereoView v;
    v.camera = camera;
    v.cam_from_world = cam_from_world;
    v.grey = FloatImage(camera.width, camera.height, {"Y"});
    if (depth) *depth = FloatImage(camera.width, camera.height, {"Z"});
    const Rigid3d world_from_cam = cam_from_world.Inverse();
    const Eigen::Vector3d c = cam_from_world.Center();
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        const Eigen::Vector3d ray_cam = camera.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5));
        const Eigen::Vector3d dir = world_from_cam.rotation * ray_cam;
        const double denom = normal.dot(dir);
        if (std::abs(denom) < 1e-12) continue;
        const double t = (offset - normal.dot(c)) / denom;
        if (t <= 0) continue;
        const Eigen::Vector3d p = c + t * dir;
        v.grey.at(x, y) = static_cast<float>(Texture(p));
        if (depth) depth->at(x, y) = static_cast<float>((cam_from_world * p).z());
      }
    return v;
  }
};

inline Camera TestCamera(int w = 240, int h = 180) {
  return Camera::Create(CameraModel::kPinhole, w, h, {220.0, 220.0, w / 2.0, h / 2.0});
}

// Camera at `centre` looking along +z of the world (identity rotation).
inline Rigid3d PoseAt(const Eigen::Vector3d& centre) {
  return Rigid3d(Eigen::Quaterniond::Identity(), -centre);
}

}  // namespace semrec::testing
