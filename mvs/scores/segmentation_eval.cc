#include "mvs/scores/segmentation_eval.h"

#include <chrono>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/image/label_png_io.h"
#include "mvs/scores/class_scores.h"

namespace semrec {

namespace fs = std::filesystem;

ConfusionMatrix::ConfusionMatrix(std::vector<std::string> class_names)
    : names_(std::move(class_names)),
      counts_(names_.size() * (names_.size() + 1), 0) {}

void ConfusionMatrix::Add(int truth, int predicted, std::int64_t count) {
  const int n = num_classes();
  SEMREC_CHECK(truth >= 0 && truth < n, "true class {} outside [0, {})", truth, n);
  SEMREC_CHECK(predicted >= -1 && predicted < n, "predicted class {} outside [-1, {})", predicted,
               n);
  counts_[static_cast<size_t>(truth) * (n + 1) + (predicted < 0 ? n : predicted)] += count;
}

std::int64_t ConfusionMatrix::at(int truth, int predicted) const {
  const int n = num_classes();
  SEMREC_CHECK(truth >= 0 && truth < n && predicted >= -1 && predicted < n,
               "confusion entry ({}, {}) outside the {} classes", truth, predicted, n);
  return counts_[static_cast<size_t>(truth) * (n + 1) + (predicted < 0 ? n : predicted)];
}

void ConfusionMatrix::Merge(const ConfusionMatrix& other) {
  SEMREC_CHECK(other.names_ == names_, "merging confusion matrices of different classes");
  for (size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
}

SegmentationMetrics ComputeSegmentationMetrics(const ConfusionMatrix& m) {
  SegmentationMetrics out;
  out.class_names = m.class_names();
  const int n = m.num_classes();
  std::int64_t correct = 0, total = 0;
  double iou_sum = 0;
  int iou_count = 0;
  for (int c = 0; c < n; ++c) {
    std::int64_t tp = m.at(c, c), fn = 0, fp = 0;
    for (int p = -1; p < n; ++p)
      if (p != c) fn += m.at(c, p);
    for (int t = 0; t < n; ++t)
      if (t != c) fp += m.at(t, c);
    correct += tp;
    total += tp + fn;
    const std::int64_t uni = tp + fn + fp;
    if (uni > 0) {
      out.iou.push_back(static_cast<double>(tp) / static_cast<double>(uni));
      iou_sum += *out.iou.back();
      ++iou_count;
    } else {
      out.iou.push_back(std::nullopt);
    }
  }
  out.pixels = total;
  out.pixel_accuracy = total > 0 ? static_cast<double>(correct) / static_cast<double>(total) : 0;
  out.miou = iou_count > 0 ? iou_sum / iou_count : 0;
  return out;
}

nlohmann::json SegmentationMetrics::ToJson() const {
  nlohmann::json per_class = nlohmann::json::object();
  for (size_t i = 0; i < class_names.size(); ++i)
    per_class[class_names[i]] = iou[i] ? nlohmann::json(*iou[i]) : nlohmann::json(nullptr);
  return {{"miou", miou}, {"pixel_accuracy", pixel_accuracy}, {"pixels", pixels},
          {"iou", per_class}};
}

nlohmann::json SegmentationEvalReport::ToJson() const {
  return {{"network_classes", network.ToJson()},
          {"semrec_classes", semrec.ToJson()},
          {"num_images", num_images},
          {"seconds_per_image", seconds_per_image}};
}

namespace {

// Network class index -> evaluated index among the non-ignored classes (-1 ignored).
std::vector<int> EvaluatedIndex(const ModelDescription& model, std::vector<std::string>* names) {
  std::vector<int> index;
  for (const auto& c : model.classes) {
    if (c.target == ExternalTarget::kIgnore) {
      index.push_back(-1);
    } else {
      index.push_back(static_cast<int>(names->size()));
      names->push_back(c.name);
    }
  }
  return index;
}

// Network class index -> semrec channel (0 sky, l label; -1 ignored).
std::vector<int> SemrecIndex(const ModelDescription& model) {
  std::vector<int> index;
  for (const auto& c : model.classes) {
    switch (c.target) {
      case ExternalTarget::kIgnore: index.push_back(-1); break;
      case ExternalTarget::kSky: index.push_back(0); break;
      case ExternalTarget::kLabel:
        for (size_t l = 0; l < model.labels.size(); ++l)
          if (model.labels[l] == c.label) index.push_back(static_cast<int>(l) + 1);
        break;
    }
  }
  return index;
}

int ArgMax(const float* v, int n) {
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (v[k] > v[best]) best = k;
  return best;
}

// Argmax over the classes that are not ignored (as the semrec mapping, which
// drops ignored classes before anything reads the scores).
int ArgMaxKept(const float* v, const std::vector<int>& eval_index) {
  int best = -1;
  for (size_t k = 0; k < eval_index.size(); ++k)
    if (eval_index[k] >= 0 && (best < 0 || v[k] > v[best])) best = static_cast<int>(k);
  return best;
}

}  // namespace

void AccumulateSegmentation(const FloatImage& probs, const LabelImage& truth,
                            const ModelDescription& model, const std::string& source,
                            ConfusionMatrix* network, ConfusionMatrix* semrec) {
  const int classes = static_cast<int>(model.classes.size());
  if (probs.width != truth.width || probs.height != truth.height || probs.channels() != classes)
    throw ValueError(fmt::format("{}: label image is {}x{} but the scores are {}x{}x{} (expected "
                                 "{} classes)",
                                 source, truth.width, truth.height, probs.width, probs.height,
                                 probs.channels(), classes));
  std::vector<std::string> names;
  const std::vector<int> eval_index = EvaluatedIndex(model, &names);
  const std::vector<int> semrec_index = SemrecIndex(model);
  const FloatImage mapped = MapToSemrecScores(probs, model.ToLabelSet(), source);
  const int mc = mapped.channels();
  for (int y = 0; y < truth.height; ++y) {
    for (int x = 0; x < truth.width; ++x) {
      const int id = truth.at(x, y);
      if (id >= classes)
        throw ValueError(fmt::format("{}: pixel ({}, {}) has label id {}, but the network has {} "
                                     "classes",
                                     source, x, y, id, classes));
      if (eval_index[id] < 0) continue;
      network->Add(eval_index[id], eval_index[ArgMaxKept(&probs.data[probs.Index(x, y)], eval_index)]);
      semrec->Add(semrec_index[id], ArgMax(&mapped.data[mapped.Index(x, y)], mc));
    }
  }
}

SegmentationEvalReport EvaluateSegmentation(SegmentationNetwork& net,
                                            const std::vector<fs::path>& images,
                                            const fs::path& labels_dir, Progress* progress) {
  const ModelDescription& model = net.model();
  std::vector<std::string> names;
  EvaluatedIndex(model, &names);
  ConfusionMatrix network(names);
  ConfusionMatrix semrec(model.ScoreChannels());
  const auto start = std::chrono::steady_clock::now();
  double run_s = 0;
  for (const fs::path& image : images) {
    const fs::path label_path = labels_dir / (image.stem().string() + ".png");
    const LabelImage truth = ReadLabelPng(label_path);
    const auto t0 = std::chrono::steady_clock::now();
    const FloatImage probs = net.Run(image);
    run_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    AccumulateSegmentation(probs, truth, model, label_path.string(), &network, &semrec);
    if (progress) progress->Advance();
  }
  SegmentationEvalReport r;
  r.network = ComputeSegmentationMetrics(network);
  r.semrec = ComputeSegmentationMetrics(semrec);
  r.num_images = static_cast<int>(images.size());
  r.seconds_per_image = images.empty() ? 0 : run_s / static_cast<double>(images.size());
  SEMREC_LOG_DEBUG("segmentation eval: {} images in {:.1f} s", images.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return r;
}

std::string FormatSegmentationReport(const SegmentationEvalReport& r) {
  std::string out = fmt::format("{} images, {:.3f} s per image (network)\n", r.num_images,
                                r.seconds_per_image);
  for (const SegmentationMetrics* m : {&r.network, &r.semrec}) {
    out += fmt::format("{}-class mIoU {:.3f}  pixel accuracy {:.3f}  ({} pixels)\n",
                       m->class_names.size(), m->miou, m->pixel_accuracy, m->pixels);
    for (size_t i = 0; i < m->class_names.size(); ++i)
      out += fmt::format("  {:<12} {}\n", m->class_names[i],
                         m->iou[i] ? fmt::format("{:.3f}", *m->iou[i]) : std::string("-"));
  }
  return out;
}

}  // namespace semrec
