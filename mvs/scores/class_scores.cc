#include "mvs/scores/class_scores.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/errors.h"

namespace semrec {
namespace {

// Output channel of an external target: 0 = sky, l = occupied label l, -1 = ignored.
int ChannelOf(const ExternalClass& e) {
  switch (e.target) {
    case ExternalTarget::kSky: return 0;
    case ExternalTarget::kIgnore: return -1;
    case ExternalTarget::kLabel: return e.label;  // label 0 (free) is sky-like: channel 0
  }
  return -1;
}

int ResolveChannel(const std::string& name, const LabelSet& mapping, const std::string& source) {
  if (auto e = mapping.ResolveExternal(name)) return ChannelOf(*e);
  const int label = mapping.Find(name);
  if (label >= 0) return label;
  if (name == "sky" || name == "Sky") return 0;
  throw ValueError(fmt::format(
      "{}: class '{}' is neither mapped in the label set's 'external' list nor a label name",
      source, name));
}

}  // namespace

FloatImage Softmax(const FloatImage& logits) {
  FloatImage out = logits;
  const size_t c = static_cast<size_t>(logits.channels());
  if (c == 0) return out;
  const size_t pixels = logits.data.size() / c;
  for (size_t i = 0; i < pixels; ++i) {
    float* v = &out.data[i * c];
    float m = v[0];
    for (size_t k = 0; k < c; ++k) {
      if (!std::isfinite(v[k]))
        throw ValueError(fmt::format("softmax: pixel ({}, {}) channel '{}' = {} is not finite",
                                     i % logits.width, i / logits.width,
                                     logits.channel_names[k], v[k]));
      m = std::max(m, v[k]);
    }
    double sum = 0.0;
    for (size_t k = 0; k < c; ++k) {
      v[k] = std::exp(v[k] - m);
      sum += v[k];
    }
    const float inv = static_cast<float>(1.0 / sum);
    for (size_t k = 0; k < c; ++k) v[k] *= inv;
  }
  return out;
}

FloatImage ResizeScores(const FloatImage& scores, int width, int height) {
  if (width <= 0 || height <= 0)
    throw ValueError(fmt::format("resize scores: target size {}x{} must be positive", width,
                                 height));
  if (scores.width == width && scores.height == height) return scores;
  if (scores.empty()) throw ValueError("resize scores: the score map is empty");
  const int c = scores.channels();
  const bool shrink = width <= scores.width && height <= scores.height;
  const int interp = shrink ? cv::INTER_AREA : cv::INTER_LINEAR;
  FloatImage out(width, height, scores.channel_names);
  cv::Mat plane(scores.height, scores.width, CV_32F);
  cv::Mat resized;
  for (int k = 0; k < c; ++k) {
    for (int y = 0; y < scores.height; ++y) {
      float* row = plane.ptr<float>(y);
      for (int x = 0; x < scores.width; ++x) row[x] = scores.at(x, y, k);
    }
    cv::resize(plane, resized, cv::Size(width, height), 0, 0, interp);
    for (int y = 0; y < height; ++y) {
      const float* row = resized.ptr<float>(y);
      for (int x = 0; x < width; ++x) out.at(x, y, k) = row[x];
    }
  }
  return out;
}

FloatImage LogitsToProbabilities(const FloatImage& logits, int width, int height) {
  return ResizeScores(Softmax(logits), width, height);
}

std::vector<std::string> SemrecScoreChannels(const LabelSet& labels) {
  std::vector<std::string> names = {"sky"};
  for (int l = 1; l < labels.size(); ++l) names.push_back(labels[l].name);
  return names;
}

FloatImage MapToSemrecScores(const FloatImage& class_probs, const LabelSet& mapping,
                             const std::string& source) {
  const int in_c = class_probs.channels();
  std::vector<int> target(static_cast<size_t>(in_c));
  for (int k = 0; k < in_c; ++k)
    target[k] = ResolveChannel(class_probs.channel_names[k], mapping, source);
  FloatImage out(class_probs.width, class_probs.height, SemrecScoreChannels(mapping));
  const size_t out_c = static_cast<size_t>(out.channels());
  const size_t pixels = static_cast<size_t>(class_probs.width) * class_probs.height;
  std::vector<double> sum(out_c);
  for (size_t i = 0; i < pixels; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    double total = 0.0;
    for (int k = 0; k < in_c; ++k) {
      const float v = class_probs.data[i * in_c + k];
      if (!std::isfinite(v) || v < 0)
        throw ValueError(fmt::format("{}: pixel ({}, {}) class '{}' = {} is not a probability",
                                     source, i % class_probs.width, i / class_probs.width,
                                     class_probs.channel_names[k], v));
      if (target[k] < 0) continue;
      sum[target[k]] += v;
      total += v;
    }
    if (!(total > 1e-30)) continue;  // all mass ignored: no evidence
    for (size_t c = 0; c < out_c; ++c) out.data[i * out_c + c] = static_cast<float>(sum[c] / total);
  }
  return out;
}

FloatImage ScoresFromLabelImage(const LabelImage& labels, const LabelSet& mapping,
                                double confidence, const std::string& source) {
  const std::vector<std::string> names = SemrecScoreChannels(mapping);
  const int out_c = static_cast<int>(names.size());
  if (!(confidence > 1.0 / out_c && confidence <= 1.0))
    throw ValueError(fmt::format("{}: label confidence {} is outside (1/{}, 1]", source,
                                 confidence, out_c));
  const float other = out_c > 1 ? static_cast<float>((1.0 - confidence) / (out_c - 1)) : 0.0f;
  // Lookup table id -> channel (-1 ignored, -2 unmapped), built once.
  std::vector<int> lut;
  for (std::uint16_t id : labels.data)
    if (id >= lut.size()) lut.resize(static_cast<size_t>(id) + 1, -3);
  for (size_t id = 0; id < lut.size(); ++id) {
    if (mapping.external().empty()) {
      lut[id] = static_cast<int>(id) < mapping.size() ? static_cast<int>(id) : -2;
    } else if (auto e = mapping.ResolveExternal(static_cast<int>(id))) {
      lut[id] = ChannelOf(*e);
    } else {
      lut[id] = -2;
    }
  }
  FloatImage out(labels.width, labels.height, names);
  for (int y = 0; y < labels.height; ++y) {
    for (int x = 0; x < labels.width; ++x) {
      const int id = labels.at(x, y);
      const int c = lut[static_cast<size_t>(id)];
      if (c == -1) continue;
      if (c < 0)
        throw ValueError(fmt::format("{}: pixel ({}, {}) has label id {}, which the mapping does "
                                     "not list",
                                     source, x, y, id));
      for (int k = 0; k < out_c; ++k)
        out.at(x, y, k) = k == c ? static_cast<float>(confidence) : other;
    }
  }
  return out;
}

}  // namespace semrec
