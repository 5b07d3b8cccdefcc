#include "priors/object_prior_projection.h"

#include <algorithm>

#include <Eigen/Dense>

namespace semrec {
namespace {

constexpr double kTol = 1e-12;

template <typename T>
Eigen::Vector3d Project(const std::vector<Eigen::Vector3d>& n, const T* d, const Eigen::Vector3d& p,
                        HalfSpaceProjectionStats* stats) {
  const int m = static_cast<int>(n.size());
  HalfSpaceProjectionStats local;
  HalfSpaceProjectionStats& st = stats ? *stats : local;
  st = {};
  bool feasible = true;
  for (int i = 0; i < m && feasible; ++i) feasible = n[i].dot(p) <= static_cast<double>(d[i]);
  if (feasible) return p;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // feasible start (d ≥ 0)
  int w[3];
  int k = 0;  // working set w[0..k)
  const int cap = 50 + 4 * m;
  for (st.iterations = 1; st.iterations <= cap; ++st.iterations) {
    // Minimiser on the working set's planes: q = p − N_Wᵀν, N_W q = d_W.
    Eigen::Vector3d nu = Eigen::Vector3d::Zero();
    Eigen::Vector3d q = p;
    if (k > 0) {
      Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (int a = 0; a < k; ++a) {
        r[a] = n[w[a]].dot(p) - static_cast<double>(d[w[a]]);
        for (int b = 0; b < k; ++b) g(a, b) = n[w[a]].dot(n[w[b]]);
      }
      // Blocking constraints are independent of the working set (n_iᵀs > 0
      // while N_W s = 0), so g's leading k×k block is invertible.
      nu.head(k) = g.topLeftCorner(k, k).partialPivLu().solve(r.head(k));
      for (int a = 0; a < k; ++a) q -= nu[a] * n[w[a]];
    }
    const Eigen::Vector3d s = q - x;
    if (s.squaredNorm() <= kTol * kTol * (1.0 + x.squaredNorm())) {
      int worst = -1;
      for (int a = 0; a < k; ++a)
        if (nu[a] < -1e-12 && (worst < 0 || nu[a] < nu[worst])) worst = a;
      if (worst < 0) return x;  // KKT: ν ≥ 0
      w[worst] = w[--k];        // drop the most negative multiplier
      continue;
    }
    double alpha = 1.0;
    int block = -1;
    for (int i = 0; i < m; ++i) {
      bool in = false;
      for (int a = 0; a < k; ++a) in = in || w[a] == i;
      if (in) continue;
      const double a = n[i].dot(s);
      if (a <= kTol) continue;
      const double t = std::max(0.0, (static_cast<double>(d[i]) - n[i].dot(x)) / a);
      if (t < alpha) alpha = t, block = i;
    }
    x += alpha * s;
    if (block >= 0 && k < 3) w[k++] = block;
  }
  st.converged = false;
  return x;
}

}  // namespace

Eigen::Vector3d ProjectOntoHalfSpaces(const std::vector<Eigen::Vector3d>& normals, const double* d,
                                      const Eigen::Vector3d& p, HalfSpaceProjectionStats* stats) {
  return Project(normals, d, p, stats);
}

Eigen::Vector3d ProjectOntoHalfSpaces(const std::vector<Eigen::Vector3d>& normals, const float* d,
                                      const Eigen::Vector3d& p, HalfSpaceProjectionStats* stats) {
  return Project(normals, d, p, stats);
}

double HalfSpaceSupport(const std::vector<Eigen::Vector3d>& normals, const float* d,
                        const Eigen::Vector3d& y) {
  const double len = y.norm();
  if (!(len > 0)) return 0.0;
  double dmax = 1.0;
  for (size_t i = 0; i < normals.size(); ++i) dmax = std::max(dmax, static_cast<double>(d[i]));
  const double t = 1e6 * dmax / len;
  return y.dot(Project(normals, d, t * y, nullptr));
}

}  // namespace semrec
