// The global behaviour of the semrec binary: version, help, exit codes, and
// options round-tripped through --write-config / --config.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/version.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

std::string Semrec() { return testing::SemrecBinary().string(); }

TEST(Cli, VersionAndHelp) {
  std::string out;
  ASSERT_EQ(testing::RunCommand(Semrec() + " --version", &out), 0);
  EXPECT_NE(out.find(SEMREC_VERSION), std::string::npos) << out;
  ASSERT_EQ(testing::RunCommand(Semrec() + " --help", &out), 0);
  for (const char* word : {"info", "convert", "mesh", "--threads", "--config"})
    EXPECT_NE(out.find(word), std::string::npos) << word << " missing from\n" << out;
  ASSERT_EQ(testing::RunCommand(Semrec() + " info --help", &out), 0);
  EXPECT_NE(out.find("dataset"), std::string::npos) << out;
  EXPECT_NE(out.find("--json"), std::string::npos) << out;
}

TEST(Cli, BadCommandLinesFailWithAReason) {
  std::string out;
  EXPECT_NE(testing::RunCommand(Semrec() + " no-such-command", &out), 0);
  EXPECT_NE(testing::RunCommand(Semrec() + " --threads -3 info x", &out), 0);
  EXPECT_NE(out.find("threads"), std::string::npos) << out;
  EXPECT_NE(testing::RunCommand(Semrec() + " --log-level loud info x", &out), 0);
  EXPECT_NE(out.find("loud"), std::string::npos) << out;
}

TEST(Cli, ReconstructOptionsAreCheckedBeforeAnythingIsWritten) {
  testing::ScratchDir dir;
  std::string out;
  const std::string target = (dir / "out").string();
  EXPECT_NE(testing::RunCommand(Semrec() + " reconstruct " + (dir / "no_such_dataset").string() +
                                    " --out " + target + " --evidence-budget 0",
                                &out),
            0);
  EXPECT_NE(out.find("evidence_budget_mib = 0 must be > 0"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(target));
}

TEST(Cli, WriteConfigThenConfigGivesTheSameOptions) {
  testing::ScratchDir dir;
  const std::string missing = (dir / "no_such_dataset").string();
  const std::string config = (dir / "opts.json").string();
  std::string out;
  // The command fails (no dataset there), but the options are written first.
  EXPECT_NE(testing::RunCommand(Semrec() + " --threads 1 --write-config " + config + " info " +
                                    missing,
                                &out),
            0);
  auto json = nlohmann::json::parse(ReadFileToString(config));
  EXPECT_EQ(json["threads"], 1);
  EXPECT_EQ(json["info"]["dataset"], missing);
  // Reading the options back reaches the same dataset: the error names it.
  EXPECT_NE(testing::RunCommand(Semrec() + " --config " + config + " info", &out), 0);
  EXPECT_NE(out.find("no_such_dataset"), std::string::npos) << out;
  EXPECT_EQ(out.find('\n'), out.size() - 1) << "expected a one-line reason:\n" << out;
}

TEST(Cli, MisspeltConfigKeyIsAnError) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "c.json", R"({"threads": 1, "thraeds": 2})");
  std::string out;
  EXPECT_NE(testing::RunCommand(Semrec() + " --config " + (dir / "c.json").string() + " info x",
                                &out),
            0);
  EXPECT_NE(out.find("thraeds"), std::string::npos) << out;
  testing::WriteBytes(dir / "d.json", "{broken");
  EXPECT_NE(testing::RunCommand(Semrec() + " --config " + (dir / "d.json").string() + " info x",
                                &out),
            0);
  EXPECT_NE(out.find("JSON"), std::string::npos) << out;
}

}  // namespace
}  // namespace semrec
