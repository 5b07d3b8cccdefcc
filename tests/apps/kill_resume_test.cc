// Kill `semrec reconstruct` with SIGKILL at seeded random moments, resume it,
// and require the labels of an uninterrupted run; after every kill, each
// output that exists must be complete (readers reject partial files loudly,
// so loading them is the check).
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include <fcntl.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/volume/volume_io.h"
#include "tests/support/test_support.h"

extern char** environ;

namespace semrec {
namespace {

namespace fs = std::filesystem;

// Starts the semrec binary with `args`; returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {testing::SemrecBinary().string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::vector<std::string> ReconstructArgs(const fs::path& dataset, const fs::path& out) {
  return {"--threads", "2", "reconstruct", dataset.string(), "--out", out.string(),
          "--voxel-size", "1.0", "--iterations", "200", "--checkpoint-interval", "40",
          "--no-meshes", "--no-slices"};
}

TEST(KillResume, ResumedRunsEndWithTheLabelsOfAnUninterruptedRun) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(testing::RunCommand(
                testing::SemrecBinary().string() + " synth --out " + (dir / "town").string() +
                    " --blocks-x 1 --blocks-y 1 --street-views 4 --orbit-views 4 --aerial-views 1"
                    " --width 96 --height 72 --voxel-size 0.5",
                &out),
            0)
      << out;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(Wait(Spawn(ReconstructArgs(dir / "town", dir / "ref"), dir / "ref.log")), 0)
      << ReadFileToString(dir / "ref.log");
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<std::int32_t> expected = LoadVolume(dir / "ref" / "labels.vdb").ToDenseLabels();

  std::mt19937 rng(20261213);
  int killed_with_checkpoint = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const fs::path run = dir / ("run" + std::to_string(trial));
    bool resume = false;
    // Up to three kills per trial, then let it finish.
    for (int kill = 0; kill < 3; ++kill) {
      std::vector<std::string> args = ReconstructArgs(dir / "town", run);
      if (resume) args.push_back("--resume");
      const pid_t pid = Spawn(args, dir / "kill.log");
      const double delay = std::uniform_real_distribution<double>(0.1, 0.9)(rng) * full_s;
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      ::kill(pid, SIGKILL);
      const int status = Wait(pid);
      resume = true;
      if (status == 0) break;  // it finished before the kill
      if (fs::exists(run / "checkpoint.solver")) ++killed_with_checkpoint;
      // Whatever exists must be complete.
      if (fs::exists(run / "labels.vdb")) {
        EXPECT_NO_THROW(LoadVolume(run / "labels.vdb"));
      }
      for (const char* json : {"options.json", "summary.json"}) {
        if (!fs::exists(run / json)) continue;
        EXPECT_TRUE(nlohmann::json::accept(ReadFileToString(run / json))) << json;
      }
    }
    std::vector<std::string> args = ReconstructArgs(dir / "town", run);
    args.push_back("--resume");
    ASSERT_EQ(Wait(Spawn(args, dir / "last.log")), 0) << ReadFileToString(dir / "last.log");
    EXPECT_EQ(LoadVolume(run / "labels.vdb").ToDenseLabels(), expected) << "trial " << trial;
  }
  // The seeded moments must include kills during the solve, after a checkpoint.
  EXPECT_GT(killed_with_checkpoint, 0);
}

// The data term is not checkpointed: a run killed inside it computes it
// again on --resume. Kills at seeded moments inside the data term (the log
// shows the grid line, printed as the data term starts, but not the data
// term's end) must still end with the labels of an uninterrupted run and
// leave no partial output. Larger views than above make the data term long
// enough (about a second) to aim at.
TEST(KillResume, KillsDuringTheDataTermResumeToTheSameLabels) {
  testing::ScratchDir dir;
  std::string out;
  ASSERT_EQ(testing::RunCommand(
                testing::SemrecBinary().string() + " synth --out " + (dir / "town").string() +
                    " --blocks-x 1 --blocks-y 1 --street-views 12 --orbit-views 12 --aerial-views 2"
                    " --width 320 --height 240 --voxel-size 0.5",
                &out),
            0)
      << out;
  auto args_for = [&](const fs::path& run) {
    return std::vector<std::string>{"--threads", "2", "reconstruct", (dir / "town").string(),
                                    "--out", run.string(), "--voxel-size", "1.0", "--iterations",
                                    "40", "--checkpoint-interval", "10", "--no-meshes",
                                    "--no-slices"};
  };
  ASSERT_EQ(Wait(Spawn(args_for(dir / "ref"), dir / "ref.log")), 0) << ReadFileToString(dir / "ref.log");
  const std::vector<std::int32_t> expected = LoadVolume(dir / "ref" / "labels.vdb").ToDenseLabels();
  const double dataterm_s =
      nlohmann::json::parse(ReadFileToString(dir / "ref" / "summary.json"))["timings_s"]["data term"]
          .get<double>();
  ASSERT_GT(dataterm_s, 0.0);

  std::mt19937 rng(20261217);
  int inside = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const fs::path run = dir / ("run" + std::to_string(trial));
    const fs::path log = dir / ("kill" + std::to_string(trial) + ".log");
    const pid_t pid = Spawn(args_for(run), log);
    // Wait for the grid line (stderr is unbuffered), then kill a seeded
    // fraction of the data term's duration later.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (ReadFileToString(log).find("] grid ") == std::string::npos &&
           std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const double delay = std::uniform_real_distribution<double>(0.05, 0.6)(rng) * dataterm_s;
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, SIGKILL);
    const int status = Wait(pid);
    const std::string text = ReadFileToString(log);
    // The data term logs "data term: 26/26 done in 1.13 s" when it ends.
    const size_t at = text.rfind("data term: ");
    const bool ended = at != std::string::npos &&
                       text.find(" done in ", at) < text.find('\n', at);
    if (status == -SIGKILL && !ended) {
      ++inside;
      // Killed before the solve: no checkpoint, no labels, and the options
      // file complete.
      EXPECT_FALSE(fs::exists(run / "checkpoint.solver")) << "trial " << trial;
      EXPECT_FALSE(fs::exists(run / "labels.vdb")) << "trial " << trial;
    }
    if (fs::exists(run / "options.json")) {
      EXPECT_TRUE(nlohmann::json::accept(ReadFileToString(run / "options.json"))) << "trial " << trial;
    }
    std::vector<std::string> args = args_for(run);
    args.push_back("--resume");
    ASSERT_EQ(Wait(Spawn(args, dir / "last.log")), 0) << ReadFileToString(dir / "last.log");
    EXPECT_EQ(LoadVolume(run / "labels.vdb").ToDenseLabels(), expected) << "trial " << trial;
  }
  // The seeded moments must land inside the data term (most of them do).
  EXPECT_GE(inside, 2);
}

}  // namespace
}  // namespace semrec
