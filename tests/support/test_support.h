// Helpers for semrec's tests: a scratch directory per test and the optional
// real data in ../shared/data.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace semrec::testing {

// A fresh empty directory, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The current folder set to `path` while the object lives, and set back when
// it dies, also when an assertion or an exception leaves the scope early (a
// test left in a removed scratch folder would break the tests after it).
class InFolder {
 public:
  explicit InFolder(const std::filesystem::path& path);
  ~InFolder();
  InFolder(const InFolder&) = delete;
  InFolder& operator=(const InFolder&) = delete;

 private:
  std::filesystem::path previous_;
};

// ../shared/data, or empty when it is absent (tests then skip).
std::filesystem::path SharedDataDir();

// The semrec binary built next to the tests.
std::filesystem::path SemrecBinary();

// Writes bytes to a file (for hand-made bad inputs).
void WriteBytes(const std::filesystem::path& path, const std::string& bytes);

// Runs a shell command, returns its exit status; stdout+stderr into *output.
int RunCommand(const std::string& command, std::string* output);

// Runs the semrec binary with `args` (a shell-quoted argument string).
int RunSemrec(const std::string& args, std::string* output);

}  // namespace semrec::testing

// Skips the current test with a clear message when ../shared/data (or the
// given sub-path of it) is absent.
#define SEMREC_REQUIRE_SHARED_DATA(subpath)                                           \
  do {                                                                                \
    if (::semrec::testing::SharedDataDir().empty() ||                                 \
        !std::filesystem::exists(::semrec::testing::SharedDataDir() / (subpath))) {   \
      GTEST_SKIP() << "shared data '" << (subpath)                                    \
                   << "' is absent (set SEMREC_SHARED_DATA or place ../shared/data)"; \
    }                                                                                 \
  } while (false)
