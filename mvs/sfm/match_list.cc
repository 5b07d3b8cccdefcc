#include "mvs/sfm/match_list.h"

#include <cctype>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"

namespace semrec {
namespace fs = std::filesystem;

bool IsMatchListName(const std::string& name) {
  if (name.empty()) return false;
  for (unsigned char c : name)
    if (std::isspace(c)) return false;
  return true;
}

void WriteMatchList(const fs::path& path, const std::vector<MatchListEntry>& entries) {
  std::string text;
  for (size_t e = 0; e < entries.size(); ++e) {
    const MatchListEntry& m = entries[e];
    for (const std::string* name : {&m.name1, &m.name2})
      if (!IsMatchListName(*name))
        throw ValueError(fmt::format("match list {}: pair {} has image name '{}', which COLMAP cannot read "
                                     "(empty or with white space)",
                                     path.string(), e, *name));
    text += m.name1 + " " + m.name2 + "\n";
    for (const auto& [i, j] : m.matches) {
      if (i < 0 || j < 0)
        throw ValueError(fmt::format("match list {}: pair {} ({} {}) has a negative keypoint index ({}, {})",
                                     path.string(), e, m.name1, m.name2, i, j));
      text += fmt::format("{} {}\n", i, j);
    }
    text += "\n";
  }
  WriteTextFileAtomically(path, text);
}

namespace {

// Splits on white space.
std::vector<std::string> Words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

bool ParseIndex(const std::string& word, int* out) {
  if (word.empty() || word.size() > 10) return false;
  long long v = 0;
  for (char c : word) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  if (v > std::numeric_limits<int>::max()) return false;
  *out = static_cast<int>(v);
  return true;
}

}  // namespace

std::vector<MatchListEntry> ReadMatchList(const fs::path& path) {
  std::istringstream in(ReadFileToString(path));
  std::vector<MatchListEntry> entries;
  bool in_pair = false;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::vector<std::string> words = Words(line);
    if (words.empty()) {
      in_pair = false;
      continue;
    }
    if (words.size() != 2)
      throw FormatError(path, fmt::format("line {}: {} words, need two ({})", line_no, words.size(),
                                          in_pair ? "keypoint indices" : "image names"));
    if (!in_pair) {
      entries.push_back(MatchListEntry{words[0], words[1], {}});
      in_pair = true;
      continue;
    }
    int i = 0, j = 0;
    if (!ParseIndex(words[0], &i) || !ParseIndex(words[1], &j))
      throw FormatError(path, fmt::format("line {}: '{}' is not two keypoint indices (integers >= 0)", line_no,
                                          line));
    entries.back().matches.emplace_back(i, j);
  }
  return entries;
}

}  // namespace semrec
