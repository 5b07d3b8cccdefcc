#include "dataterms/view_evidence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

// A map of another size than the view's camera.
void CheckSize(const FloatImage& map, const Camera& cam, const std::string& source) {
  if (map.width != cam.width || map.height != cam.height)
    throw ValueError(fmt::format("{}: map is {}x{} but the view's camera is {}x{}", source,
                                 map.width, map.height, cam.width, cam.height));
}

// No map at all: nothing set (a map with some of its fields set is checked).
bool Absent(const FloatImage& map) {
  return map.width == 0 && map.height == 0 && map.data.empty() && map.channel_names.empty();
}

// −ln q for q in (0, 1] (float; finite q > 0 only): q = m·2^e with m in
// [√½, √2), ln m = 2·atanh(s) with s = (m − 1)/(m + 1), |s| ≤ 0.172, summed to
// s⁹ (the next term is below 1e-9). Written without branches or calls so
// that the loop over a view's probabilities vectorises (libm's logf is a call
// per value: 12 % of preparing the demo's views, perf, 21 Dec). Every float q
// in [e^-4, 1] (below, the clamp decides) is within 2.51 float spacings of
// −ln q, libm's logf within 0.79 (measured over all of them; test
// ViewEvidence.ClassCostsMatchTheLogarithm); the same on every thread.
inline float NegLog(float q) {
  std::uint32_t bits;
  std::memcpy(&bits, &q, sizeof bits);
  int e = static_cast<int>(bits >> 23) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;  // m in [1, 2)
  float m;
  std::memcpy(&m, &bits, sizeof m);
  const bool high = m > 1.41421356f;
  m = high ? 0.5f * m : m;
  e += high ? 1 : 0;
  const float s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
  const float series = s * (2.0f + s2 * (2.0f / 3 + s2 * (2.0f / 5 + s2 * (2.0f / 7 + s2 * (2.0f / 9)))));
  return -(static_cast<float>(e) * 0.693147181f + series);
}

// Per pixel: channel probabilities summed per label, renormalized, σ = −log p
// clamped (docs/dataterms.md). Three passes over the view: the probabilities
// per pixel, their logarithms over the whole view at once (NegLog, a
// vectorised loop), then free space's cost and the sky cost per pixel.
void FillClassCosts(const FloatImage& scores, const std::vector<int>& channel_map, int num_labels,
                    const DataTermOptions& options, const std::string& source, ViewEvidence* ev) {
  const size_t pixels = static_cast<size_t>(ev->width) * ev->height;
  const int channels = scores.channels();
  // Every value must be a probability: one flag over the map, the message from a second look.
  const float* data = scores.data.data();
  const size_t count = scores.data.size();
  int bad = 0;  // an int, not a bool, so that the loop vectorises
  for (size_t k = 0; k < count; ++k)
    bad |= static_cast<int>(!(data[k] >= 0.0f)) | static_cast<int>(!(data[k] <= std::numeric_limits<float>::max()));
  if (bad != 0) {
    for (size_t k = 0; k < scores.data.size(); ++k) {
      const float v = scores.data[k];
      if (std::isfinite(v) && v >= 0) continue;
      const size_t i = k / channels;
      throw ValueError(fmt::format("{}: pixel ({}, {}) channel '{}' = {} is not a probability",
                                   source, i % ev->width, i / ev->width,
                                   scores.channel_names[k % channels], v));
    }
  }
  // Pass 1: q[l] = p_l for the occupied labels and q[0] = p_sky, per pixel
  // (1 where the pixel has no class mass: −ln 1 = 0, so its costs, and its
  // free cost from them, are 0 without a case of their own, and sky does not
  // win there). Each label's channels are listed once per view (sky's under
  // label 0), so a pixel sums them in registers, in channel order; the total
  // runs over the kept channels in channel order too.
  const int n = num_labels;
  std::vector<int> first(static_cast<size_t>(n) + 1, 0), listed;
  for (int l = 0; l < n; ++l) {
    first[l] = static_cast<int>(listed.size());
    for (int c = 0; c < channels; ++c)
      if (channel_map[c] == (l == 0 ? kSkyChannel : l)) listed.push_back(c);
  }
  first[n] = static_cast<int>(listed.size());
  std::vector<float> keep(static_cast<size_t>(channels));
  for (int c = 0; c < channels; ++c) keep[c] = channel_map[c] == kIgnoredChannel ? 0.0f : 1.0f;
  ev->class_cost.resize(pixels * n);
  ev->sky_cost.assign(pixels, 0.0f);
  std::vector<std::uint8_t> sky_wins(pixels, 0);
  for (size_t i = 0; i < pixels; ++i) {
    const float* in = &scores.data[i * channels];
    float total = 0.0f;
    for (int c = 0; c < channels; ++c) total += keep[c] * in[c];
    float* q = &ev->class_cost[i * n];
    if (total <= 0) {  // all mass on ignored classes: no class evidence
      std::fill(q, q + n, 1.0f);
      continue;
    }
    const float inv_total = 1.0f / total;
    float best_occupied_p = 0.0f;
    for (int l = 0; l < n; ++l) {
      float p = 0.0f;
      for (int k = first[l]; k < first[l + 1]; ++k) p += in[listed[k]];
      q[l] = p * inv_total;
      if (l > 0) best_occupied_p = std::max(best_occupied_p, q[l]);
    }
    sky_wins[i] = q[0] > best_occupied_p;
  }
  // Pass 2: costs min(−log q, clamp); q = 0 costs the clamp.
  const float clamp = static_cast<float>(options.class_cost_clamp);
  float* q = ev->class_cost.data();
  const size_t values = pixels * n;
  for (size_t k = 0; k < values; ++k) {
    const float v = q[k];
    const float c = NegLog(v > 0.0f ? v : 1.0f);
    q[k] = v > 0.0f ? std::min(c, clamp) : clamp;
  }
  // Pass 3: σ_0 from the occupied costs, and the sky cost from q[0]'s.
  const float mix = static_cast<float>(options.free_class_cost_mix);
  const float sky_weight = static_cast<float>(options.sky_weight);
  for (size_t i = 0; i < pixels; ++i) {
    float* sigma = &ev->class_cost[i * n];
    const float sky_cost = sigma[0];
    float sum_occupied = 0.0f, min_occupied = std::numeric_limits<float>::infinity();
    for (int l = 1; l < n; ++l) {
      sum_occupied += sigma[l];
      min_occupied = std::min(min_occupied, sigma[l]);
    }
    if (n > 1) {
      const float mean = sum_occupied / static_cast<float>(n - 1);
      sigma[0] = min_occupied + mix * (mean - min_occupied);
    } else {
      sigma[0] = 0.0f;
    }
    if (sky_wins[i]) {
      ev->sky_cost[i] = sky_weight * std::min(0.0f, sky_cost - min_occupied);
      ++ev->stats.sky;
    }
  }
}

// near_free_depth = fraction · the percentile of the measured depths,
// near_free_weight = the median weight of the measured pixels (an unmeasured
// pixel is taken to be as sure as a typical measurement of its view, not
// surer). Selection rather than a sort: the same values whatever the order.
void SetNearFreeSpace(const DataTermOptions& options, ViewEvidence* ev) {
  if (options.near_free_fraction <= 0) return;
  std::vector<float> depths, weights;
  depths.reserve(static_cast<size_t>(ev->stats.valid_depth));
  weights.reserve(static_cast<size_t>(ev->stats.valid_depth));
  for (size_t p = 0; p < ev->depth.size(); ++p)
    if (ev->depth[p] > 0 && ev->weight[p] > 0) {
      depths.push_back(ev->depth[p]);
      weights.push_back(ev->weight[p]);
    }
  if (depths.empty()) return;
  const size_t k = std::min(depths.size() - 1,
                            static_cast<size_t>(options.near_free_percentile / 100.0 *
                                                static_cast<double>(depths.size() - 1)));
  std::nth_element(depths.begin(), depths.begin() + k, depths.end());
  std::nth_element(weights.begin(), weights.begin() + weights.size() / 2, weights.end());
  ev->near_free_depth = static_cast<float>(options.near_free_fraction * depths[k]);
  ev->near_free_weight = weights[weights.size() / 2];
}

}  // namespace

ViewMaps ReadViewMaps(const View& view, const DataTermOptions& options) {
  ViewMaps maps;
  if (view.depth_path.empty()) throw ValueError(fmt::format("view '{}' has no depth map", view.name));
  maps.depth = ReadDepthMap(view.depth_path);
  maps.depth_source = view.depth_path.string();
  if (options.use_confidence && !view.confidence_path.empty()) {
    maps.confidence = ReadConfidenceMap(view.confidence_path);
    maps.confidence_source = view.confidence_path.string();
  }
  if (options.kind == DataTermKind::kSemantic) {
    if (view.scores_path.empty())
      throw ValueError(fmt::format(
          "view '{}' has no class score map, which the semantic data term needs", view.name));
    maps.scores = ReadExr(view.scores_path);
    maps.scores_source = view.scores_path.string();
  }
  return maps;
}

namespace {

// MakeViewEvidence; with `owned` (the same maps, the caller's to give up) the
// depth and confidence values are moved rather than copied. `read` maps come
// from the map readers, which checked their shape and values already.
ViewEvidence Make(const Dataset& dataset, const View& view, const ViewMaps& maps, ViewMaps* owned, bool read,
                  const DataTermOptions& options) {
  const Camera& cam = dataset.CameraOf(view);
  ViewEvidence ev;
  ev.width = cam.width;
  ev.height = cam.height;
  ev.num_labels = dataset.labels.size();
  const size_t pixels = static_cast<size_t>(cam.width) * cam.height;
  ev.stats.pixels = static_cast<std::int64_t>(pixels);

  auto source = [&](const std::string& s, const char* what) {
    return s.empty() ? fmt::format("view '{}' {} map", view.name, what) : s;
  };
  // A one-channel map's values once it passes the checks, moved out of
  // `owned` when the caller gave them up.
  using Check = void (*)(const FloatImage&, const std::string&);
  auto values = [&](const FloatImage& map, FloatImage* mine, const char* what, const std::string& named,
                    Check check) {
    const std::string where = source(named, what);
    if (!read) check(map, where);
    CheckSize(map, cam, where);
    if (mine) return std::vector<float>(std::move(mine->data));
    return map.data;
  };
  ev.depth = values(maps.depth, owned ? &owned->depth : nullptr, "depth", maps.depth_source, CheckDepthMap);
  for (float& d : ev.depth) {
    if (!(d > 0)) {  // 0: no measurement (negatives and NaN were refused above)
      ++ev.stats.missing_depth;
      d = 0;
    } else if (d > options.max_depth_m) {
      ++ev.stats.beyond_max;
      d = 0;
    } else {
      ++ev.stats.valid_depth;
    }
  }

  if (options.use_confidence && !Absent(maps.confidence)) {
    ev.weight = values(maps.confidence, owned ? &owned->confidence : nullptr, "confidence",
                       maps.confidence_source, CheckConfidenceMap);
  } else {
    ev.weight.assign(pixels, 1.0f);
  }

  SetNearFreeSpace(options, &ev);

  if (options.kind == DataTermKind::kSemantic) {
    if (Absent(maps.scores))
      throw ValueError(fmt::format(
          "view '{}' has no class score map, which the semantic data term needs", view.name));
    const std::string scores_source = source(maps.scores_source, "score");
    if (!read) CheckScoreMap(maps.scores, scores_source);
    CheckSize(maps.scores, cam, scores_source);
    const std::vector<int> channel_map =
        MapScoreChannels(maps.scores.channel_names, dataset.labels, scores_source);
    FillClassCosts(maps.scores, channel_map, ev.num_labels, options, scores_source, &ev);
  }
  return ev;
}

}  // namespace

ViewEvidence MakeViewEvidence(const Dataset& dataset, const View& view, const ViewMaps& maps,
                              const DataTermOptions& options) {
  return Make(dataset, view, maps, nullptr, false, options);
}

ViewEvidence MakeViewEvidence(const Dataset& dataset, const View& view, ViewMaps&& maps,
                              const DataTermOptions& options) {
  return Make(dataset, view, maps, &maps, false, options);
}

ViewEvidence PrepareViewEvidence(const Dataset& dataset, const View& view,
                                 const DataTermOptions& options) {
  ViewMaps maps = ReadViewMaps(view, options);
  return Make(dataset, view, maps, &maps, true, options);
}

ViewEvidence EvidenceOf(const Dataset& dataset, int vi, const DataTermOptions& options,
                        const ViewMapSource& maps) {
  const View& view = dataset.views[vi];
  if (!maps) return PrepareViewEvidence(dataset, view, options);
  const std::shared_ptr<const ViewMaps> given = maps(vi);
  if (!given) throw ValueError(fmt::format("view '{}': the map source gave no maps", view.name));
  return MakeViewEvidence(dataset, view, *given, options);
}

}  // namespace semrec
