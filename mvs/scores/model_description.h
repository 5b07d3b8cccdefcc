// The description of a semantic segmentation network (docs/formats.md,
// "Network description files"): which ONNX file, how to prepare its input,
// what its output channels are and how they map to semrec's labels.
//
//   ModelDescription m = ReadModelDescription("mvs/models/espnet_camvid_480x360.json");
//   fs::path onnx = FindNetworkFile(m, "mvs/models/espnet_camvid_480x360.json", "");
//   LabelSet labels = m.ToLabelSet();        // labels + "external" list: class i -> target
//   WriteModelDescription("copy.json", m);   // ReadModelDescription("copy.json") == m
//
// The network files themselves never live in the repository; FindNetworkFile
// looks for them in the folders listed there.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/label_set.h"

namespace semrec {

inline constexpr int kModelDescriptionVersion = 1;

// Order of the colour channels the network expects in its input planes.
enum class ChannelOrder { kBgr, kRgb };

// One output channel of the network and where its probability goes.
struct NetworkClass {
  std::string name;                                 // as the network's training set calls it
  ExternalTarget target = ExternalTarget::kIgnore;  // a semrec label, sky, or ignored
  std::string label;                                // the label name when target == kLabel
  bool operator==(const NetworkClass& other) const = default;
};

struct ModelDescription {
  // Free-form name for logs.
  std::string name;
  // ONNX file name; relative names are looked up by FindNetworkFile.
  std::string network;
  // Network input size in pixels; the image is resized to it.
  int input_width = 0;
  int input_height = 0;
  // Colour order of the input planes.
  ChannelOrder channel_order = ChannelOrder::kBgr;
  // Per input plane (in channel_order): value = ((x - mean) / stddev) * scale,
  // x the 8-bit sample in 0..255. ESPNet: scale = 1/255.
  std::array<double, 3> mean{0, 0, 0};
  std::array<double, 3> stddev{1, 1, 1};
  double scale = 1.0;
  // True when the network outputs logits (softmax applied by semrec); false
  // when it outputs probabilities already.
  bool outputs_logits = true;
  // The output channels, in order.
  std::vector<NetworkClass> classes;
  // Occupied semrec label names (label 0 "free" is implicit); default the
  // urban set ground, building, vegetation, clutter.
  std::vector<std::string> labels;

  ModelDescription();
  bool operator==(const ModelDescription& other) const = default;

  // False with the reason (field, value, rule) in *why: empty network name,
  // non-positive input size, stddev <= 0 or non-finite numbers, no classes,
  // duplicate class or label names, a class whose label is not in `labels`,
  // all classes ignored.
  bool Check(std::string* why) const;

  // The label set: `labels` (colours of the urban set where the names match,
  // grey otherwise) and an external list mapping class name / channel index to
  // its target.
  LabelSet ToLabelSet() const;
  // The score-map channels semrec writes: "sky", then the occupied labels.
  std::vector<std::string> ScoreChannels() const;
};

// Reads and checks a description. IoError: cannot read; FormatError naming
// the file, the key and the value: not JSON, missing or mistyped key, wrong
// array size, unknown channel order or target, a failed Check().
ModelDescription ReadModelDescription(const std::filesystem::path& path);

// Writes atomically (pretty JSON). ValueError when Check() fails.
void WriteModelDescription(const std::filesystem::path& path, const ModelDescription& model);

// The ONNX file of `model`. An absolute `network` is used as it is; else the
// first folder of: `model_dir` (when non-empty: the only one tried), env
// SEMREC_MODELS, the folder of `description_path`, $SEMREC_SHARED_DATA/models.
// IoError naming the file and every folder tried when none has it.
std::filesystem::path FindNetworkFile(const ModelDescription& model,
                                      const std::filesystem::path& description_path,
                                      const std::filesystem::path& model_dir);

}  // namespace semrec
