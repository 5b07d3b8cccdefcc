// End-to-end: `semrec train-prior --object-meshes` on the two Beetle meshes,
// `semrec show-prior` on the .vdb it writes, and bad object inputs.
#include <cstdio>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

std::string Q(const fs::path& p) { return fmt::format("'{}'", p.string()); }

TEST(ObjectPriorApp, BeetlePriorIsTrainedAndDrawn) {
  SEMREC_REQUIRE_SHARED_DATA("meshes/beetle-alt.obj");
  ScratchDir dir;
  const std::string bin = testing::SemrecBinary().string();
  const fs::path meshes = testing::SharedDataDir() / "meshes";
  std::string out;
  const fs::path prior = dir / "car_prior.vdb";
  ASSERT_EQ(testing::RunCommand(bin + " --log-level warn train-prior --object-meshes " +
                                    Q(meshes / "beetle.obj") + " " + Q(meshes / "beetle-alt.obj") +
                                    " --out " + Q(prior) + " --directions-level 1 --voxel-size 0.2"
                                    " --deformed-instances 1", &out), 0) << out;
  EXPECT_NE(out.find("42 directions"), std::string::npos) << out;
  EXPECT_NE(out.find("1 deformed copies"), std::string::npos) << out;
  ASSERT_TRUE(fs::exists(prior));
  ASSERT_EQ(testing::RunCommand(bin + " show-prior " + Q(prior) + " --out " + Q(dir / "plots"), &out), 0)
      << out;
  for (const char* f : {"slice_xz.png", "slice_xy.png", "slice_yz.png"})
    EXPECT_GT(fs::file_size(dir / "plots" / f), 100u) << f;
}

// A closed box "car" (4 × 1.6 × 1.4 m) rendered on its ground slab, a prior
// trained on the same box, placed where synth.json says the box stands: the
// reconstruction runs with the polytopes in place and keeps the car.
TEST(ObjectPriorApp, ReconstructUsesAPlacedObjectPrior) {
  ScratchDir dir;
  const std::string bin = testing::SemrecBinary().string();
  std::string out;
  testing::WriteBytes(dir / "box.obj",
                      "v -2 -0.8 0\nv 2 -0.8 0\nv 2 0.8 0\nv -2 0.8 0\n"
                      "v -2 -0.8 1.4\nv 2 -0.8 1.4\nv 2 0.8 1.4\nv -2 0.8 1.4\n"
                      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                      "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  ASSERT_EQ(testing::RunCommand(bin + " --log-level warn synth --mesh " + Q(dir / "box.obj") +
                                    " --label car --mesh-margin 1.5 --voxel-size 0.2 --street-views 0"
                                    " --orbit-views 8 --orbit-height 3 --aerial-views 1 --width 96 --height 72"
                                    " --out " + Q(dir / "scene"), &out), 0) << out;
  const nlohmann::json synth = nlohmann::json::parse(ReadFileToString(dir / "scene" / "synth.json"));
  const auto& lo = synth["mesh_box_m"]["min"];
  const auto& hi = synth["mesh_box_m"]["max"];
  EXPECT_NEAR(hi[0].get<double>() - lo[0].get<double>(), 4.0, 1e-9);  // up axis 2: as stored
  const std::string pose = fmt::format("{},{},{},0", 0.5 * (lo[0].get<double>() + hi[0].get<double>()),
                                       0.5 * (lo[1].get<double>() + hi[1].get<double>()),
                                       0.5 * (lo[2].get<double>() + hi[2].get<double>()));
  ASSERT_EQ(testing::RunCommand(bin + " --log-level warn train-prior --object-meshes " + Q(dir / "box.obj") +
                                    " --mesh-up-axis 2 --directions-level 1 --voxel-size 0.2 --out " +
                                    Q(dir / "box.vdb"), &out), 0) << out;
  ASSERT_EQ(testing::RunCommand(bin + " --log-level warn reconstruct " + Q(dir / "scene") + " --out " +
                                    Q(dir / "r") + " --voxel-size 0.2 --iterations 400 --no-meshes --no-slices"
                                    " --object-prior " + Q(dir / "box.vdb") + " --object-pose " + pose,
                                &out), 0) << out;
  const nlohmann::json summary = nlohmann::json::parse(ReadFileToString(dir / "r" / "summary.json"));
  EXPECT_EQ(summary["object_prior"]["label"], "car");
  // Default: every transition out of the car (free, ground, building, vegetation, clutter).
  EXPECT_EQ(summary["object_prior"]["transitions"].size(), 5u) << summary["object_prior"].dump();
  EXPECT_GT(summary["object_prior"]["voxels"].get<int>(), 300);  // the 4.4×2×1.8 m prior box at 0.2 m
  ASSERT_EQ(testing::RunCommand(bin + " eval --gt " + Q(dir / "scene") + " --result " +
                                    Q(dir / "r" / "labels.vdb") + " --json " + Q(dir / "e.json"), &out), 0)
      << out;
  const nlohmann::json eval = nlohmann::json::parse(ReadFileToString(dir / "e.json"));
  EXPECT_GT(eval["per_class_iou"]["car"].get<double>(), 0.5) << out;

  // Without --object-pose the pose comes from the data term: the box centre
  // (its bottom on the ground top at z = 0) and its long axis along x.
  ASSERT_EQ(testing::RunCommand(bin + " --log-level warn reconstruct " + Q(dir / "scene") + " --out " +
                                    Q(dir / "auto") + " --voxel-size 0.2 --iterations 100 --no-meshes --no-slices"
                                    " --object-prior " + Q(dir / "box.vdb"), &out), 0) << out;
  const nlohmann::json autos = nlohmann::json::parse(ReadFileToString(dir / "auto" / "summary.json"));
  double x = 0, y = 0, z = 0, yaw = 0, scale = 0;
  ASSERT_EQ(std::sscanf(autos["object_prior"]["pose"].get<std::string>().c_str(), "%lf,%lf,%lf,%lf,%lf", &x,
                        &y, &z, &yaw, &scale), 5) << autos["object_prior"].dump();
  EXPECT_NEAR(x, 0.5 * (lo[0].get<double>() + hi[0].get<double>()), 0.2);
  EXPECT_NEAR(y, 0.5 * (lo[1].get<double>() + hi[1].get<double>()), 0.2);
  EXPECT_NEAR(z, 0.5 * (lo[2].get<double>() + hi[2].get<double>()), 0.25);
  EXPECT_NEAR(yaw, 0.0, 5.0);
  EXPECT_EQ(scale, 1.0);
  EXPECT_NE(autos["object_prior"]["pose_from"].get<std::string>().find("ground top"), std::string::npos)
      << autos["object_prior"].dump();

  // Bad combinations name the flag or the label.
  const std::string base = bin + " reconstruct " + Q(dir / "scene") + " --out " + Q(dir / "bad");
  EXPECT_EQ(testing::RunCommand(base + " --object-pose 0,0,0,0", &out), 1) << out;
  EXPECT_NE(out.find("--object-pose needs --object-prior"), std::string::npos) << out;
  EXPECT_EQ(testing::RunCommand(base + " --object-prior " + Q(dir / "box.vdb") + " --object-pose " + pose +
                                    " --object-label boat", &out), 1) << out;
  EXPECT_NE(out.find("'boat' is not an occupied label"), std::string::npos) << out;
  EXPECT_EQ(testing::RunCommand(base + " --object-prior " + Q(dir / "box.vdb") + " --object-pose 0,0,x,0", &out),
            1) << out;
  EXPECT_NE(out.find("'x' is not a finite number"), std::string::npos) << out;
  EXPECT_EQ(testing::RunCommand(base + " --dataterm tsdf --object-prior " + Q(dir / "box.vdb") +
                                    " --object-pose " + pose, &out), 1) << out;
  EXPECT_NE(out.find("not tsdf"), std::string::npos) << out;
}

TEST(ObjectPriorApp, BadObjectInputsFailWithTheFileName) {
  ScratchDir dir;
  const std::string bin = testing::SemrecBinary().string();
  std::string out;
  testing::WriteBytes(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(testing::RunCommand(bin + " train-prior --object-meshes " + Q(dir / "points.obj") +
                                    " --out " + Q(dir / "p.vdb"), &out), 1) << out;
  EXPECT_NE(out.find("points.obj"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "p.vdb"));
  testing::WriteBytes(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(testing::RunCommand(bin + " train-prior --object-meshes " + Q(dir / "tri.obj") +
                                    " --out " + Q(dir / "p.vdb") + " --directions-level 9", &out), 1) << out;
  EXPECT_NE(out.find("directions_level 9"), std::string::npos) << out;
  testing::WriteBytes(dir / "cut.vdb", "\x20\x42\x44\x56");
  EXPECT_EQ(testing::RunCommand(bin + " show-prior " + Q(dir / "cut.vdb") + " --out " + Q(dir / "o"), &out), 1)
      << out;
  EXPECT_NE(out.find("cut.vdb"), std::string::npos) << out;
}

}  // namespace
}  // namespace semrec
