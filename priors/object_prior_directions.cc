#include "priors/object_prior_directions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {

int DirectionSet::CountForLevel(int level) { return 10 * (1 << (2 * level)) + 2; }

DirectionSet DirectionSet::Icosahedron(int level) {
  if (level < 0 || level > kMaxLevel)
    throw ValueError(fmt::format("direction set level {} is outside 0..{}", level, kMaxLevel));
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<size_t>(a)] + v[static_cast<size_t>(b)]).normalized());
      const int id = static_cast<int>(v.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(f.size() * 4);
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                c = midpoint(tri[2], tri[0]);
      next.emplace_back(tri[0], a, c);
      next.emplace_back(tri[1], b, a);
      next.emplace_back(tri[2], c, b);
      next.emplace_back(a, b, c);
    }
    f = std::move(next);
  }
  DirectionSet s;
  s.level_ = level;
  s.directions_ = std::move(v);
  std::vector<std::set<int>> nb(s.directions_.size());
  for (const auto& tri : f)
    for (int e = 0; e < 3; ++e) {
      nb[static_cast<size_t>(tri[e])].insert(tri[(e + 1) % 3]);
      nb[static_cast<size_t>(tri[(e + 1) % 3])].insert(tri[e]);
    }
  for (const auto& n : nb) s.neighbors_.emplace_back(n.begin(), n.end());
  return s;
}

int DirectionSet::Nearest(const Eigen::Vector3d& v) const {
  int best = 0;
  double best_dot = -std::numeric_limits<double>::infinity();
  for (int n = 0; n < size(); ++n) {
    const double d = directions_[static_cast<size_t>(n)].dot(v);
    if (d > best_dot) best_dot = d, best = n;
  }
  return best;
}

double DirectionSet::MeanNeighborAngleRad() const {
  double sum = 0;
  int count = 0;
  for (int n = 0; n < size(); ++n)
    for (int m : neighbors(n)) {
      sum += std::acos(std::clamp((*this)[n].dot((*this)[m]), -1.0, 1.0));
      ++count;
    }
  return count ? sum / count : 0.0;
}

}  // namespace semrec
