// Checks shared by the image readers and writers of engine/image (internal
// to this folder): image shapes before writing, header sizes before
// allocating, and per-pixel value rules of the typed maps.
//
//   CheckWritableImage(path, image);                 // ValueError naming path
//   CheckHeaderSize(path, width, height, channels);  // FormatError naming path
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/image/image.h"

namespace semrec::image_detail {

// Largest accepted image: 2^20 pixels a side and 2^30 values in all (4 GiB of
// floats), so that a corrupt header cannot request absurd allocations.
constexpr std::uint64_t kMaxSidePx = std::uint64_t{1} << 20;
constexpr std::uint64_t kMaxValues = std::uint64_t{1} << 30;

// ValueError unless width, height, channels > 0, data.size() matches, and the
// channel names are non-empty and distinct.
void CheckImageShape(const std::filesystem::path& path, const FloatImage& image);

// CheckImageShape, with "cannot write" for an empty image.
void CheckWritableImage(const std::filesystem::path& path, const FloatImage& image);

// ValueError unless the label image is non-empty and data.size() matches.
void CheckWritableLabels(const std::filesystem::path& path, const LabelImage& labels);

// FormatError unless 0 < width, height <= kMaxSidePx, channels > 0 and the
// value count is at most kMaxValues.
void CheckHeaderSize(const std::filesystem::path& path, std::uint64_t width, std::uint64_t height,
                     std::uint64_t channels);

// The value rules of the typed maps.
enum class ValueRule {
  kFinite,             // any finite value
  kFiniteNonNegative,  // finite and >= 0
};

// ValueError naming `path`, `what` (e.g. "depth"), the channel (when the image
// has several), the pixel (x, y) and the value of the first pixel (row-major)
// that breaks `rule`.
void CheckValues(const std::filesystem::path& path, const FloatImage& image, std::string_view what,
                 ValueRule rule);

// Default channel names for formats without names: {"c0", "c1", ...}.
std::vector<std::string> NumberedChannelNames(int channels);

}  // namespace semrec::image_detail
