// End-to-end: `semrec train-prior --object-meshes` on the two Beetle meshes,
// `semrec show-prior` on the .vdb it writes, and bad object inputs.
#include <fmt/format.h>
#include <gtest/gtest.h>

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
