// The match list of COLMAP's `matches_importer` (--match_type raw or
// inliers): per image pair a line with the two image names, one line per
// match with the two keypoint indices (0-based, as in the database), and a
// blank line after the pair. semrec writes it for its own matcher
// (exact_matcher.h) and reads it back in tests and checks.
//
//   image1.jpg image2.jpg
//   0 13
//   5 2
//
//   image1.jpg image3.jpg
//   ...
//
// COLMAP reads the names with `>>`, so a name may not hold white space.
//
//   WriteMatchList("ws/colmap/matches.txt", entries);   // atomic
//   std::vector<MatchListEntry> back = ReadMatchList("ws/colmap/matches.txt");
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mvs/sfm/exact_matcher.h"

namespace semrec {

struct MatchListEntry {
  std::string name1, name2;
  FeatureMatches matches;
};

// True when COLMAP can read `name` from a match list (non-empty, no white space).
bool IsMatchListName(const std::string& name);

// ValueError naming the entry when a name fails IsMatchListName or an index
// is negative; IoError when the file cannot be written. Atomic.
void WriteMatchList(const std::filesystem::path& path, const std::vector<MatchListEntry>& entries);

// FormatError naming the file and line for a pair line without exactly two
// names or a match line without exactly two non-negative integers; IoError
// when the file cannot be read.
std::vector<MatchListEntry> ReadMatchList(const std::filesystem::path& path);

}  // namespace semrec
