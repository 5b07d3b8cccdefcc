// The class score maps of a dataset: scores/<stem>.exr per view, channels
// "sky" and the occupied label names (what the semantic data terms read),
// from a segmentation network or imported from another tool's label images
// or score maps. Resumable: maps that exist are kept.
//
//   ScoreOptions o;
//   o.model = "mvs/models/espnet_camvid_480x360.json";   // network file: FindNetworkFile
//   ScoreSummary s = ComputeScoreMaps(LoadDataset("ws"), "ws", o);  // ws/scores/<stem>.exr
//
//   ScoreOptions imp;  imp.from_labels = "other_tool/labels";  imp.label_map = "map.json";
//   ComputeScoreMaps(dataset, "ws", imp);  // one-hot-ish scores, imp.label_confidence
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/dataset/dataset.h"

namespace semrec {

class Progress;

struct ScoreOptions {
  // Model description JSON (docs/formats.md, "Network description files").
  // Needed to run a network; for imports it may give the class mapping.
  std::filesystem::path model;
  // Folder holding the network file; empty: SEMREC_MODELS, the description's
  // folder, $SEMREC_SHARED_DATA/models (FindNetworkFile).
  std::filesystem::path model_dir;
  // Import label PNGs <from_labels>/<stem>.png instead of running a network.
  std::filesystem::path from_labels;
  // Import EXR score maps <from_scores>/<stem>.exr (one channel per class
  // name, probabilities) instead of running a network; resized to the view.
  std::filesystem::path from_scores;
  // Label set JSON whose "external" list maps imported ids / channel names;
  // empty: the model's classes when `model` is set, else the dataset's labels.
  std::filesystem::path label_map;
  // Probability an imported label gives its class (the rest is spread evenly).
  double label_confidence = 0.9;
  // Recompute maps that exist already (default: keep them, resumable).
  bool overwrite = false;
  // Store half floats (3 significant digits, half the size) instead of float.
  bool half_float = true;

  // False with field, value and rule in *why: both imports set, no model and
  // no import, label_confidence outside (0, 1].
  bool Check(std::string* why) const;
};

struct ScoreSummary {
  int computed = 0;                   // maps written
  int skipped = 0;                    // maps that existed already
  double seconds_per_view = 0;        // wall clock per computed map
  std::filesystem::path network;      // the ONNX file run (empty for imports)
  std::vector<std::string> channels;  // channels written: "sky", labels...
};

// Writes SemrecMapPath(dataset_root, kScores, view.name) for every view,
// atomically, in view order (OpenCV parallelises each network run over the
// TBB threads; the maps do not depend on the thread count). Views whose map
// exists are skipped unless options.overwrite. ValueError: options fail
// Check(), a view without an image, a label the dataset's label set lacks, a
// map whose size differs from the view's camera; IoError / FormatError from
// the files read (naming them).
ScoreSummary ComputeScoreMaps(const Dataset& dataset, const std::filesystem::path& dataset_root,
                              const ScoreOptions& options, Progress* progress = nullptr);

}  // namespace semrec
