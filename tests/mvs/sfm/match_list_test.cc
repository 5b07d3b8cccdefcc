#include "mvs/sfm/match_list.h"

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

TEST(MatchList, RoundTripInColmapsLayout) {
  testing::ScratchDir dir;
  const std::vector<MatchListEntry> entries = {{"a.jpg", "b.jpg", {{0, 13}, {5, 2}}},
                                               {"a.jpg", "sub/c.jpg", {}},
                                               {"b.jpg", "sub/c.jpg", {{7, 7}}}};
  WriteMatchList(dir / "m.txt", entries);
  EXPECT_EQ(ReadFileToString(dir / "m.txt"), "a.jpg b.jpg\n0 13\n5 2\n\na.jpg sub/c.jpg\n\nb.jpg sub/c.jpg\n7 7\n\n");
  const auto back = ReadMatchList(dir / "m.txt");
  ASSERT_EQ(back.size(), entries.size());
  for (size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].name1, entries[k].name1);
    EXPECT_EQ(back[k].name2, entries[k].name2);
    EXPECT_EQ(back[k].matches, entries[k].matches);
  }
}

TEST(MatchList, NamesColmapCannotReadAndNegativeIndicesAreRefused) {
  testing::ScratchDir dir;
  EXPECT_THROW(WriteMatchList(dir / "m.txt", {{"my photo.jpg", "b.jpg", {}}}), ValueError);
  EXPECT_THROW(WriteMatchList(dir / "m.txt", {{"", "b.jpg", {}}}), ValueError);
  EXPECT_THROW(WriteMatchList(dir / "m.txt", {{"a.jpg", "b.jpg", {{-1, 2}}}}), ValueError);
  EXPECT_FALSE(fs::exists(dir / "m.txt"));  // nothing half-written
  EXPECT_FALSE(IsMatchListName("a\tb"));
  EXPECT_TRUE(IsMatchListName("dir/a.jpg"));
}

TEST(MatchList, MalformedLinesAreNamed) {
  testing::ScratchDir dir;
  auto expect_line = [&](const std::string& text, const std::string& part) {
    testing::WriteBytes(dir / "bad.txt", text);
    try {
      ReadMatchList(dir / "bad.txt");
      FAIL() << "expected FormatError for: " << text;
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.txt"), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  expect_line("a.jpg\n", "line 1: 1 words");
  expect_line("a.jpg b.jpg\n1 2 3\n", "line 2: 3 words");
  expect_line("a.jpg b.jpg\n1 x\n", "line 2: '1 x' is not two keypoint indices");
  expect_line("a.jpg b.jpg\n1 -2\n", "line 2");
  expect_line("a.jpg b.jpg\n1 99999999999\n", "line 2");
  EXPECT_THROW(ReadMatchList(dir / "missing.txt"), IoError);
}

}  // namespace
}  // namespace semrec
