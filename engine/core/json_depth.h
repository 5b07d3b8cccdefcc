// A guard against JSON nested so deeply that walking it overflows the stack:
// nlohmann::json parses any depth, but dump() (used in error messages) and
// semrec's own walkers recurse, and a file of 200 000 '[' crashed them
// (SIGSEGV; found during the fuzzing work, docs/reliability.md). Readers call
// this before parsing.
//
//   const std::string text = ReadFileToString(path);
//   CheckJsonDepth(text, path);            // FormatError naming path and depth
//   nlohmann::json j = nlohmann::json::parse(text);
#pragma once

#include <filesystem>
#include <string_view>

namespace semrec {

// No semrec file nests deeper than a few levels; this leaves ample room.
inline constexpr int kMaxJsonDepth = 256;

// Throws FormatError naming `source` when arrays/objects in `text` nest deeper
// than kMaxJsonDepth (brackets inside strings do not count). Does not
// otherwise validate the JSON.
void CheckJsonDepth(std::string_view text, const std::filesystem::path& source);

}  // namespace semrec
