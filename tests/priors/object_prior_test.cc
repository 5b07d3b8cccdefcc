// Discrete object priors: the trained prior reproduces the training mesh's
// normal field (argmin d_n vs an exact clipped per-voxel mean normal), the
// Wulff polytope's support function against brute force, the pose lookup,
// determinism and bad meshes.
#include <cmath>
#include <chrono>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "priors/object_prior.h"
#include "priors/object_prior_lookup.h"
#include "priors/object_prior_mesh.h"
#include "priors/object_prior_projection.h"
#include "tests/priors/object_prior_test_util.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

using Eigen::Vector3d;
namespace fs = std::filesystem;

ObjectPriorOptions SphereOptions() {
  ObjectPriorOptions o;
  o.object_label = "ball";
  o.voxel_size_m = 0.25;
  o.alignments = {Eigen::Matrix4d::Identity()};  // the mesh is already in the reference frame
  return o;
}

struct MatchStats {
  int checked = 0, matched = 0;
};

// For voxels crossed by a nearly flat piece of surface (≥ 30% of a voxel
// face, resultant ≥ 0.97): argmin d_n within one bin of the mean normal.
MatchStats CompareWithMesh(const ObjectPrior& prior, const std::vector<Vector3d>& v,
                           const std::vector<Eigen::Vector3i>& t, bool flip) {
  MatchStats s;
  const double face = prior.grid.voxel_size_m * prior.grid.voxel_size_m;
  for (const auto& [index, vn] : testing::ExactVoxelNormals(v, t, flip, prior.grid)) {
    if (vn.area < 0.3 * face || vn.weighted.norm() < 0.97 * vn.area) continue;
    const Eigen::Vector3i ijk = prior.grid.FromLinearIndex(index);
    const Vector3d mean = vn.weighted.normalized();
    int expected = 0;  // nearest direction, by brute force
    for (int n = 1; n < prior.num_directions(); ++n)
      if (prior.directions[n].dot(mean) > prior.directions[expected].dot(mean)) expected = n;
    EXPECT_NE(prior.VoxelDistances(ijk), nullptr) << "voxel " << index << " has surface but no prior";
    const int got = prior.MinCostDirection(ijk);
    const auto& nb = prior.directions.neighbors(expected);
    ++s.checked;
    if (got == expected || std::find(nb.begin(), nb.end(), got) != nb.end()) ++s.matched;
  }
  return s;
}

TEST(ObjectPriorDirections, IcosahedronCountsNeighboursAndNearest) {
  for (int level = 0; level <= 3; ++level) {
    const DirectionSet s = DirectionSet::Icosahedron(level);
    ASSERT_EQ(s.size(), 10 * (1 << (2 * level)) + 2);
    int six = 0;
    for (int n = 0; n < s.size(); ++n) {
      EXPECT_NEAR(s[n].norm(), 1.0, 1e-12);
      const size_t k = s.neighbors(n).size();
      EXPECT_TRUE(k == 5 || k == 6) << k;
      six += k == 6;
    }
    EXPECT_EQ(six, s.size() - 12);  // Euler: exactly 12 vertices of valence 5
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    for (int i = 0; i < 100; ++i) {
      const Vector3d v = Vector3d(g(rng), g(rng), g(rng)).normalized();
      const int n = s.Nearest(v);
      for (int m = 0; m < s.size(); ++m) EXPECT_LE(s[m].dot(v), s[n].dot(v) + 1e-15);
    }
  }
  EXPECT_THROW(DirectionSet::Icosahedron(5), ValueError);
}

TEST(ObjectPrior, UnsmoothedPriorReproducesTheNormalFieldOfASphere) {
  const TriMesh sphere = testing::UvEllipsoid({1.5, 1.0, 0.8}, 40);
  ObjectPriorOptions o = SphereOptions();
  o.direction_smoothing_deg = 0;
  o.spatial_smoothing_voxels = 0;
  const ObjectPrior prior = TrainObjectPrior({{"ellipsoid", sphere}}, o);
  std::string why;
  ASSERT_TRUE(prior.Check(&why)) << why;
  const MatchStats s = CompareWithMesh(prior, sphere.vertices, sphere.triangles, false);
  EXPECT_GT(s.checked, 100);
  EXPECT_EQ(s.matched, s.checked);
  // Far from the surface (the centre) there is no prior: default distances.
  EXPECT_EQ(prior.VoxelDistances(prior.grid.WorldToVoxel(Vector3d::Zero())), nullptr);
}

TEST(ObjectPrior, SmoothedPriorStillReproducesTheNormalField) {
  const TriMesh sphere = testing::UvEllipsoid({1.5, 1.0, 0.8}, 40);
  const ObjectPrior prior = TrainObjectPrior({{"ellipsoid", sphere}}, SphereOptions());
  const MatchStats s = CompareWithMesh(prior, sphere.vertices, sphere.triangles, false);
  EXPECT_GT(s.checked, 100);
  EXPECT_GE(s.matched, 0.98 * s.checked) << s.matched << " of " << s.checked;
  // Cheapest distance is where the surface is: below the default everywhere on it.
  for (float d : prior.distances) EXPECT_LE(d, prior.default_distance + 1e-5f);
}

TEST(ObjectPrior, BeetleReproducesItsNormalField) {
  SEMREC_REQUIRE_SHARED_DATA("meshes/beetle.obj");
  const fs::path path = testing::SharedDataDir() / "meshes" / "beetle.obj";
  const TriMesh mesh = ReadObjectMesh(path);
  ObjectPriorOptions o;
  o.voxel_size_m = 0.1;
  const ObjectPrior prior = TrainObjectPrior({{"beetle", mesh}}, o);
  // The same normalisation, applied here, and the outward orientation.
  const Eigen::Matrix4d a = NormalizingAlignment(mesh, "beetle", o);
  std::vector<Vector3d> v;
  for (const auto& p : mesh.vertices) v.push_back(a.topLeftCorner<3, 3>() * p + a.topRightCorner<3, 1>());
  double vol = 0;
  for (const auto& t : mesh.triangles) vol += v[t[0]].dot(v[t[1]].cross(v[t[2]]));
  Eigen::AlignedBox3d box;
  for (const auto& p : v) box.extend(p);
  EXPECT_NEAR(box.sizes().maxCoeff(), o.reference_extent_m, 1e-9);
  EXPECT_NEAR(box.center().norm(), 0.0, 1e-9);
  EXPECT_LT(box.sizes().z(), box.sizes().x());  // y-up car: length along x, lower than long
  const MatchStats s = CompareWithMesh(prior, v, mesh.triangles, vol < 0);
  EXPECT_GT(s.checked, 200);
  EXPECT_GE(s.matched, 0.97 * s.checked) << s.matched << " of " << s.checked;
}

TEST(ObjectPrior, PolytopeSupportEqualsBruteForceMaximum) {
  ObjectPriorOptions o = SphereOptions();
  o.directions_level = 1;
  const ObjectPrior prior = TrainObjectPrior({{"s", testing::UvEllipsoid({1.5, 1.0, 0.8}, 24)}}, o);
  const ObjectPriorLookup lookup(prior, Eigen::Matrix4d::Identity());
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  int tested = 0;
  for (std::int64_t vi = 0; vi < prior.grid.num_voxels() && tested < 3; vi += 97) {
    const Eigen::Vector3i ijk = prior.grid.FromLinearIndex(vi);
    const float* d = prior.VoxelDistances(ijk);
    if (!d) continue;
    ++tested;
    const HalfSpacePolytope w = lookup.Polytope(prior.grid.VoxelCenter(ijk));
    std::string why;
    ASSERT_TRUE(w.Check(&why)) << why;
    // The cheapest facet is never redundant: φ(n_min) = d_min.
    const int nmin = prior.MinCostDirection(ijk);
    EXPECT_NEAR(w.Support(prior.directions[nmin]), d[nmin], 1e-6);
    for (int n = 0; n < prior.num_directions(); ++n) EXPECT_LE(w.Support(prior.directions[n]), d[n] + 1e-6);
    // Brute force: the feasible points among samples of a box holding W.
    const double r = 2.0 * prior.default_distance;
    std::uniform_real_distribution<double> u(-r, r);
    std::vector<Vector3d> inside;
    while (inside.size() < 40000) {
      const Vector3d p(u(rng), u(rng), u(rng));
      bool ok = true;
      for (int n = 0; n < prior.num_directions() && ok; ++n) ok = prior.directions[n].dot(p) <= d[n];
      if (ok) inside.push_back(p);
    }
    for (int k = 0; k < 20; ++k) {
      const Vector3d y = Vector3d(g(rng), g(rng), g(rng)) * 2.0;
      double brute = 0;
      for (const auto& p : inside) brute = std::max(brute, p.dot(y));
      const double phi = w.Support(y);
      EXPECT_GE(phi, brute - 1e-9);
      EXPECT_LE(phi - brute, 0.06 * phi) << "y " << y.transpose();
    }
  }
  EXPECT_EQ(tested, 3);
}

TEST(ObjectPrior, LookupFollowsThePoseAndInterpolates) {
  ObjectPriorOptions o = SphereOptions();
  o.directions_level = 1;
  const ObjectPrior prior = TrainObjectPrior({{"s", testing::UvEllipsoid({1.5, 1.0, 0.8}, 24)}}, o);
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // rotate 90° about z, scale 2, shift
  pose.topLeftCorner<3, 3>() = 2.0 * Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  pose.topRightCorner<3, 1>() = Vector3d(10, -3, 1);
  const ObjectPriorLookup lookup(prior, pose);
  for (int n = 0; n < prior.num_directions(); ++n) {
    const Vector3d& ref = prior.directions[n];
    EXPECT_NEAR((lookup.normals()[n] - Vector3d(-ref.y(), ref.x(), ref.z())).norm(), 0, 1e-12);
  }
  std::vector<double> d(static_cast<size_t>(prior.num_directions())), d2 = d;
  int trained = 0;
  for (std::int64_t vi = 0; vi < prior.grid.num_voxels(); ++vi) {
    const Eigen::Vector3i ijk = prior.grid.FromLinearIndex(vi);
    const float* ref = prior.VoxelDistances(ijk);
    const Eigen::Vector3i next = ijk + Eigen::Vector3i::UnitX();
    const float* ref2 = prior.VoxelDistances(next);
    if (!ref || !ref2) continue;
    ++trained;
    const Vector3d c = prior.grid.VoxelCenter(ijk);
    const Vector3d world = pose.topLeftCorner<3, 3>() * c + pose.topRightCorner<3, 1>();
    ASSERT_TRUE(lookup.Distances(world, d.data()));
    const Vector3d mid = 0.5 * (c + prior.grid.VoxelCenter(next));
    lookup.Distances(pose.topLeftCorner<3, 3>() * mid + pose.topRightCorner<3, 1>(), d2.data());
    for (int n = 0; n < prior.num_directions(); ++n) {
      EXPECT_NEAR(d[n], ref[n], 1e-5);
      EXPECT_NEAR(d2[n], 0.5 * (ref[n] + ref2[n]), 1e-5);
    }
  }
  EXPECT_GT(trained, 50);
  // Far outside: the default, and not trained.
  EXPECT_FALSE(lookup.Distances(Vector3d(1e4, 0, 0), d.data()));
  EXPECT_FALSE(lookup.InsideVolume(Vector3d(1e4, 0, 0)));
  EXPECT_TRUE(lookup.InsideVolume(pose.topRightCorner<3, 1>()));  // the reference origin
  for (double x : d) EXPECT_FLOAT_EQ(static_cast<float>(x), prior.default_distance);
  Eigen::Matrix4d shear = Eigen::Matrix4d::Identity();
  shear(0, 1) = 0.3;
  EXPECT_THROW(ObjectPriorLookup(prior, shear), ValueError);
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(0, 0) = -1;
  EXPECT_THROW(ObjectPriorLookup(prior, mirror), ValueError);
}

TEST(ObjectPrior, DeformedInstancesAreDeterministicAndRecorded) {
  ObjectPriorOptions o = SphereOptions();
  o.directions_level = 1;
  o.deformed_instances = 2;
  const TriMesh mesh = testing::UvEllipsoid({1.5, 1.0, 0.8}, 16);
  const ObjectPrior a = TrainObjectPrior({{"s", mesh}}, o), b = TrainObjectPrior({{"s", mesh}}, o);
  EXPECT_EQ(a.distances, b.distances);
  EXPECT_EQ(a.slot, b.slot);
  EXPECT_NE(a.alignment_json.find("\"instances\":3"), std::string::npos) << a.alignment_json;
  o.deformed_instances = 0;
  EXPECT_NE(TrainObjectPrior({{"s", mesh}}, o).distances, a.distances);
}

TEST(ObjectPrior, BadMeshesAndOptionsFailWithMessages) {
  ObjectPriorOptions o = SphereOptions();
  auto message = [&](const std::vector<ObjectTrainingMesh>& m, const ObjectPriorOptions& opt) {
    try {
      TrainObjectPrior(m, opt);
    } catch (const ValueError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"empty_one", TriMesh{}}}, o).find("empty_one"), std::string::npos);
  TriMesh bad = testing::UvEllipsoid({1, 1, 1}, 8);
  bad.vertices[3].x() = std::nan("");
  EXPECT_NE(message({{"nan_mesh", bad}}, o).find("nan_mesh"), std::string::npos);
  bad = testing::UvEllipsoid({1, 1, 1}, 8);
  bad.triangles[0][1] = 100000;
  EXPECT_NE(message({{"bad_index", bad}}, o).find("bad_index"), std::string::npos);
  EXPECT_NE(message({}, o).find("no training meshes"), std::string::npos);
  o.alignments.push_back(Eigen::Matrix4d::Identity());  // two alignments, one mesh
  EXPECT_NE(message({{"s", testing::UvEllipsoid({1, 1, 1}, 8)}}, o).find("2 alignments"), std::string::npos);
  ObjectPriorOptions c;
  std::string why;
  c.voxel_size_m = -1;
  EXPECT_FALSE(c.Check(&why));
  EXPECT_NE(why.find("voxel_size_m -1"), std::string::npos) << why;
  c = {};
  c.probability_floor = 0;
  EXPECT_FALSE(c.Check(&why));
  EXPECT_NE(why.find("probability_floor"), std::string::npos) << why;
  c = {};
  c.object_label = "free";
  EXPECT_FALSE(c.Check(&why));
  // Mesh files: missing, no triangles, non-finite vertex.
  testing::ScratchDir dir;
  EXPECT_THROW(ReadObjectMesh(dir / "missing.obj"), IoError);
  WriteTextFileAtomically(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  try {
    ReadObjectMesh(dir / "points.obj");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("points.obj"), std::string::npos) << e.what();
  }
  WriteTextFileAtomically(dir / "nan.obj", "v 0 0 0\nv 1 0 1e999\nv 0 1 0\nf 1 2 3\n");
  try {
    ReadObjectMesh(dir / "nan.obj");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nan.obj"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semrec
namespace semrec {
namespace {

// The fast active-set projection against the exact enumeration of
// HalfSpacePolytope, on trained voxels of levels 1 and 2.
TEST(ObjectPriorProjection, ActiveSetEqualsExactEnumeration) {
  for (int level : {1, 2}) {
    ObjectPriorOptions o = SphereOptions();
    o.directions_level = level;
    const ObjectPrior prior = TrainObjectPrior({{"s", testing::UvEllipsoid({1.5, 1.0, 0.8}, 24)}}, o);
    const ObjectPriorLookup lookup(prior, Eigen::Matrix4d::Identity());
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    int voxels = 0, max_iterations = 0;
    double exact_ms = 0, fast_ms = 0;
    for (std::int64_t vi = 0; vi < prior.grid.num_voxels() && voxels < (level == 1 ? 6 : 2); vi += 53) {
      const Eigen::Vector3i ijk = prior.grid.FromLinearIndex(vi);
      const float* d = prior.VoxelDistances(ijk);
      if (!d) continue;
      ++voxels;
      const HalfSpacePolytope w = lookup.Polytope(prior.grid.VoxelCenter(ijk));
      for (int k = 0; k < 100; ++k) {
        const Vector3d p = Vector3d(g(rng), g(rng), g(rng)) * (k % 3 == 0 ? 1.0 : 8.0);
        const auto t0 = std::chrono::steady_clock::now();
        const Vector3d exact = w.Project(p);
        const auto t1 = std::chrono::steady_clock::now();
        HalfSpaceProjectionStats st;
        const Vector3d fast = ProjectOntoHalfSpaces(lookup.normals(), d, p, &st);
        const auto t2 = std::chrono::steady_clock::now();
        exact_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
        fast_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
        EXPECT_TRUE(st.converged);
        max_iterations = std::max(max_iterations, st.iterations);
        EXPECT_NEAR((fast - exact).norm(), 0.0, 1e-7) << "level " << level << " p " << p.transpose();
        EXPECT_TRUE(w.Contains(fast, 1e-9));
      }
    }
    EXPECT_GT(voxels, 1);
    RecordProperty(fmt::format("level{}_exact_ms", level), std::to_string(exact_ms / (100 * voxels)));
    RecordProperty(fmt::format("level{}_fast_ms", level), std::to_string(fast_ms / (100 * voxels)));
    RecordProperty(fmt::format("level{}_max_iterations", level), max_iterations);
  }
}

// σ_W through the far projection against the enumeration's exact support,
// for directions of every length.
TEST(ObjectPriorProjection, SupportEqualsExactEnumeration) {
  ObjectPriorOptions o = SphereOptions();
  o.directions_level = 1;
  const ObjectPrior prior = TrainObjectPrior({{"s", testing::UvEllipsoid({1.5, 1.0, 0.8}, 24)}}, o);
  const ObjectPriorLookup lookup(prior, Eigen::Matrix4d::Identity());
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  int voxels = 0;
  for (std::int64_t vi = 0; vi < prior.grid.num_voxels() && voxels < 4; vi += 37) {
    const Eigen::Vector3i ijk = prior.grid.FromLinearIndex(vi);
    const float* d = prior.VoxelDistances(ijk);
    if (!d) continue;
    ++voxels;
    const HalfSpacePolytope w = lookup.Polytope(prior.grid.VoxelCenter(ijk));
    for (int k = 0; k < 50; ++k) {
      const Vector3d y = Vector3d(g(rng), g(rng), g(rng)) * std::pow(10.0, k % 5 - 2);
      const double exact = w.Support(y);
      EXPECT_NEAR(HalfSpaceSupport(lookup.normals(), d, y), exact, 1e-5 * (1.0 + exact)) << y.transpose();
    }
    // A normal of S itself: σ(n) ≤ d_n, with equality for the cheapest one.
    const int cheapest = prior.MinCostDirection(ijk);
    EXPECT_NEAR(HalfSpaceSupport(lookup.normals(), d, lookup.normals()[cheapest]), d[cheapest], 1e-5);
  }
  EXPECT_EQ(voxels, 4);
  EXPECT_EQ(HalfSpaceSupport(lookup.normals(), prior.distances.data(), Vector3d::Zero()), 0.0);
}

}  // namespace
}  // namespace semrec
