#include "engine/image/image_checks.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec::image_detail {

void CheckImageShape(const std::filesystem::path& path, const FloatImage& image) {
  const std::string p = path.string();
  if (image.width <= 0 || image.height <= 0 || image.channels() <= 0)
    throw ValueError(fmt::format("{}: empty image ({}x{}, {} channels)", p, image.width, image.height,
                                 image.channels()));
  const size_t expected = static_cast<size_t>(image.width) * static_cast<size_t>(image.height) *
                          static_cast<size_t>(image.channels());
  if (image.data.size() != expected)
    throw ValueError(fmt::format("{}: image data has {} values, {}x{}x{} needs {}", p,
                                 image.data.size(), image.width, image.height, image.channels(),
                                 expected));
  std::set<std::string> seen;
  for (const std::string& name : image.channel_names) {
    if (name.empty()) throw ValueError(fmt::format("{}: empty channel name", p));
    if (!seen.insert(name).second)
      throw ValueError(fmt::format("{}: duplicate channel name '{}'", p, name));
  }
}

void CheckWritableImage(const std::filesystem::path& path, const FloatImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels() <= 0)
    throw ValueError(fmt::format("{}: cannot write an empty image ({}x{}, {} channels)", path.string(),
                                 image.width, image.height, image.channels()));
  CheckImageShape(path, image);
}

void CheckWritableLabels(const std::filesystem::path& path, const LabelImage& labels) {
  if (labels.width <= 0 || labels.height <= 0)
    throw ValueError(fmt::format("{}: cannot write an empty label image ({}x{})", path.string(),
                                 labels.width, labels.height));
  const size_t expected = static_cast<size_t>(labels.width) * static_cast<size_t>(labels.height);
  if (labels.data.size() != expected)
    throw ValueError(fmt::format("{}: label data has {} values, {}x{} needs {}", path.string(),
                                 labels.data.size(), labels.width, labels.height, expected));
}

void CheckHeaderSize(const std::filesystem::path& path, std::uint64_t width, std::uint64_t height,
                     std::uint64_t channels) {
  if (width == 0 || height == 0 || channels == 0)
    throw FormatError(path, fmt::format("header gives an empty image: width {}, height {}, "
                                        "channels {}",
                                        width, height, channels));
  if (width > kMaxSidePx || height > kMaxSidePx || channels > kMaxValues ||
      width * height > kMaxValues / channels)
    throw FormatError(path, fmt::format("header gives an implausibly large image: width {}, "
                                        "height {}, channels {} (limit {} px a side, {} values)",
                                        width, height, channels, kMaxSidePx, kMaxValues));
}

void CheckValues(const std::filesystem::path& path, const FloatImage& image, std::string_view what,
                 ValueRule rule) {
  const int channels = image.channels();
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const float v = image.at(x, y, c);
        const bool ok = std::isfinite(v) && (rule == ValueRule::kFinite || v >= 0.0f);
        if (ok) continue;
        const std::string channel =
            channels > 1 ? fmt::format(" channel '{}'", image.channel_names[c]) : std::string();
        const char* rule_text =
            rule == ValueRule::kFinite ? "must be finite" : "must be finite and >= 0";
        throw ValueError(fmt::format("{}: {}{} at pixel ({}, {}) is {}; it {}", path.string(), what,
                                     channel, x, y, v, rule_text));
      }
    }
  }
}

std::vector<std::string> NumberedChannelNames(int channels) {
  std::vector<std::string> names;
  names.reserve(static_cast<size_t>(channels));
  for (int c = 0; c < channels; ++c) names.push_back(fmt::format("c{}", c));
  return names;
}

}  // namespace semrec::image_detail
