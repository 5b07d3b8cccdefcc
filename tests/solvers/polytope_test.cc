// Per-voxel polytope Wulff shapes (object shape priors) in the solver:
// against the same polytope given as the pair's PriorSet shape (vertex
// enumeration, an independent projection and support), and against the
// closed-form optimum of a column whose only cheap interface is the one the
// polytopes allow, in the orientation they allow.
#include <random>

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "priors/object_prior_directions.h"
#include "solvers/solver.h"

namespace semrec {
namespace {

const Eigen::Vector3i kLo(3, 5, 2), kHi(10, 11, 9);  // crosses block faces

struct Case {
  std::vector<Eigen::Vector3d> normals;
  std::vector<float> d;
};

Case RandomPolytope(unsigned seed) {
  Case c;
  c.normals = DirectionSet::Icosahedron(1).directions();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.15f, 0.5f);
  for (size_t k = 0; k < c.normals.size(); ++k) c.d.push_back(u(rng));
  return c;
}

LabelingProblem RandomCosts(int n, PriorSet priors, unsigned seed) {
  LabelingProblem problem(n, std::move(priors));
  problem.AddBox(kLo, kHi);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int z = kLo.z(); z < kHi.z(); ++z)
    for (int y = kLo.y(); y < kHi.y(); ++y)
      for (int x = kLo.x(); x < kHi.x(); ++x)
        for (int i = 0; i < n; ++i) problem.SetDataCost({x, y, z}, i, u(rng));
  return problem;
}

SolverOptions Fixed(int iterations) {
  SolverOptions o;
  o.max_iterations = iterations;
  o.gap_tolerance = 0;
  o.check_interval = iterations;
  return o;
}

// Transition a → b with polytope W in every voxel vs the PriorSet shape W
// for a → b (PriorSet::Set negates it when a > b, the field negates its
// normals): the same problem, so the same iterates up to rounding.
// `also` ≥ 0: the transition a → also shares the distances.
void CompareUniformField(int n, int a, int b, int also = -1) {
  const Case c = RandomPolytope(3 + n);
  PriorSet base(n, WulffPrior{{WulffShape::Ball(0.3)}});
  PriorSet with_shape = base;
  std::vector<double> dd(c.d.begin(), c.d.end());
  with_shape.Set(a, b, WulffPrior{{WulffShape::Polytope(c.normals, dd)}});
  base.Set(a, b, WulffPrior{{WulffShape::Ball(5.0)}});  // must not matter where polytopes are
  if (also >= 0) {
    with_shape.Set(a, also, WulffPrior{{WulffShape::Polytope(c.normals, dd)}});
    base.Set(a, also, WulffPrior{{WulffShape::Ball(5.0)}});
  }

  LabelingProblem field = RandomCosts(n, base, 11);
  field.SetPolytopeTransition(a, b, c.normals);
  if (also >= 0) field.SetPolytopeTransition(a, also, c.normals);
  for (int z = kLo.z(); z < kHi.z(); ++z)
    for (int y = kLo.y(); y < kHi.y(); ++y)
      for (int x = kLo.x(); x < kHi.x(); ++x) field.SetVoxelPolytope({x, y, z}, c.d.data());
  const LabelingProblem shape = RandomCosts(n, with_shape, 11);
  std::string why;
  ASSERT_TRUE(field.Check(&why)) << why;

  SolverSummary sf, ss;
  const LabelingSolution lf = Solve(Fixed(300), field, &sf);
  const LabelingSolution ls = Solve(Fixed(300), shape, &ss);
  EXPECT_NEAR(sf.final()->primal_energy, ss.final()->primal_energy, 1e-4 * std::abs(ss.final()->primal_energy));
  EXPECT_NEAR(sf.final()->dual_energy, ss.final()->dual_energy, 1e-4 * std::abs(ss.final()->dual_energy));
  int differ = 0;
  for (size_t k = 0; k < lf.labels.size(); ++k) differ += lf.labels[k] != ls.labels[k];
  EXPECT_EQ(differ, 0);
  EXPECT_NEAR(LabelingEnergy(field, lf.labels), LabelingEnergy(shape, lf.labels), 1e-6 * lf.labels.size());
}

TEST(VoxelPolytopes, UniformFieldEqualsThePolytopePriorTwoLabels) { CompareUniformField(2, 1, 0); }
TEST(VoxelPolytopes, UniformFieldEqualsThePolytopePriorThreeLabels) { CompareUniformField(3, 0, 2); }
TEST(VoxelPolytopes, UniformFieldEqualsThePolytopePriorReversed) { CompareUniformField(3, 2, 1); }
TEST(VoxelPolytopes, UniformFieldOnTwoTransitionsEqualsThePolytopePriors) { CompareUniformField(4, 2, 0, 1); }

// A 4×4×8 column, object (label 1) favoured below z = 4 by 1 per voxel and
// disfavoured above by 1.2, or the other way up (`object_above`). The
// isotropic prior (radius 10) makes every interface too dear; only the voxels
// of layer z = 3 (whose +z edges carry the interface between z = 3 and 4)
// have a polytope, with d = 0.5 for the normal +z out of the object and 50
// for the five others. Object below: the interface costs 16·0.5 and the
// optimum is the split, E = −64 + 8 = −56. Object above: its normal out of
// the object is −z, the split costs −64 + 800, and all free (E = 0) wins.
void Column(int n, bool object_above) {
  LabelingProblem problem(n, PriorSet(n, WulffPrior{{WulffShape::Ball(10.0)}}));
  problem.AddBox({0, 0, 0}, {4, 4, 8});
  const std::vector<Eigen::Vector3d> axes{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  problem.SetPolytopeTransition(1, 0, axes);  // object → free
  const float d[6] = {50, 50, 50, 50, 0.5f, 50};
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const bool want = object_above ? z >= 4 : z < 4;
        problem.SetDataCost({x, y, z}, 1, want ? -1.0f : 1.2f);
        for (int l = 2; l < n; ++l) problem.SetDataCost({x, y, z}, l, 5.0f);
        if (z == 3) problem.SetVoxelPolytope({x, y, z}, d);
      }
  SolverOptions o;
  o.max_iterations = 4000;
  SolverSummary summary;
  const LabelingSolution sol = Solve(o, problem, &summary);
  const double expected = object_above ? 0.0 : -56.0;
  EXPECT_NEAR(summary.final()->primal_energy, expected, 0.05) << summary.BriefReport();
  EXPECT_NEAR(LabelingEnergy(problem, sol.labels), expected, 1e-4);
  for (int z = 0; z < 8; ++z) {
    auto [b, v] = problem.blocks().Locate({1, 2, z});
    EXPECT_EQ(sol.labels[static_cast<size_t>(b) * kBlockVoxels + v], !object_above && z < 4 ? 1 : 0)
        << "z " << z;
  }
}

TEST(VoxelPolytopes, ColumnTwoLabelsObjectBelow) { Column(2, false); }
TEST(VoxelPolytopes, ColumnTwoLabelsObjectAbove) { Column(2, true); }
TEST(VoxelPolytopes, ColumnThreeLabelsObjectBelow) { Column(3, false); }
TEST(VoxelPolytopes, ColumnThreeLabelsObjectAbove) { Column(3, true); }

TEST(VoxelPolytopes, BadFieldsAreRejected) {
  LabelingProblem p(3, PriorSet(3, WulffPrior{{WulffShape::Ball(1)}}));
  p.AddBox({0, 0, 0}, {3, 3, 3});
  const float d[2] = {1.0f, 1.0f};
  EXPECT_THROW(p.SetVoxelPolytope({1, 1, 1}, d), ValueError);  // before SetPolytopeTransition
  EXPECT_THROW(p.SetPolytopeTransition(1, 1, {{0, 0, 1}}), ValueError);
  EXPECT_THROW(p.SetPolytopeTransition(0, 3, {{0, 0, 1}}), ValueError);
  p.SetPolytopeTransition(1, 0, {{0, 0, 1}, {0, 0, -1}});
  EXPECT_THROW(p.SetPolytopeTransition(0, 1, {{0, 0, 1}, {0, 0, -1}}), ValueError);  // one per pair
  EXPECT_THROW(p.SetPolytopeTransition(1, 2, {{0, 0, 1}}), ValueError);  // another normal count
  const float bad[2] = {1.0f, -0.5f};
  p.SetVoxelPolytope({2, 1, 0}, bad);
  std::string why;
  EXPECT_FALSE(p.Check(&why));
  EXPECT_NE(why.find("(2, 1, 0) is -0.5"), std::string::npos) << why;
  p.SetVoxelPolytope({2, 1, 0}, d);  // replaces
  EXPECT_TRUE(p.Check(&why)) << why;

  PriorSet sum(3, WulffPrior{{WulffShape::Ball(1)}});
  sum.Set(0, 1, WulffPrior{{WulffShape::Ball(1), WulffShape::Ball(0.5)}});
  LabelingProblem q(3, sum);
  q.AddBox({0, 0, 0}, {2, 2, 2});
  q.SetPolytopeTransition(0, 1, {{0, 0, 1}, {0, 0, -1}});
  EXPECT_FALSE(q.Check(&why));
  EXPECT_NE(why.find("2 summands"), std::string::npos) << why;
}

}  // namespace
}  // namespace semrec
