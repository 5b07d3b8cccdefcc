// One semantic segmentation network (ONNX, run on the CPU through OpenCV DNN)
// with its description: image in, per-class probabilities at the image's
// size out.
//
//   SegmentationNetwork net = SegmentationNetwork::Load("mvs/models/espnet_camvid_480x360.json");
//   FloatImage probs = net.Run("images/0016E5_07959.png");   // 480x360, channels Sky ... Unlabelled
//   FloatImage scores = MapToSemrecScores(probs, net.model().ToLabelSet(), "0016E5_07959.png");
//
// Not thread-safe (OpenCV's Net::forward mutates the net): one object per
// thread. OpenCV parallelises each forward pass itself (cv::setNumThreads).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

#include "engine/image/image.h"
#include "mvs/scores/model_description.h"

namespace semrec {

class SegmentationNetwork {
 public:
  // Reads the network file. FormatError naming it when OpenCV cannot load it;
  // ValueError when `model` fails Check().
  SegmentationNetwork(ModelDescription model, const std::filesystem::path& network_file);
  // ReadModelDescription + FindNetworkFile (model_dir: see there) + the above.
  static SegmentationNetwork Load(const std::filesystem::path& description,
                                  const std::filesystem::path& model_dir = {});
  ~SegmentationNetwork();
  SegmentationNetwork(SegmentationNetwork&&) noexcept;
  SegmentationNetwork& operator=(SegmentationNetwork&&) noexcept;

  const ModelDescription& model() const;
  const std::filesystem::path& network_file() const;

  // Class probabilities of an 8-bit image, interleaved RGB (rgb.size() =
  // width * height * 3), at width x height; channel names = the model's class
  // names. Resizes to the input size, normalises, runs the net, softmax (when
  // it outputs logits), LogitsToProbabilities-style resize back. FormatError
  // naming the network when its output has another number of classes.
  FloatImage Run(int width, int height, std::span<const std::uint8_t> rgb);
  // The same for an image file (any format OpenCV reads; grey is expanded).
  // IoError naming the file when it cannot be read.
  FloatImage Run(const std::filesystem::path& image_path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semrec
