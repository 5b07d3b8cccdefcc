#include "mvs/sfm/match_list.h"

#include <cctype>
#include <charconv>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/parse_util.h"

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

std::vector<MatchListEntry> ReadMatchList(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  std::vector<MatchListEntry> entries;
  bool in_pair = false;
  const std::vector<std::string_view> lines = detail::SplitLines(text);
  for (size_t k = 0; k < lines.size(); ++k) {
    const detail::TextLine line(path, k + 1, lines[k]);
    if (line.tokens.empty()) {
      in_pair = false;
      continue;
    }
    if (line.tokens.size() != 2)
      line.Fail(fmt::format("{} words, need two ({})", line.tokens.size(),
                            in_pair ? "keypoint indices" : "image names"));
    if (!in_pair) {
      entries.push_back(MatchListEntry{std::string(line.tokens[0]), std::string(line.tokens[1]), {}});
      in_pair = true;
      continue;
    }
    auto index = [&](std::string_view token) {
      int v = 0;
      const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || end != token.data() + token.size() || v < 0)
        line.Fail(fmt::format("'{}' is not two keypoint indices (integers >= 0)", line.text));
      return v;
    };
    const int i = index(line.tokens[0]);
    entries.back().matches.emplace_back(i, index(line.tokens[1]));
  }
  return entries;
}

}  // namespace semrec
