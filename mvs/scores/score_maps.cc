#include "mvs/scores/score_maps.h"

#include <chrono>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/exr_io.h"
#include "engine/image/label_png_io.h"
#include "engine/image/map_io.h"
#include "mvs/scores/class_scores.h"
#include "mvs/scores/model_description.h"
#include "mvs/scores/segmentation_network.h"

namespace semrec {

namespace fs = std::filesystem;

bool ScoreOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (!from_labels.empty() && !from_scores.empty())
    return fail(fmt::format("from_labels = '{}' and from_scores = '{}': give at most one import",
                            from_labels.string(), from_scores.string()));
  if (model.empty() && from_labels.empty() && from_scores.empty())
    return fail("model: empty, but neither from_labels nor from_scores is set (nothing to do)");
  if (!(label_confidence > 0 && label_confidence <= 1))
    return fail(fmt::format("label_confidence = {}: must be in (0, 1]", label_confidence));
  return true;
}

namespace {

fs::path ImageOf(const Dataset& dataset, const View& view) {
  if (!view.image_path.empty()) return view.image_path;
  if (!dataset.image_dir.empty()) return dataset.image_dir / view.name;
  throw ValueError(fmt::format("view '{}' has no image file (the dataset names no image folder)",
                               view.name));
}

// <dir>/<view name with `ext`>: the same relative stem SemrecMapPath uses.
fs::path ImportPath(const fs::path& dir, const std::string& name, const char* ext) {
  return dir / fs::path(name).replace_extension(ext);
}

// The label set whose channels are written and which resolves imported classes.
LabelSet MappingFor(const ScoreOptions& o, const std::optional<ModelDescription>& model,
                    const Dataset& dataset) {
  if (!o.label_map.empty()) return LabelSet::Load(o.label_map);
  if (model) return model->ToLabelSet();
  return dataset.labels;
}

void CheckAgainstDataset(const LabelSet& mapping, const Dataset& dataset) {
  for (int l = 1; l < mapping.size(); ++l)
    if (dataset.labels.Find(mapping[l].name) <= 0)
      throw ValueError(fmt::format(
          "score channel '{}' is not an occupied label of the dataset's label set [{}]",
          mapping[l].name, fmt::join(SemrecScoreChannels(dataset.labels), ", ")));
}

}  // namespace

ScoreSummary ComputeScoreMaps(const Dataset& dataset, const fs::path& dataset_root,
                              const ScoreOptions& options, Progress* progress) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("score options: " + why);
  std::optional<ModelDescription> model;
  if (!options.model.empty()) model = ReadModelDescription(options.model);
  const LabelSet mapping = MappingFor(options, model, dataset);
  CheckAgainstDataset(mapping, dataset);
  const bool run_network = options.from_labels.empty() && options.from_scores.empty();

  ScoreSummary summary;
  summary.channels = SemrecScoreChannels(mapping);
  std::vector<const View*> todo;
  for (const View& v : dataset.views) {
    if (!options.overwrite && fs::exists(SemrecMapPath(dataset_root, MapKind::kScores, v.name)))
      ++summary.skipped;
    else
      todo.push_back(&v);
  }
  if (summary.skipped > 0)
    SEMREC_LOG_INFO("scores: {} of {} views have a score map already (kept)", summary.skipped,
                    dataset.views.size());
  if (todo.empty()) return summary;

  std::unique_ptr<SegmentationNetwork> net;
  if (run_network) {
    net = std::make_unique<SegmentationNetwork>(
        *model, FindNetworkFile(*model, options.model, options.model_dir));
    summary.network = net->network_file();
    SEMREC_LOG_INFO("scores: running {} ({}) on {} views", model->name, summary.network.string(),
                    todo.size());
  }
  const ExrOptions exr{.pixel_type = options.half_float ? ExrPixelType::kHalf : ExrPixelType::kFloat};
  std::optional<Progress> own_progress;
  if (!progress) progress = &own_progress.emplace("scores", todo.size());

  // Sequential over views: each network run is already parallel inside
  // OpenCV (TBB backend), and one net per thread would multiply the memory
  // for no gain on few cores (docs/benchmarks.md, "Class scores").
  const auto start = std::chrono::steady_clock::now();
  for (const View* view : todo) {
    const Camera& cam = dataset.CameraOf(*view);
    FloatImage scores;
    std::string source;
    if (run_network) {
      const fs::path image = ImageOf(dataset, *view);
      source = image.string();
      scores = MapToSemrecScores(net->Run(image), mapping, source);
    } else if (!options.from_labels.empty()) {
      const fs::path path = ImportPath(options.from_labels, view->name, ".png");
      source = path.string();
      scores = ScoresFromLabelImage(ReadLabelPng(path), mapping, options.label_confidence, source);
    } else {
      const fs::path path = ImportPath(options.from_scores, view->name, ".exr");
      source = path.string();
      scores = MapToSemrecScores(ReadExr(path), mapping, source);
      scores = ResizeScores(scores, cam.width, cam.height);
    }
    if (scores.width != cam.width || scores.height != cam.height)
      throw ValueError(fmt::format("{}: is {}x{} but the camera of view '{}' is {}x{}", source,
                                   scores.width, scores.height, view->name, cam.width,
                                   cam.height));
    WriteScoreMap(SemrecMapPath(dataset_root, MapKind::kScores, view->name), scores, exr);
    ++summary.computed;
    progress->Advance();
  }
  summary.seconds_per_view =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
      summary.computed;
  return summary;
}

}  // namespace semrec
