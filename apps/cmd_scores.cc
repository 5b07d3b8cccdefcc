// `semrec scores DATASET --model FILE.json [--model-dir DIR] [--out ROOT]`:
// class score maps scores/<stem>.exr for every view (mvs/scores/score_maps.h),
// or imported with --from-labels / --from-scores. With `--eval LABEL_DIR` it
// instead compares the network with label PNGs (mvs/scores/segmentation_eval.h);
// DATASET may then be a plain folder of images.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/load_dataset.h"
#include "engine/dataset/semrec_dataset.h"
#include "mvs/scores/model_description.h"
#include "mvs/scores/score_maps.h"
#include "mvs/scores/segmentation_eval.h"
#include "mvs/scores/segmentation_network.h"
#include "mvs/sfm/image_folder.h"

namespace semrec::app {
namespace {

namespace fs = std::filesystem;

struct ScoresCommandOptions {
  std::string dataset;   // dataset (any layout) or, with --eval, a folder of images
  std::string out;       // dataset root the maps go to; empty: DATASET when a semrec folder
  std::string eval;      // label PNG folder: evaluate instead of writing maps
  std::string json;      // --eval: also write the metrics as JSON here
  bool full_float = false;  // store 32-bit floats (ScoreOptions::half_float = false)
  std::string write_label_map;  // also save the model's class mapping as a label set JSON
  ScoreOptions scores;
};

// The images to evaluate: the image files of `path` when it holds any, else
// the images of the dataset there.
std::vector<fs::path> EvalImages(const fs::path& path) {
  bool has_images = false;
  if (fs::is_directory(path))
    for (const auto& e : fs::directory_iterator(path))
      has_images = has_images || (e.is_regular_file() && IsImageFileName(e.path()));
  if (has_images) return ListImages(path);
  const Dataset d = LoadDataset(path);
  std::vector<fs::path> images;
  for (const View& v : d.views) {
    if (!v.image_path.empty()) {
      images.push_back(v.image_path);
    } else if (!d.image_dir.empty()) {
      images.push_back(d.image_dir / v.name);
    } else {
      throw ValueError(fmt::format("{}: view '{}' has no image file", path.string(), v.name));
    }
  }
  return images;
}

void RunEvalMode(const ScoresCommandOptions& o) {
  if (o.scores.model.empty()) throw ValueError("scores --eval: --model is required");
  SegmentationNetwork net = SegmentationNetwork::Load(o.scores.model, o.scores.model_dir);
  const std::vector<fs::path> images = EvalImages(o.dataset);
  Progress progress("segmentation eval", images.size());
  const SegmentationEvalReport r = EvaluateSegmentation(net, images, o.eval, &progress);
  progress.Finish();
  fmt::print("{}", FormatSegmentationReport(r));
  if (!o.json.empty()) WriteTextFileAtomically(o.json, r.ToJson().dump(2) + "\n");
}

void RunScores(const ScoresCommandOptions& o) {
  if (!o.write_label_map.empty()) {
    if (o.scores.model.empty()) throw ValueError("scores --write-label-map: --model is required");
    ReadModelDescription(o.scores.model).ToLabelSet().Save(o.write_label_map);
  }
  if (!o.eval.empty()) return RunEvalMode(o);
  fs::path root = o.out;
  if (root.empty()) {
    if (!IsSemrecDataset(o.dataset))
      throw ValueError(fmt::format("{} is not a semrec dataset folder: give --out ROOT for the "
                                   "score maps (written to ROOT/scores/)",
                                   o.dataset));
    root = o.dataset;
  }
  const Dataset dataset = LoadDataset(o.dataset);
  ScoreOptions options = o.scores;
  options.half_float = !o.full_float;
  const ScoreSummary s = ComputeScoreMaps(dataset, root, options);
  fmt::print("score maps: {} written, {} kept, channels {}\n", s.computed, s.skipped,
             fmt::join(s.channels, " "));
  if (s.computed > 0) fmt::print("{:.3f} s per view -> {}\n", s.seconds_per_view,
                                 (root / MapFolderName(MapKind::kScores)).string());
}

}  // namespace

void AddScoresCommand(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<ScoresCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "scores", "Class score maps per view from a segmentation network (or imported)");
  sub->add_option("dataset", o->dataset,
                  "Dataset (any layout semrec reads); with --eval also a folder of images")
      ->required();
  sub->add_option("--model", o->scores.model,
                  "Network description JSON (e.g. mvs/models/espnet_camvid_480x360.json)");
  sub->add_option("--model-dir", o->scores.model_dir,
                  "Folder of the ONNX file (default: $SEMREC_MODELS, the description's folder, "
                  "$SEMREC_SHARED_DATA/models)");
  sub->add_option("--out", o->out, "Dataset root for scores/<stem>.exr (default: DATASET)");
  sub->add_option("--from-labels", o->scores.from_labels,
                  "Import label PNGs DIR/<stem>.png of another tool instead of running a network");
  sub->add_option("--from-scores", o->scores.from_scores,
                  "Import EXR class-probability maps DIR/<stem>.exr of another tool");
  sub->add_option("--label-map", o->scores.label_map,
                  "Label set JSON whose \"external\" list maps imported ids / channel names");
  sub->add_option("--label-confidence", o->scores.label_confidence,
                  "Probability an imported label gives its class")
      ->capture_default_str();
  sub->add_flag("--overwrite", o->scores.overwrite, "Recompute score maps that exist");
  sub->add_flag("--float", o->full_float, "Store 32-bit floats instead of half floats");
  sub->add_option("--eval", o->eval,
                  "Compare the network with label PNGs LABEL_DIR/<stem>.png (mIoU, accuracy) "
                  "instead of writing maps");
  sub->add_option("--json", o->json, "--eval: also write the metrics as JSON to FILE");
  sub->add_option("--write-label-map", o->write_label_map,
                  "Also save the model's class mapping as a label set JSON (class i = id i; "
                  "for `semrec eval --views-label-map`)");
  commands.Add(sub, [o] { RunScores(*o); });
}

}  // namespace semrec::app
