#include "mvs/sfm/matcher_choice.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

std::vector<std::filesystem::path> Names(const std::string& pattern, int first, int count, int step = 1) {
  std::vector<std::filesystem::path> out;
  for (int i = 0; i < count; ++i) out.emplace_back(fmt::format(fmt::runtime(pattern), first + i * step));
  return out;
}

TEST(MatcherChoice, VideoFramesAreSequential) {
  const auto frames = Names("0016E5_{:05d}.png", 7959, 101, 2);
  EXPECT_TRUE(NamesLookSequential(frames));
  EXPECT_EQ(ChooseMatcher(frames, MatcherKind::kAuto, 50), MatcherKind::kSequential);
}

TEST(MatcherChoice, SmallSetsAreExhaustiveWhateverTheirNames) {
  const auto photos = Names("{:04d}.jpg", 0, 11);
  EXPECT_TRUE(NamesLookSequential(photos));
  EXPECT_EQ(ChooseMatcher(photos, MatcherKind::kAuto, 50), MatcherKind::kExhaustive);
}

TEST(MatcherChoice, UnorderedNamesAreExhaustive) {
  std::vector<std::filesystem::path> mixed = Names("IMG_{}.jpg", 1, 60);
  mixed.emplace_back("castle.jpg");  // no number
  EXPECT_FALSE(NamesLookSequential(mixed));
  EXPECT_EQ(ChooseMatcher(mixed, MatcherKind::kAuto, 50), MatcherKind::kExhaustive);
  // Lexicographic listing of unpadded numbers: 1, 10, 11, ..., 2: not increasing.
  std::vector<std::filesystem::path> unpadded = {"f1.jpg", "f10.jpg", "f2.jpg"};
  EXPECT_FALSE(NamesLookSequential(unpadded));
  // Two prefixes.
  EXPECT_FALSE(NamesLookSequential({"a_001.jpg", "b_002.jpg"}));
}

TEST(MatcherChoice, ExplicitChoiceWins) {
  const auto frames = Names("f{:03d}.jpg", 0, 200);
  EXPECT_EQ(ChooseMatcher(frames, MatcherKind::kExhaustive, 50), MatcherKind::kExhaustive);
  EXPECT_EQ(ChooseMatcher(Names("f{:03d}.jpg", 0, 5), MatcherKind::kSequential, 50), MatcherKind::kSequential);
}

TEST(MatcherChoice, ParsesNamesAndRejectsOthers) {
  for (MatcherKind k : {MatcherKind::kAuto, MatcherKind::kSequential, MatcherKind::kExhaustive})
    EXPECT_EQ(ParseMatcherKind(MatcherKindName(k)), k);
  try {
    ParseMatcherKind("vocab_tree");
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("vocab_tree"), std::string::npos);
  }
}

}  // namespace
}  // namespace semrec
