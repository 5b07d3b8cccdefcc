// Which COLMAP matcher suits a photo set. Exhaustive matching compares every
// pair (n²/2 pairs: fine for a few dozen photos taken from anywhere);
// sequential matching compares each image with its `overlap` successors
// (linear cost, right for video frames and walk-around sequences).
//
// The automatic rule: exhaustive when there are at most
// `exhaustive_max_images` images (50 by default) or when the names do not
// look sequential; sequential otherwise. Names look sequential when every
// name, minus its extension, ends in a number, all share the text before that
// number, and the numbers strictly increase in the (sorted) listing order:
// "0016E5_07959.png, 0016E5_07961.png, ..." or "frame_001.jpg, frame_002.jpg".
//
//   MatcherKind m = ChooseMatcher(ListImages("photos"), MatcherKind::kAuto, 50);
//   // kSequential for 101 video frames, kExhaustive for 11 photos
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace semrec {

enum class MatcherKind { kAuto, kSequential, kExhaustive };

// "auto", "sequential", "exhaustive"; ValueError naming the value otherwise.
MatcherKind ParseMatcherKind(std::string_view name);
std::string_view MatcherKindName(MatcherKind kind);

// True when the file names follow the rule above (false for fewer than 2).
bool NamesLookSequential(const std::vector<std::filesystem::path>& images);

// `requested` unless it is kAuto; then the rule above.
MatcherKind ChooseMatcher(const std::vector<std::filesystem::path>& images, MatcherKind requested,
                          int exhaustive_max_images);

}  // namespace semrec
