#include "mvs/sfm/colmap_runner.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/colmap_model.h"
#include "tests/mvs/sfm/fake_colmap.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

// A folder of `n` image files (the fake never decodes them) and a COLMAP model
// registering the first `registered` of them.
void MakeInputs(const fs::path& images, const fs::path& model, int n, int registered) {
  Dataset d;
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, 64, 48, {50, 50, 32, 24});
  for (int i = 0; i < n; ++i) {
    const std::string name = fmt::format("frame_{:03d}.png", i);
    testing::WriteBytes(images / name, "not decoded by the fake");
    if (i >= registered) continue;
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.name = name;
    v.camera_id = 1;
    v.cam_from_world.translation = Eigen::Vector3d(-0.1 * i, 0, 0);
    d.views.push_back(v);
  }
  WriteColmapModel(d, model, ColmapModelFormat::kText);
}

ColmapOptions FakeOptions(const testing::FakeColmap& fake) {
  ColmapOptions o;
  o.colmap_path = fake.script.string();
  o.num_threads = 1;
  return o;
}

TEST(ColmapRunner, FailingStepIsNamedWithColmapsMessage) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path(), "mapper", "ERROR: failed to create sparse model");
  MakeInputs(dir / "images", fake.model, 3, 3);
  ColmapRunner runner(dir / "ws", dir / "images", FakeOptions(fake));
  EXPECT_EQ(runner.matcher(), MatcherKind::kExhaustive);  // 3 images
  try {
    runner.Run();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'mapper'"), std::string::npos) << what;
    EXPECT_NE(what.find("ERROR: failed to create sparse model"), std::string::npos) << what;
    EXPECT_NE(what.find("exit status 1"), std::string::npos) << what;
    EXPECT_NE(what.find("mapper.log"), std::string::npos) << what;
  }
  // The finished steps are recorded, the failed one is not, and it left no model.
  const auto steps = nlohmann::json::parse(ReadFileToString(dir / "ws" / "steps.json"));
  EXPECT_TRUE(steps.contains("feature_extractor"));
  EXPECT_TRUE(steps.contains("matcher"));
  EXPECT_FALSE(steps.contains("mapper"));
  EXPECT_FALSE(fs::exists(dir / "ws" / "sparse" / "0"));
  EXPECT_NE(ReadFileToString(dir / "ws" / "logs" / "mapper.log").find("failed to create"), std::string::npos);
}

TEST(ColmapRunner, RerunSkipsFinishedStepsAndRedoesChangedOnes) {
  testing::ScratchDir dir;
  auto fake = testing::WriteFakeColmap(dir.path(), "mapper", "ERROR: boom");
  MakeInputs(dir / "images", fake.model, 4, 4);
  EXPECT_THROW(ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run(), Error);
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"feature_extractor", "exhaustive_matcher", "mapper"}));

  fs::remove(fake.calls);
  fake = testing::WriteFakeColmap(dir.path());  // now every step succeeds
  const fs::path undistorted = ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run();
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"mapper", "image_undistorter"}));
  EXPECT_EQ(ReadColmapModel(undistorted / "sparse").views.size(), 4u);

  fs::remove(fake.calls);
  ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run();
  EXPECT_TRUE(fake.Calls().empty());

  // A different camera model invalidates everything from feature extraction on.
  ColmapOptions other = FakeOptions(fake);
  other.camera_model = "OPENCV";
  ColmapRunner(dir / "ws", dir / "images", other).Run();
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"feature_extractor", "exhaustive_matcher", "mapper",
                                                    "image_undistorter"}));
}

TEST(ColmapRunner, TooFewRegisteredImagesFail) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 5, 2);
  ColmapOptions o = FakeOptions(fake);
  o.min_registered_images = 3;
  try {
    ColmapRunner(dir / "ws", dir / "images", o).Run();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("registered only 2 of the 5 images"), std::string::npos) << e.what();
  }
}

TEST(ColmapRunner, MissingExecutableIsNamed) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 3, 3);
  ColmapOptions o;
  o.colmap_path = (dir / "no-such-colmap").string();
  try {
    ColmapRunner(dir / "ws", dir / "images", o).ExtractFeatures();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'feature_extractor'"), std::string::npos) << what;
    EXPECT_NE(what.find("no-such-colmap"), std::string::npos) << what;
  }
}

TEST(ColmapRunner, OptionsAreChecked) {
  ColmapOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why));
  o.num_threads = 0;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("num_threads"), std::string::npos);
  o = ColmapOptions{};
  o.camera_model = "PINHOLE; rm -rf /";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("camera_model"), std::string::npos);
}

}  // namespace
}  // namespace semrec
