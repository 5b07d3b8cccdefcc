// Bad inputs and hostile environments that the per-reader tests cannot reach
// (docs/reliability.md, "Bad inputs tried"): a full disk, an output or input
// path under a regular file (ENOTDIR; tests run as root, which ignores chmod,
// so "unreadable directory" is made this way), missing inputs, and
// nonsensical option values. semrec must exit 1 with one "semrec: error:"
// line naming the path, and leave no half-written output behind.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/volume/volume_io.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;  // exit code, or -signal
  std::string output;
};

// Runs semrec with RLIMIT_FSIZE = `max_file_bytes` and SIGXFSZ ignored: a
// write past the limit fails with EFBIG, as on a full disk. Output comes
// through a pipe (pipes are not subject to the limit).
Result RunWithFileSizeLimit(const std::vector<std::string>& args, rlim_t max_file_bytes) {
  std::vector<std::string> all = {testing::SemrecBinary().string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{max_file_bytes, max_file_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  Result r;
  std::array<char, 4096> buf{};
  for (ssize_t n; (n = ::read(fds[0], buf.data(), buf.size())) > 0;)
    r.output.append(buf.data(), static_cast<size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  return r;
}

// No temporary left behind, no file cut at the limit, and every volume and
// JSON file that exists loads.
void ExpectNoHalfWrittenFiles(const fs::path& root, std::uintmax_t limit) {
  if (!fs::exists(root)) return;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const fs::path& p = e.path();
    EXPECT_FALSE(IsTemporaryOutputName(p)) << "temporary left behind: " << p;
    EXPECT_LT(fs::file_size(p), limit) << "file cut at the size limit: " << p;
    if (p.extension() == ".vdb") {
      EXPECT_NO_THROW(LoadVolume(p)) << p;
    }
    if (p.extension() == ".json") {
      EXPECT_TRUE(nlohmann::json::accept(ReadFileToString(p))) << p;
    }
  }
}

std::vector<std::string> SynthArgs(const fs::path& out) {
  return {"synth", "--out", out.string(), "--blocks-x", "1", "--blocks-y", "1",
          "--street-views", "2", "--orbit-views", "2", "--aerial-views", "1",
          "--width", "64", "--height", "48", "--voxel-size", "0.5"};
}

void ExpectOneErrorLineNaming(const Result& r, const std::string& what) {
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("semrec: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
}

// Input errors may also be caught by CLI11's own checks (an existing-file
// validator: exit code 105 and its message); either way one short message
// names the path and the exit status is not a signal.
void ExpectShortFailureNaming(const Result& r, const std::string& what) {
  EXPECT_GT(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  EXPECT_LT(r.output.size(), 2000u) << r.output;
}

TEST(BadInput, FullDiskDuringSynthFailsAndLeavesOnlyCompleteFiles) {
  testing::ScratchDir dir;
  int failures = 0;
  for (const rlim_t limit : {rlim_t{2048}, rlim_t{20000}, rlim_t{200000}}) {
    const fs::path out = dir / ("town_" + std::to_string(limit));
    const Result r = RunWithFileSizeLimit(SynthArgs(out), limit);
    if (r.status != 0) {
      ++failures;
      ExpectOneErrorLineNaming(r, out.string());
    }
    ExpectNoHalfWrittenFiles(out, limit);
  }
  EXPECT_GE(failures, 1);  // 2 KiB is too little for the images, surely
}

TEST(BadInput, FullDiskDuringReconstructFailsAndLeavesOnlyCompleteFiles) {
  testing::ScratchDir dir;
  std::string log;
  ASSERT_EQ(testing::RunCommand(testing::SemrecBinary().string() + " synth --out " +
                                    (dir / "town").string() +
                                    " --blocks-x 1 --blocks-y 1 --street-views 2 --orbit-views 2"
                                    " --aerial-views 1 --width 64 --height 48 --voxel-size 0.5",
                                &log),
            0)
      << log;
  int failures = 0;
  // A small limit stops the checkpoint; without checkpoints, larger ones stop
  // labels.vdb (OpenVDB once published it cut) and then the meshes.
  for (const auto& [limit, checkpoint] :
       {std::pair<rlim_t, const char*>{1500, "20"}, {3000, "0"}, {30000, "0"}, {150000, "0"}}) {
    const fs::path out = dir / ("rec_" + std::to_string(limit));
    const Result r = RunWithFileSizeLimit(
        {"reconstruct", (dir / "town").string(), "--out", out.string(), "--voxel-size", "1.0",
         "--iterations", "40", "--checkpoint-interval", checkpoint},
        limit);
    if (r.status != 0) {
      ++failures;
      ExpectOneErrorLineNaming(r, out.string());
    }
    ExpectNoHalfWrittenFiles(out, limit);
  }
  EXPECT_GE(failures, 1);
}

TEST(BadInput, OutputUnderARegularFileFailsNamingThePath) {
  // Root ignores permission bits, so an unwritable place is a path whose
  // parent is a regular file (ENOTDIR), which stops root too.
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "file", "not a folder");
  const fs::path out = dir / "file" / "town";
  const Result r = RunWithFileSizeLimit(SynthArgs(out), RLIM_INFINITY);
  ExpectOneErrorLineNaming(r, (dir / "file").string());
  EXPECT_TRUE(fs::is_regular_file(dir / "file"));
}

TEST(BadInput, InputUnderARegularFileFailsNamingThePath) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "file", "not a folder");
  const fs::path in = dir / "file" / "sparse";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", in.string()},
        {"reconstruct", in.string(), "--out", (dir / "rec").string()},
        {"eval", "--gt", in.string(), "--result", (dir / "file" / "labels.vdb").string()},
        {"mesh", (dir / "file" / "labels.vdb").string(), "--out", (dir / "m").string()}}) {
    const Result r = RunWithFileSizeLimit(args, RLIM_INFINITY);
    ExpectShortFailureNaming(r, (dir / "file").string());
  }
  EXPECT_FALSE(fs::exists(dir / "rec" / "labels.vdb"));
}

TEST(BadInput, MissingInputsFailNamingThePath) {
  testing::ScratchDir dir;
  const fs::path missing = dir / "no_such_thing";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", missing.string()},
        {"reconstruct", missing.string(), "--out", (dir / "rec").string()},
        {"mesh", missing.string() + ".vdb", "--out", (dir / "m").string()},
        {"train-prior", "--mesh", missing.string() + ".ply", "--out", (dir / "p.json").string()},
        {"show-prior", missing.string() + ".json"},
        {"synth", "--cityjson", missing.string() + ".json", "--out", (dir / "s").string()}}) {
    const Result r = RunWithFileSizeLimit(args, RLIM_INFINITY);
    ExpectShortFailureNaming(r, missing.string());
  }
  EXPECT_FALSE(fs::exists(dir / "rec" / "labels.vdb"));
  EXPECT_FALSE(fs::exists(dir / "p.json"));
}

// Regression (found next to the json_config fuzzer, whose length limit stops
// short of it): nesting 200 000 levels deep overflowed the stack of the
// config reader's recursive walk (SIGSEGV); now a CLI error.
// A number too large for a double (nlohmann's out_of_range, not parse_error)
// in a config is a one-line error naming the problem.
TEST(BadInput, ConfigNumberTooLargeIsAnError) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "huge.json", "{\"threads\": 1E99999}");
  const Result r = RunWithFileSizeLimit({"--config", (dir / "huge.json").string(), "info", "x"},
                                        RLIM_INFINITY);
  EXPECT_GT(r.status, 0) << r.output;  // an exit code, not a signal
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;
}

TEST(BadInput, DeeplyNestedConfigIsAnErrorNotACrash) {
  testing::ScratchDir dir;
  const int n = 200000;
  std::string objects;
  for (int i = 0; i < n; ++i) objects += "{\"a\":";
  objects += "1" + std::string(n, '}');
  testing::WriteBytes(dir / "objects.json", objects);
  testing::WriteBytes(dir / "arrays.json",
                      "{\"threads\":" + std::string(n, '[') + std::string(n, ']') + "}");
  for (const char* file : {"objects.json", "arrays.json"}) {
    const Result r =
        RunWithFileSizeLimit({"--config", (dir / file).string(), "info", "x"}, RLIM_INFINITY);
    EXPECT_GT(r.status, 0) << file << ": " << r.output;  // an exit code, not a signal
    EXPECT_NE(r.output.find("nested deeper"), std::string::npos) << r.output;
  }
}

TEST(BadInput, NonsensicalOptionValuesAreRefusedBeforeAnyWork) {
  testing::ScratchDir dir;
  const std::string out = (dir / "rec").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"reconstruct", "x", "--out", out, "--voxel-size", "nan"},
        {"reconstruct", "x", "--out", out, "--voxel-size", "-1"},
        {"reconstruct", "x", "--out", out, "--voxel-size", "inf"},
        {"reconstruct", "x", "--out", out, "--dataterm", "magic"},
        {"reconstruct", "x", "--out", out, "--iterations", "-5"},
        {"reconstruct", "x", "--out", out, "--max-voxels", "999999999999999"},
        {"synth", "--out", out, "--width", "0"},
        {"synth", "--out", out, "--width", "1000000", "--height", "1000000"},
        {"--threads", "-2", "info", "x"}}) {
    const Result r = RunWithFileSizeLimit(args, RLIM_INFINITY);
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_LT(r.output.size(), 2000u) << "one message, not a dump: " << r.output;
    EXPECT_FALSE(fs::exists(dir / "rec" / "labels.vdb"));
  }
}

}  // namespace
}  // namespace semrec
