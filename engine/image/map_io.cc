#include "engine/image/map_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/core/errors.h"
#include "engine/image/colmap_map_io.h"
#include "engine/image/image_checks.h"
#include "engine/image/pfm_io.h"

namespace fs = std::filesystem;

namespace semrec {
namespace {

using image_detail::ValueRule;

enum class MapFormat { kExr, kPfm, kColmap };

struct MapSpec {
  const char* what;                // "depth", for messages
  std::vector<std::string> names;  // the channels the map has, in order
  ValueRule rule;
  bool exr_only = false;
  bool unit_vectors = false;     // normals: length 1 or 0
  bool any_single_name = false;  // a one-channel EXR may name its channel anything
};

const MapSpec kDepth{.what = "depth",
                     .names = {"Z"},
                     .rule = ValueRule::kFiniteNonNegative,
                     .any_single_name = true};
const MapSpec kConfidence{.what = "confidence",
                          .names = {"confidence"},
                          .rule = ValueRule::kFiniteNonNegative,
                          .any_single_name = true};
const MapSpec kNormals{.what = "normal",
                       .names = {"nx", "ny", "nz"},
                       .rule = ValueRule::kFinite,
                       .unit_vectors = true};

MapSpec ScoreSpec(const std::vector<std::string>& classes) {
  return MapSpec{.what = "score", .names = classes, .rule = ValueRule::kFinite, .exr_only = true};
}

// The format of `path` from its extension; nullopt when unknown.
std::optional<MapFormat> FormatOf(const fs::path& path, bool exr_only) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".exr") return MapFormat::kExr;
  if (exr_only) return std::nullopt;
  if (ext == ".pfm") return MapFormat::kPfm;
  if (ext == ".bin") return MapFormat::kColmap;
  return std::nullopt;
}

std::string ExtensionRule(const MapSpec& spec) {
  return spec.exr_only ? "expected .exr" : "expected .exr, .pfm or .bin (COLMAP)";
}

// The channels `names` of `image`, in that order; ValueError for a missing one.
FloatImage SelectChannels(const fs::path& path, const FloatImage& image,
                          const std::vector<std::string>& names, const char* what) {
  std::vector<int> source;
  for (const std::string& name : names) {
    const int c = image.ChannelIndex(name);
    if (c < 0)
      throw ValueError(fmt::format("{}: {} map has no channel '{}' (channels: {})", path.string(),
                                   what, name, fmt::join(image.channel_names, ", ")));
    source.push_back(c);
  }
  if (names == image.channel_names) return image;
  FloatImage out(image.width, image.height, names);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (size_t i = 0; i < source.size(); ++i)
        out.at(x, y, static_cast<int>(i)) = image.at(x, y, source[i]);
  return out;
}

void CheckUnitVectors(const fs::path& path, const FloatImage& normals) {
  for (int y = 0; y < normals.height; ++y) {
    for (int x = 0; x < normals.width; ++x) {
      const double nx = normals.at(x, y, 0), ny = normals.at(x, y, 1), nz = normals.at(x, y, 2);
      const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
      if (length != 0.0 && std::fabs(length - 1.0) > kNormalLengthTolerance)
        throw ValueError(
            fmt::format("{}: normal at pixel ({}, {}) is ({}, {}, {}) of length "
                        "{:.4g}; it must be a unit vector or 0 (missing)",
                        path.string(), x, y, normals.at(x, y, 0), normals.at(x, y, 1),
                        normals.at(x, y, 2), length));
    }
  }
}

void CheckMapValues(const fs::path& path, const FloatImage& image, const MapSpec& spec) {
  image_detail::CheckValues(path, image, spec.what, spec.rule);
  if (spec.unit_vectors) CheckUnitVectors(path, image);
}

// A map from memory: what ReadTyped guarantees of a file's.
void CheckInMemory(const std::string& source, const FloatImage& image, const MapSpec& spec) {
  if (image.channels() != static_cast<int>(spec.names.size()))
    throw ValueError(fmt::format("{}: a {} map has {} channel(s), not {}", source, spec.what, spec.names.size(),
                                 image.channels()));
  image_detail::CheckImageShape(source, image);
  CheckMapValues(source, image, spec);
}

FloatImage ReadTyped(const fs::path& path, const MapSpec& spec) {
  const std::optional<MapFormat> format = FormatOf(path, spec.exr_only);
  if (!format)
    throw FormatError(path, fmt::format("unknown {} map extension '{}'; {}", spec.what,
                                        path.extension().string(), ExtensionRule(spec)));
  FloatImage image;
  if (*format == MapFormat::kExr) {
    image = ReadExr(path);
    if (spec.any_single_name && image.channels() == 1) {
      image.channel_names = spec.names;
    } else {
      image = SelectChannels(path, image, spec.names, spec.what);
    }
  } else {
    image = *format == MapFormat::kPfm ? ReadPfm(path) : ReadColmapMap(path);
    if (image.channels() != static_cast<int>(spec.names.size()))
      throw ValueError(fmt::format("{}: a {} map has {} channel(s), the file has {}", path.string(),
                                   spec.what, spec.names.size(), image.channels()));
    image.channel_names = spec.names;
  }
  CheckMapValues(path, image, spec);
  return image;
}

void WriteTyped(const fs::path& path, const FloatImage& image, const MapSpec& spec,
                const ExrOptions& exr) {
  const std::optional<MapFormat> format = FormatOf(path, spec.exr_only);
  if (!format)
    throw ValueError(fmt::format("{}: unknown {} map extension '{}'; {}", path.string(), spec.what,
                                 path.extension().string(), ExtensionRule(spec)));
  if (image.channels() != static_cast<int>(spec.names.size()))
    throw ValueError(fmt::format("{}: a {} map has {} channel(s), the image has {}", path.string(),
                                 spec.what, spec.names.size(), image.channels()));
  image_detail::CheckWritableImage(path, image);
  CheckMapValues(path, image, spec);
  switch (*format) {
    case MapFormat::kExr:
      if (image.channel_names == spec.names) {
        WriteExr(path, image, exr);
      } else {
        FloatImage named = image;
        named.channel_names = spec.names;
        WriteExr(path, named, exr);
      }
      return;
    case MapFormat::kPfm: WritePfm(path, image); return;
    case MapFormat::kColmap: WriteColmapMap(path, image); return;
  }
}

}  // namespace

FloatImage ReadDepthMap(const fs::path& path) { return ReadTyped(path, kDepth); }
FloatImage ReadConfidenceMap(const fs::path& path) { return ReadTyped(path, kConfidence); }
FloatImage ReadNormalMap(const fs::path& path) { return ReadTyped(path, kNormals); }

FloatImage ReadScoreMap(const fs::path& path, const std::vector<std::string>& expected_channels) {
  if (expected_channels.empty())
    throw ValueError(fmt::format("{}: no score channels were asked for", path.string()));
  for (size_t i = 0; i < expected_channels.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (expected_channels[i] == expected_channels[j])
        throw ValueError(fmt::format("{}: score channel '{}' is asked for twice", path.string(),
                                     expected_channels[i]));
  return ReadTyped(path, ScoreSpec(expected_channels));
}

void CheckDepthMap(const FloatImage& depth, const std::string& source) { CheckInMemory(source, depth, kDepth); }
void CheckConfidenceMap(const FloatImage& confidence, const std::string& source) {
  CheckInMemory(source, confidence, kConfidence);
}
void CheckScoreMap(const FloatImage& scores, const std::string& source) {
  if (scores.channels() <= 0) throw ValueError(fmt::format("{}: a score map has no channels", source));
  CheckInMemory(source, scores, ScoreSpec(scores.channel_names));
}

void WriteDepthMap(const fs::path& path, const FloatImage& depth, const ExrOptions& exr) {
  WriteTyped(path, depth, kDepth, exr);
}
void WriteConfidenceMap(const fs::path& path, const FloatImage& confidence, const ExrOptions& exr) {
  WriteTyped(path, confidence, kConfidence, exr);
}
void WriteNormalMap(const fs::path& path, const FloatImage& normals, const ExrOptions& exr) {
  WriteTyped(path, normals, kNormals, exr);
}
void WriteScoreMap(const fs::path& path, const FloatImage& scores, const ExrOptions& exr) {
  WriteTyped(path, scores, ScoreSpec(scores.channel_names), exr);
}

}  // namespace semrec
