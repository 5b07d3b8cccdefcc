#include "dataterms/view_evidence.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/image/exr_io.h"
#include "engine/image/map_io.h"

namespace semrec {

ViewEvidenceStats& ViewEvidenceStats::operator+=(const ViewEvidenceStats& o) {
  pixels += o.pixels;
  valid_depth += o.valid_depth;
  missing_depth += o.missing_depth;
  beyond_max += o.beyond_max;
  sky += o.sky;
  return *this;
}

std::vector<int> MapScoreChannels(const std::vector<std::string>& channels,
                                  const LabelSet& labels, const std::string& source) {
  std::vector<int> map;
  map.reserve(channels.size());
  for (const std::string& name : channels) {
    if (auto ext = labels.ResolveExternal(name)) {
      switch (ext->target) {
        case ExternalTarget::kLabel: map.push_back(ext->label); break;
        case ExternalTarget::kSky: map.push_back(kSkyChannel); break;
        case ExternalTarget::kIgnore: map.push_back(kIgnoredChannel); break;
      }
      continue;
    }
    const int label = labels.Find(name);
    if (label == 0) {
      // "free" as a class is sky-like evidence only along the ray; treat as sky.
      map.push_back(kSkyChannel);
    } else if (label > 0) {
      map.push_back(label);
    } else if (name == "sky" || name == "Sky") {
      map.push_back(kSkyChannel);
    } else {
      throw ValueError(fmt::format(
          "{}: score channel '{}' is neither a label of the label set nor mapped in its "
          "'external' list (add {{\"name\": \"{}\", \"to\": \"<label>|sky|ignore\"}})",
          source, name, name));
    }
  }
  return map;
}

namespace {

void CheckSize(const FloatImage& map, const Camera& cam, const std::filesystem::path& path) {
  if (map.width != cam.width || map.height != cam.height)
    throw ValueError(fmt::format("{}: map is {}x{} but the view's camera is {}x{}", path.string(),
                                 map.width, map.height, cam.width, cam.height));
}

// Per pixel: channel probabilities summed per label, renormalized, σ = −log p
// clamped. In float (logf): the costs are stored as float anyway (preparing
// the demo's 24 views on one thread, reading included: 377 ms with double
// logarithms, 343 ms with these; measured once with a scratch timer).
void FillClassCosts(const FloatImage& scores, const std::vector<int>& channel_map, int num_labels,
                    const DataTermOptions& options, const std::filesystem::path& path,
                    ViewEvidence* ev) {
  const size_t pixels = static_cast<size_t>(ev->width) * ev->height;
  ev->class_cost.assign(pixels * num_labels, 0.0f);
  ev->sky_cost.assign(pixels, 0.0f);
  const int channels = scores.channels();
  std::vector<float> p(num_labels);
  const float clamp = static_cast<float>(options.class_cost_clamp);
  const float mix = static_cast<float>(options.free_class_cost_mix);
  const float sky_weight = static_cast<float>(options.sky_weight);
  const auto cost = [clamp](float q) { return q > 0 ? std::min(-std::log(q), clamp) : clamp; };
  for (size_t i = 0; i < pixels; ++i) {
    std::fill(p.begin(), p.end(), 0.0f);
    float sky = 0.0f, total = 0.0f;
    const float* in = &scores.data[i * channels];
    for (int c = 0; c < channels; ++c) {
      const float v = in[c];
      if (!std::isfinite(v) || v < 0) {
        throw ValueError(fmt::format("{}: pixel ({}, {}) channel '{}' = {} is not a probability",
                                     path.string(), i % ev->width, i / ev->width,
                                     scores.channel_names[c], v));
      }
      const int target = channel_map[c];
      if (target == kIgnoredChannel) continue;
      total += v;
      if (target == kSkyChannel) {
        sky += v;
      } else {
        p[target] += v;
      }
    }
    float* sigma = &ev->class_cost[i * num_labels];
    if (total <= 0) continue;  // all mass on ignored classes: no class evidence
    const float inv_total = 1.0f / total;
    float sum_occupied = 0.0f, min_occupied = std::numeric_limits<float>::infinity();
    float best_occupied_p = 0.0f;
    for (int l = 1; l < num_labels; ++l) {
      const float pl = p[l] * inv_total;
      const float s = cost(pl);
      sigma[l] = s;
      sum_occupied += s;
      min_occupied = std::min(min_occupied, s);
      best_occupied_p = std::max(best_occupied_p, pl);
    }
    if (num_labels > 1) {
      const float mean = sum_occupied / static_cast<float>(num_labels - 1);
      sigma[0] = min_occupied + mix * (mean - min_occupied);
    }
    const float p_sky = sky * inv_total;
    if (p_sky > best_occupied_p) {
      ev->sky_cost[i] = sky_weight * std::min(0.0f, cost(p_sky) - min_occupied);
      ++ev->stats.sky;
    }
  }
}

}  // namespace

ViewEvidence PrepareViewEvidence(const Dataset& dataset, const View& view,
                                 const DataTermOptions& options) {
  const Camera& cam = dataset.CameraOf(view);
  ViewEvidence ev;
  ev.width = cam.width;
  ev.height = cam.height;
  ev.num_labels = dataset.labels.size();
  const size_t pixels = static_cast<size_t>(cam.width) * cam.height;
  ev.stats.pixels = static_cast<std::int64_t>(pixels);

  if (view.depth_path.empty())
    throw ValueError(fmt::format("view '{}' has no depth map", view.name));
  FloatImage depth = ReadDepthMap(view.depth_path);
  CheckSize(depth, cam, view.depth_path);
  ev.depth = std::move(depth.data);
  for (float& d : ev.depth) {
    if (!(d > 0)) {  // 0 (the map readers reject NaN and negatives)
      ++ev.stats.missing_depth;
      d = 0;
    } else if (d > options.max_depth_m) {
      ++ev.stats.beyond_max;
      d = 0;
    } else {
      ++ev.stats.valid_depth;
    }
  }

  ev.weight.assign(pixels, 1.0f);
  if (options.use_confidence && !view.confidence_path.empty()) {
    FloatImage confidence = ReadConfidenceMap(view.confidence_path);
    CheckSize(confidence, cam, view.confidence_path);
    ev.weight = std::move(confidence.data);
  }

  if (options.kind == DataTermKind::kSemantic) {
    if (view.scores_path.empty())
      throw ValueError(fmt::format(
          "view '{}' has no class score map, which the semantic data term needs", view.name));
    FloatImage scores = ReadExr(view.scores_path);
    CheckSize(scores, cam, view.scores_path);
    const std::vector<int> channel_map =
        MapScoreChannels(scores.channel_names, dataset.labels, view.scores_path.string());
    FillClassCosts(scores, channel_map, ev.num_labels, options, view.scores_path, &ev);
  }
  return ev;
}

}  // namespace semrec
