// `semrec reconstruct PHOTOS --out WS` as a user runs it, with a stand-in
// COLMAP that fails: the error names the step and COLMAP's message, exit 1.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "engine/image/label_png_io.h"
#include "tests/mvs/sfm/fake_colmap.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

TEST(PhotoReconstructCli, FailingColmapStepIsReportedWithItsMessage) {
  testing::ScratchDir dir;
  for (int i = 0; i < 4; ++i) {
    LabelImage img(16, 16, static_cast<std::uint16_t>(40 * i));
    WriteLabelPng(dir / fmt::format("photos/p{}.png", i), img, LabelPngBits::k8);
  }
  const auto fake = testing::WriteFakeColmap(dir.path(), "feature_extractor", "ERROR: Invalid camera model FOO");
  std::string out;
  const int rc = testing::RunSemrec(fmt::format("reconstruct '{}' --out '{}' --colmap '{}' --dataterm tsdf",
                                                (dir / "photos").string(), (dir / "ws").string(),
                                                fake.script.string()),
                                    &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("semrec: error: COLMAP step 'feature_extractor' failed"), std::string::npos) << out;
  EXPECT_NE(out.find("ERROR: Invalid camera model FOO (full log"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "ws" / "workspace.json"));
  EXPECT_FALSE(fs::exists(dir / "ws" / "colmap" / "database.db"));  // the failed step's output is removed
}

TEST(PhotoReconstructCli, FolderWithoutPhotosFails) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "photos" / "a.png", "not an image");
  std::string out;
  const int rc = testing::RunSemrec(
      fmt::format("reconstruct '{}' --out '{}' --dataterm tsdf", (dir / "photos").string(), (dir / "ws").string()),
      &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("a.png"), std::string::npos) << out;
  EXPECT_NE(out.find("cannot be decoded"), std::string::npos) << out;
}

}  // namespace
}  // namespace semrec
