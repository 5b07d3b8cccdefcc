#include "engine/core/json_depth.h"

#include <string>

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "engine/core/label_set.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

TEST(JsonDepth, CountsBracketsOutsideStringsOnly) {
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(CheckJsonDepth(ok, "x.json"));
  EXPECT_THROW(CheckJsonDepth("[" + ok + "]", "x.json"), FormatError);
  // Brackets in strings (escaped quotes included) are text, not nesting.
  const std::string in_string = "{\"a\": \"\\\"" + std::string(1000, '[') + "\"}";
  EXPECT_NO_THROW(CheckJsonDepth(in_string, "x.json"));
  try {
    CheckJsonDepth(std::string(1000, '{'), "deep.json");
    ADD_FAILURE();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("deep.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("256"), std::string::npos) << e.what();
  }
}

// A label set nested 200 000 levels deep: refused before any walker (or an
// error message's recursive json::dump()) can overflow the stack.
TEST(JsonDepth, DeeplyNestedLabelSetIsAFormatError) {
  testing::ScratchDir dir;
  const int n = 200000;
  testing::WriteBytes(dir / "labels.json", R"({"labels":[{"name":"free","color":)" +
                                               std::string(n, '[') + std::string(n, ']') + "}]}");
  EXPECT_THROW(LabelSet::Load(dir / "labels.json"), FormatError);
}

}  // namespace
}  // namespace semrec
