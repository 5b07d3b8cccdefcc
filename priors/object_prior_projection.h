// Fast exact Euclidean projection onto a polytope {q : n_iᵀq ≤ d_i} that
// contains the origin (d_i ≥ 0), for the many-faced Wulff shapes of object
// priors (162 faces at level 2). HalfSpacePolytope (priors/polytope.h)
// enumerates vertices and active sets, O(m³) per call (≈ 0.2 s for 162
// faces); this is the primal active-set method (Nocedal & Wright, Alg. 16.3,
// Hessian I) started at the feasible origin: O(m) per iteration, a handful of
// iterations, at most 3 constraints in the working set, nothing precomputed.
//
//   ObjectPriorLookup lookup(prior, pose);                  // priors/object_prior_lookup.h
//   std::vector<double> d(lookup.num_directions());
//   lookup.Distances(voxel_center_m, d.data());
//   Eigen::Vector3d q = ProjectOntoHalfSpaces(lookup.normals(), d.data(), dual);
#pragma once

#include <vector>

#include <Eigen/Core>

namespace semrec {

struct HalfSpaceProjectionStats {
  int iterations = 0;
  bool converged = true;  // false: the iteration cap was hit (result feasible, maybe not optimal)
};

// `normals` unit (as ObjectPriorLookup::normals()), d[i] ≥ 0 finite (not
// checked: this is the solver's inner loop). Returns p itself when feasible.
Eigen::Vector3d ProjectOntoHalfSpaces(const std::vector<Eigen::Vector3d>& normals, const double* d,
                                      const Eigen::Vector3d& p,
                                      HalfSpaceProjectionStats* stats = nullptr);
Eigen::Vector3d ProjectOntoHalfSpaces(const std::vector<Eigen::Vector3d>& normals, const float* d,
                                      const Eigen::Vector3d& p,
                                      HalfSpaceProjectionStats* stats = nullptr);

// The support function σ_W(y) = max_{p ∈ W} pᵀy of the same polytope, which
// must be bounded (its normals positively span R³, as every DirectionSet
// does): yᵀp* with p* = Proj_W(t·y), t = 1e6·max(d, 1)/‖y‖. p* ∈ W, and for
// every q ∈ W the projection's optimality (t·y − p*)ᵀ(q − p*) ≤ 0 gives
// yᵀq − yᵀp* ≤ p*ᵀ(q − p*)/t ≤ 2R²/t (R: radius of W), so the value is exact
// up to ≈ 2e-6·R·‖y‖ for R ≈ max d: the solver's energy report, not its steps.
double HalfSpaceSupport(const std::vector<Eigen::Vector3d>& normals, const float* d,
                        const Eigen::Vector3d& y);

}  // namespace semrec
