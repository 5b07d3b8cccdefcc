// The semrec dataset folder: what the fusion stages read, written by
// `semrec convert --to semrec` (docs/formats.md, "Cameras and datasets"):
//   dataset.json          format version, label set, roi, up, scale, folder names
//   sparse/               COLMAP text model (cameras, images, points3D)
//   images/               the images (or another folder named in dataset.json)
//   depth/<stem>.exr  confidence/<stem>.exr  scores/<stem>.exr  labels/<stem>.png
// where <stem> is the view's image name without its extension.
//
//   Dataset d = ReadSemrecDataset("out/temple");     // map paths set where the files exist
//   WriteSemrecDataset(d, "out/temple");              // metadata + sparse model only
//   fs::path p = SemrecMapPath("out/temple", MapKind::kDepth, "img/0001.png");  // depth/img/0001.exr
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "engine/dataset/dataset.h"

namespace semrec {

inline constexpr int kSemrecDatasetVersion = 1;
inline constexpr std::string_view kSemrecDatasetFile = "dataset.json";

enum class MapKind { kDepth, kConfidence, kScores, kLabels };

// Default folder name ("depth", "confidence", "scores", "labels") and file
// extension (".exr", ".exr", ".exr", ".png") of a per-view map.
std::string_view MapFolderName(MapKind kind);
std::string_view MapExtension(MapKind kind);

// Where the map of the view with image `name` lives in a dataset folder with
// the default folder names.
std::filesystem::path SemrecMapPath(const std::filesystem::path& root, MapKind kind,
                                    const std::string& image_name);

// True when `dir` holds a dataset.json.
bool IsSemrecDataset(const std::filesystem::path& dir);

// Reads dataset.json and the sparse model; sets each view's map paths where
// the map file exists. Throws IoError / FormatError naming the file and key.
Dataset ReadSemrecDataset(const std::filesystem::path& dir);

// Writes dataset.json and sparse/ (atomically, file by file). Images are not
// copied: dataset.json names `dataset.image_dir` (relative to `dir` when it
// lies inside it, absolute otherwise; "images" when the dataset has none).
void WriteSemrecDataset(const Dataset& dataset, const std::filesystem::path& dir);

// Sets the `roi` of `dir`/dataset.json (null when empty) and leaves every
// other key, and sparse/, as written (atomically). Throws IoError /
// FormatError naming the file when it is missing or not a JSON object.
void WriteSemrecDatasetRoi(const std::filesystem::path& dir, const Eigen::AlignedBox3d& roi);

}  // namespace semrec
