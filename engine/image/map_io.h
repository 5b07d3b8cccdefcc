// Typed per-view maps with validation, in whichever format the file name says
// (.exr, .pfm, COLMAP .bin). Readers return fixed channel names and reject
// values a stage must never see; writers apply the same rules, so whatever
// semrec writes it can read back.
//
//   FloatImage depth = ReadDepthMap("dense/stereo/depth_maps/0001.jpg.geometric.bin");
//   if (depth.at(x, y) == 0.0f) { /* no depth at this pixel */ }
//   FloatImage scores = ReadScoreMap("scores/0001.exr", {"sky", "building", "road"});
//   WriteDepthMap("out/0001.depth.exr", depth, {.pixel_type = ExrPixelType::kHalf});
//
// | map        | channels             | formats         | values                            |
// |------------|----------------------|-----------------|-----------------------------------|
// | depth      | "Z"                  | .exr .pfm .bin  | finite, >= 0; 0 = missing         |
// | confidence | "confidence"         | .exr .pfm .bin  | finite, >= 0                      |
// | normals    | "nx" "ny" "nz"       | .exr .pfm .bin  | finite; unit length or 0 = missing|
// | scores     | one per class name   | .exr            | finite                            |
//
// An EXR depth (confidence) map may also hold its one channel under another
// name (tools write "Y", "R" or "depth"): a single channel is accepted.
// Violations raise ValueError naming the file, the pixel (x, y) and the value.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/image/exr_io.h"
#include "engine/image/image.h"

namespace semrec {

// Normals whose length is not within this of 1 (and not 0) are rejected.
inline constexpr float kNormalLengthTolerance = 0.01f;

// Readers. IoError: cannot read; FormatError: malformed file or an extension
// other than those listed; ValueError: wrong channel count, missing channel,
// or a value outside the map's rule.
FloatImage ReadDepthMap(const std::filesystem::path& path);
FloatImage ReadConfidenceMap(const std::filesystem::path& path);
FloatImage ReadNormalMap(const std::filesystem::path& path);
// Returns exactly `expected_channels`, in that order (other channels of the
// file are dropped). A missing channel raises ValueError naming it and the
// file.
FloatImage ReadScoreMap(const std::filesystem::path& path,
                        const std::vector<std::string>& expected_channels);

// The readers' rules for maps that come from memory rather than a file (a
// network or a stereo run in the same process): the map's channel count
// (one for depth and confidence, at least one for scores), as many values as
// the size and channels need, channel names non-empty and distinct, and the
// values of the map's rule (table above). ValueError naming `source`.
void CheckDepthMap(const FloatImage& depth, const std::string& source);
void CheckConfidenceMap(const FloatImage& confidence, const std::string& source);
void CheckScoreMap(const FloatImage& scores, const std::string& source);

// Writers, atomic. The image must have the map's channel count (names are
// replaced by the map's own); `exr` applies to .exr files only. ValueError for
// a wrong channel count, an unknown extension or a value outside the rule.
void WriteDepthMap(const std::filesystem::path& path, const FloatImage& depth,
                   const ExrOptions& exr = {});
void WriteConfidenceMap(const std::filesystem::path& path, const FloatImage& confidence,
                        const ExrOptions& exr = {});
void WriteNormalMap(const std::filesystem::path& path, const FloatImage& normals,
                    const ExrOptions& exr = {});
// EXR only; channel names are the class names, kept in order.
void WriteScoreMap(const std::filesystem::path& path, const FloatImage& scores,
                   const ExrOptions& exr = {});

}  // namespace semrec
