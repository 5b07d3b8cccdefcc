#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <typeinfo>

#include "engine/core/errors.h"

namespace semrec::fuzz {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir;
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    dir = fs::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") /
          ("semrec-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

}  // namespace

const fs::path& ScratchDir() {
  static const Scratch scratch;
  return scratch.dir;
}

fs::path WriteInput(const std::string& name, std::string_view bytes) {
  const fs::path path = ScratchDir() / name;
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

fs::path WriteInput(const std::string& name, const std::uint8_t* data, size_t size) {
  return WriteInput(name, std::string_view(reinterpret_cast<const char*>(data), size));
}

std::vector<std::string_view> SplitInput(const std::uint8_t* data, size_t size, size_t count) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < count) {
    const size_t at = rest.find(kFileSeparator);
    if (at == std::string_view::npos) break;
    parts.push_back(rest.substr(0, at));
    rest.remove_prefix(at + kFileSeparator.size());
  }
  parts.push_back(rest);
  parts.resize(count);
  return parts;
}

void ExpectTypedErrors(const std::function<void()>& read) {
  try {
    read();
  } catch (const semrec::Error&) {
    // The documented failure: a typed error naming the file.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: untyped exception %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  }
}

}  // namespace semrec::fuzz
