#include "mvs/sfm/image_folder.h"

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

TEST(ImageFolder, ListsImagesSortedAndSkipsOtherFiles) {
  testing::ScratchDir dir;
  for (const char* name : {"b.JPG", "a.png", "notes.txt", "c.tiff"}) {
    testing::WriteBytes(dir.path() / name, "x");
  }
  std::filesystem::create_directory(dir.path() / "sub.jpg");  // a folder, not an image
  const auto images = ListImages(dir.path());
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0].filename(), "a.png");
  EXPECT_EQ(images[1].filename(), "b.JPG");
  EXPECT_EQ(images[2].filename(), "c.tiff");
}

TEST(ImageFolder, EmptyOrMissingFolderNamesThePath) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir.path() / "readme.md", "no photos here");
  try {
    ListImages(dir.path());
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no image"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ListImages(dir.path() / "missing"), IoError);
  EXPECT_THROW(ListImages(dir.path() / "readme.md"), IoError);
}

}  // namespace
}  // namespace semrec
