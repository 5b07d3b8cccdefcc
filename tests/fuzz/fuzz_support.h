// Shared pieces of the libFuzzer harnesses (tests/fuzz/*_fuzz.cc): readers
// take paths, so the input bytes go to a per-process temporary file first;
// multi-file inputs (COLMAP models) are split at a separator line.
//
//   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
//     const auto path = semrec::fuzz::WriteInput("in.pfm", data, size);
//     semrec::fuzz::ExpectTypedErrors([&] { semrec::ReadPfm(path); });
//     return 0;
//   }
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace semrec::fuzz {

// Separates the files of a multi-file input (e.g. cameras/images/points3D).
inline constexpr std::string_view kFileSeparator = "\n@@semrec-fuzz-next-file@@\n";

// A folder private to this process (created on first use, removed at exit).
const std::filesystem::path& ScratchDir();

// Writes the bytes to ScratchDir()/name (replacing it) and returns the path.
std::filesystem::path WriteInput(const std::string& name, const std::uint8_t* data, size_t size);
std::filesystem::path WriteInput(const std::string& name, std::string_view bytes);

// Splits at kFileSeparator into exactly `count` parts (missing ones empty, the
// remainder stays in the last part).
std::vector<std::string_view> SplitInput(const std::uint8_t* data, size_t size, size_t count);

// Runs `read`. semrec::Error (the documented failure) is swallowed; any other
// exception is a finding: it is printed and the process aborts so that
// libFuzzer records the input.
void ExpectTypedErrors(const std::function<void()>& read);

}  // namespace semrec::fuzz
