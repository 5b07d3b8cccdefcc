#include "tests/support/test_support.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace semrec::testing {

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "scratch";
  for (char& c : name)
    if (c == '/') c = '_';
  path_ = std::filesystem::temp_directory_path() /
          ("semrec-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
           name);
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

InFolder::InFolder(const std::filesystem::path& path) : previous_(std::filesystem::current_path()) {
  std::filesystem::current_path(path);
}

InFolder::~InFolder() {
  std::error_code ec;
  std::filesystem::current_path(previous_, ec);
}

std::filesystem::path SharedDataDir() {
  const char* env = std::getenv("SEMREC_SHARED_DATA");
  std::filesystem::path dir = env ? env : "";
  if (dir.empty() || !std::filesystem::is_directory(dir)) return {};
  return dir;
}

std::filesystem::path SemrecBinary() {
  // Tests live in build/bin next to the semrec binary.
  std::array<char, 4096> buf{};
  ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  std::filesystem::path self(n > 0 ? std::string(buf.data(), static_cast<size_t>(n)) : "");
  return self.parent_path() / "semrec";
}

void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

int RunCommand(const std::string& command, std::string* output) {
  std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int RunSemrec(const std::string& args, std::string* output) {
  return RunCommand(SemrecBinary().string() + " " + args, output);
}

}  // namespace semrec::testing
