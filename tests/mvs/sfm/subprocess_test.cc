#include "mvs/sfm/subprocess.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace semrec {
namespace {

TEST(Subprocess, StreamsMergedLinesAndReturnsTheExitStatus) {
  std::vector<std::string> lines;
  const ProcessResult r = RunProcess({"/bin/sh", "-c", "echo one; echo two >&2; printf 'three\\r\\nfour'; exit 3"},
                                     [&](const std::string& l) { lines.push_back(l); });
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two", "three", "four"}));
  EXPECT_EQ(r.LastLines(2), "three | four");
}

TEST(Subprocess, ArgumentsAreNotInterpretedByAShell) {
  std::vector<std::string> lines;
  const std::string tricky = "a b; echo injected $(echo x) 'q\"";
  const ProcessResult r = RunProcess({"printf", "%s\\n", tricky}, [&](const std::string& l) { lines.push_back(l); });
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], tricky);
}

TEST(Subprocess, MissingProgramIsReportedNotThrown) {
  const ProcessResult r = RunProcess({"/nonexistent/colmap-xyz", "mapper"}, nullptr);
  EXPECT_EQ(r.exit_code, 127);
  EXPECT_NE(r.start_error.find("/nonexistent/colmap-xyz"), std::string::npos) << r.start_error;
}

TEST(Subprocess, KeepsOnlyTheLastLines) {
  const ProcessResult r = RunProcess({"/bin/sh", "-c", "for i in 1 2 3 4 5 6; do echo $i; done"}, nullptr, 3);
  ASSERT_EQ(r.tail.size(), 3u);
  EXPECT_EQ(r.tail.front(), "4");
  EXPECT_EQ(r.tail.back(), "6");
}

}  // namespace
}  // namespace semrec
