// What one view says about the scene, per pixel, in the form the data terms
// consume: a depth (0 = none), a weight, the class costs of every label and
// the sky cost. Built once per view from its depth, confidence and score maps.
//
//   ViewEvidence ev = PrepareViewEvidence(dataset, dataset.views[3], options);
//   float d = ev.depth[y * ev.width + x];                    // metres along z, 0 = none
//   float sigma_building = ev.ClassCost(x, y, 2);            // σ of label 2
//
// Class costs (docs/dataterms.md): the score map holds per-class
// probabilities; channels map to labels by label name, by the label set's
// external mapping, or to sky ("sky" by default); ignored classes are dropped
// and the rest renormalized. p_label = Σ of its channels' probabilities;
// σ_i = min(−log p_i, clamp) for occupied labels i ≥ 1, and σ_0 (free space)
// = min_i σ_i + free_class_cost_mix · (mean_i σ_i − min_i σ_i): any mix above 0
// makes the class layer favour occupied over free behind the surface.
// A pixel whose most likely class is sky gets sky_cost = γ·min(0, σ_sky −
// min_{i≠sky} σ_i) (≤ 0), applied to free space along its whole ray.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dataterms/dataterm_options.h"
#include "engine/dataset/dataset.h"
#include "engine/image/image.h"

namespace semrec {

struct ViewEvidenceStats {
  std::int64_t pixels = 0;
  std::int64_t valid_depth = 0;
  std::int64_t missing_depth = 0;  // 0 in the map (no measurement)
  std::int64_t beyond_max = 0;     // deeper than max_depth_m: skipped
  std::int64_t sky = 0;            // most likely class is sky
  ViewEvidenceStats& operator+=(const ViewEvidenceStats& o);
};

struct ViewEvidence {
  int width = 0;
  int height = 0;
  int num_labels = 0;              // L + 1; class_cost has this many per pixel
  std::vector<float> depth;        // width*height, metres (z), 0 = none
  std::vector<float> weight;       // width*height, confidence weight in [0, ∞)
  std::vector<float> class_cost;   // width*height*num_labels, empty without scores
  std::vector<float> sky_cost;     // width*height, <= 0, empty without scores
  ViewEvidenceStats stats;
  // The view's clearance (DataTermOptions::near_free_fraction): camera
  // depths below near_free_depth (metres, 0 = none) are free space, rewarded
  // by camera_free_weight · β · near_free_weight (the median confidence of
  // the measured pixels).
  float near_free_depth = 0;
  float near_free_weight = 0;

  bool has_classes() const { return !class_cost.empty(); }
  float ClassCost(int x, int y, int label) const {
    return class_cost[(static_cast<size_t>(y) * width + x) * num_labels + label];
  }
};

// The decoded maps of one view: what PrepareViewEvidence reads from the
// view's files, or what a caller hands over from memory (a network or a
// stereo run in the same process, a benchmark that leaves decoding out).
// Each *_source names its map in messages (a path, or the caller's name).
struct ViewMaps {
  FloatImage depth;       // one channel, metres along z; 0 = no depth
  FloatImage confidence;  // one channel, >= 0; empty = every pixel weighs 1
  FloatImage scores;      // one channel per class, named; empty without scores
  std::string depth_source, confidence_source, scores_source;
};

// Reads the maps that `options` uses from the view's files: the depth; the
// confidence with use_confidence; the scores for the semantic term. Throws
// ValueError naming the view when a needed map has no file, and the readers'
// IoError/FormatError/ValueError naming the file.
ViewMaps ReadViewMaps(const View& view, const DataTermOptions& options);

// Turns decoded maps into evidence. Checks what the map readers check (depth
// and confidence one channel, finite and >= 0; scores probabilities, their
// channel names neither empty nor repeated) and that every map has the
// camera's size and as many values as its size and channels need; throws
// ValueError naming the map's source and the pixel, the sizes, or the
// channel. A map with none of its fields set is absent.
ViewEvidence MakeViewEvidence(const Dataset& dataset, const View& view, const ViewMaps& maps,
                              const DataTermOptions& options);
// The same, moving the depth and confidence values out of `maps`.
ViewEvidence MakeViewEvidence(const Dataset& dataset, const View& view, ViewMaps&& maps,
                              const DataTermOptions& options);

// MakeViewEvidence(dataset, view, ReadViewMaps(view, options), options).
ViewEvidence PrepareViewEvidence(const Dataset& dataset, const View& view,
                                 const DataTermOptions& options);

// Where the data terms get view `view_index`'s maps (dataset order) instead of
// reading its files; called from several threads at once. Empty = the files.
using ViewMapSource = std::function<std::shared_ptr<const ViewMaps>(int view_index)>;

// View vi's evidence: from maps(vi) when the source is set, else from its
// files (PrepareViewEvidence). Throws ValueError when the source gives none.
ViewEvidence EvidenceOf(const Dataset& dataset, int vi, const DataTermOptions& options,
                        const ViewMapSource& maps);

// Which label each score channel feeds: a label index, kSkyChannel or
// kIgnoredChannel. Throws ValueError naming `source` and the channel.
inline constexpr int kSkyChannel = -1;
inline constexpr int kIgnoredChannel = -2;
std::vector<int> MapScoreChannels(const std::vector<std::string>& channels,
                                  const LabelSet& labels, const std::string& source);

}  // namespace semrec
