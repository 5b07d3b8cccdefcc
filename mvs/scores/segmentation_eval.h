// How well a segmentation network labels images with ground-truth label PNGs:
// a confusion matrix per class set, IoU per class, mIoU and pixel accuracy, in
// the network's own classes and in semrec's (sky + occupied labels).
//
//   SegmentationNetwork net = SegmentationNetwork::Load("mvs/models/espnet_camvid_480x360.json");
//   SegmentationEvalReport r = EvaluateSegmentation(net, ListImages("camvid/images"),
//                                                   "camvid/labels");
//   fmt::print("{}", FormatSegmentationReport(r));  // 11-class mIoU, accuracy, 5-class mIoU
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/image/image.h"
#include "mvs/scores/segmentation_network.h"

namespace semrec {

class Progress;

// counts[t][p]: pixels of true class t predicted as p; column num_classes()
// counts predictions outside the evaluated classes (e.g. an ignored class).
class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(std::vector<std::string> class_names);
  int num_classes() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& class_names() const { return names_; }
  // truth in [0, num_classes); predicted in [0, num_classes) or -1 = other.
  void Add(int truth, int predicted, std::int64_t count = 1);
  std::int64_t at(int truth, int predicted) const;  // predicted == -1: the "other" column
  void Merge(const ConfusionMatrix& other);

 private:
  std::vector<std::string> names_;
  std::vector<std::int64_t> counts_;  // num_classes x (num_classes + 1)
};

struct SegmentationMetrics {
  std::vector<std::string> class_names;
  // TP / (TP + FP + FN) per class; nullopt when the class is neither in the
  // truth nor predicted.
  std::vector<std::optional<double>> iou;
  double miou = 0;            // mean over classes with an IoU
  double pixel_accuracy = 0;  // correct / evaluated pixels
  std::int64_t pixels = 0;    // evaluated pixels (true class not ignored)
  nlohmann::json ToJson() const;
};

SegmentationMetrics ComputeSegmentationMetrics(const ConfusionMatrix& confusion);

struct SegmentationEvalReport {
  // The network's classes that are not ignored (CamVid: 11); prediction =
  // argmax over those classes (ignored classes never win, as in the score
  // maps semrec writes, which drop them).
  SegmentationMetrics network;
  // "sky" + the occupied labels (CamVid mapping: 5); prediction = argmax of
  // MapToSemrecScores, truth = the true class's target.
  SegmentationMetrics semrec;
  int num_images = 0;
  double seconds_per_image = 0;  // network run + mapping, wall clock
  nlohmann::json ToJson() const;
};

// Adds one image: `probs` as SegmentationNetwork::Run gives it, `truth` with
// ids = the network's class indices (CamVid's label PNGs). Pixels whose true
// class is ignored are skipped. ValueError naming `source` for a size
// mismatch or an id >= the number of classes.
void AccumulateSegmentation(const FloatImage& probs, const LabelImage& truth,
                            const ModelDescription& model, const std::string& source,
                            ConfusionMatrix* network, ConfusionMatrix* semrec);

// Runs `net` on every image and compares with `labels_dir`/<image stem>.png.
// Sequential over images (OpenCV parallelises each forward pass).
// IoError / FormatError naming a missing or unreadable label PNG.
SegmentationEvalReport EvaluateSegmentation(SegmentationNetwork& net,
                                            const std::vector<std::filesystem::path>& images,
                                            const std::filesystem::path& labels_dir,
                                            Progress* progress = nullptr);

// Human-readable table: per-class IoU, mIoU and accuracy of both class sets.
std::string FormatSegmentationReport(const SegmentationEvalReport& report);

}  // namespace semrec
