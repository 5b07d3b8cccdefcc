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
#include <string>
#include <vector>

#include "dataterms/dataterm_options.h"
#include "engine/dataset/dataset.h"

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

// Loads the view's maps and turns them into evidence. Throws ValueError/
// FormatError naming the file when a map's size differs from the camera's, a
// score channel maps to nothing, or the semantic term has no score map.
ViewEvidence PrepareViewEvidence(const Dataset& dataset, const View& view,
                                 const DataTermOptions& options);

// Which label each score channel feeds: a label index, kSkyChannel or
// kIgnoredChannel. Throws ValueError naming `source` and the channel.
inline constexpr int kSkyChannel = -1;
inline constexpr int kIgnoredChannel = -2;
std::vector<int> MapScoreChannels(const std::vector<std::string>& channels,
                                  const LabelSet& labels, const std::string& source);

}  // namespace semrec
