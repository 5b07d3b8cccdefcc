// The discrete direction set S of the object shape priors: the vertices of a
// subdivided icosahedron on the unit sphere (level 0: 12, 1: 42, 2: 162,
// 3: 642, 4: 2562 directions; count 10·4^level + 2), with the edges of the
// subdivided mesh as neighbours. Deterministic: same level, same order.
//
//   DirectionSet s = DirectionSet::Icosahedron(2);         // 162 directions
//   int n = s.Nearest({0, 0, 1});                           // index of +z
//   for (int m : s.neighbors(n)) { ... }                    // 5 or 6 of them
//   double spacing = s.MeanNeighborAngleRad();              // ≈ 0.29 rad
#pragma once

#include <vector>

#include <Eigen/Core>

namespace semrec {

class DirectionSet {
 public:
  // ValueError for a level outside 0..kMaxLevel.
  static DirectionSet Icosahedron(int level);
  static constexpr int kMaxLevel = 4;
  // 10·4^level + 2.
  static int CountForLevel(int level);

  int level() const { return level_; }
  int size() const { return static_cast<int>(directions_.size()); }
  const Eigen::Vector3d& operator[](int n) const { return directions_[static_cast<size_t>(n)]; }
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }
  const std::vector<int>& neighbors(int n) const { return neighbors_[static_cast<size_t>(n)]; }

  // Index of the direction with the largest dot product with `v` (v ≠ 0;
  // ties: lowest index).
  int Nearest(const Eigen::Vector3d& v) const;
  // Mean angle between neighbouring directions, radians.
  double MeanNeighborAngleRad() const;

 private:
  int level_ = 0;
  std::vector<Eigen::Vector3d> directions_;
  std::vector<std::vector<int>> neighbors_;  // sorted
};

}  // namespace semrec
