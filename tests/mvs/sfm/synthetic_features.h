// Features of two synthetic views for matcher tests: points of a box seen by
// two pinhole cameras, SIFT-like descriptors (bytes of a vector of length
// 512, as COLMAP stores them) with a little noise between the views, plus
// keypoints seen in one view only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mvs/sfm/colmap_database.h"

namespace semrec::testing {

// A random descriptor as COLMAP stores one: non-negative, L2 length ≈ 512.
inline std::vector<std::uint8_t> RandomDescriptor(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(128);
  double norm = 0;
  for (double& x : v) {
    x = u(rng) * u(rng);  // skewed towards 0, like SIFT bins
    norm += x * x;
  }
  std::vector<std::uint8_t> out(128);
  for (int k = 0; k < 128; ++k)
    out[k] = static_cast<std::uint8_t>(std::min(255.0, std::round(512.0 * v[k] / std::sqrt(norm))));
  return out;
}

// `d` with every byte moved by up to ±`noise`.
inline std::vector<std::uint8_t> Perturbed(const std::vector<std::uint8_t>& d, int noise, std::mt19937& rng) {
  std::uniform_int_distribution<int> n(-noise, noise);
  std::vector<std::uint8_t> out(d.size());
  for (size_t k = 0; k < d.size(); ++k) out[k] = static_cast<std::uint8_t>(std::clamp(d[k] + n(rng), 0, 255));
  return out;
}

inline void AddKeypoint(ImageFeatures* f, double x, double y, const std::vector<std::uint8_t>& d) {
  f->xy.push_back(static_cast<float>(x));
  f->xy.push_back(static_cast<float>(y));
  f->descriptors.insert(f->descriptors.end(), d.begin(), d.end());
}

struct TwoViews {
  ImageFeatures a, b;
  int num_shared = 0;  // keypoint k < num_shared of a is keypoint k of b
};

// `shared` points seen by both cameras (640x480, f = 500, the second moved
// 1 unit sideways and turned 5°), then `only` keypoints per view with their
// own descriptors at random positions.
inline TwoViews MakeTwoViews(int shared, int only, unsigned seed, int noise = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-3, 3), uy(-2, 2), uz(6, 12), px(0, 640), py(0, 480);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d t(-1.0, 0.0, 0.0);
  auto project = [](const Eigen::Vector3d& p) { return Eigen::Vector2d(500 * p.x() / p.z() + 320, 500 * p.y() / p.z() + 240); };
  TwoViews v;
  while (v.num_shared < shared) {
    const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng));
    const Eigen::Vector2d pa = project(X), pb = project(R * X + t);
    if (pb.x() < 0 || pb.x() > 640 || pb.y() < 0 || pb.y() > 480) continue;
    const std::vector<std::uint8_t> d = RandomDescriptor(rng);
    AddKeypoint(&v.a, pa.x(), pa.y(), d);
    AddKeypoint(&v.b, pb.x(), pb.y(), Perturbed(d, noise, rng));
    ++v.num_shared;
  }
  for (int k = 0; k < only; ++k) {
    AddKeypoint(&v.a, px(rng), py(rng), RandomDescriptor(rng));
    AddKeypoint(&v.b, px(rng), py(rng), RandomDescriptor(rng));
  }
  return v;
}

}  // namespace semrec::testing
