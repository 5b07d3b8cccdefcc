// From a network's per-class output to the score maps the data terms read:
// softmax, resizing to the image, and the mapping of external classes
// (network outputs, another tool's label ids) to semrec's channels "sky" and
// the occupied label names (docs/formats.md, "scores"; dataterms/view_evidence).
//
//   FloatImage probs = LogitsToProbabilities(logits, image_w, image_h);  // channels = classes
//   LabelSet map = model.ToLabelSet();            // class name -> label / sky / ignore
//   FloatImage scores = MapToSemrecScores(probs, map, "0001.png");  // sky ground building ...
//   FloatImage from_png = ScoresFromLabelImage(ReadLabelPng("l.png"), map, 0.9, "l.png");
#pragma once

#include <string>
#include <vector>

#include "engine/core/label_set.h"
#include "engine/image/image.h"

namespace semrec {

// Per pixel softmax over the channels (max subtracted first, so large logits
// do not overflow). Channel names are kept. ValueError for a non-finite value.
FloatImage Softmax(const FloatImage& logits);

// Resizes every channel to width x height: bilinear (pixel centres aligned,
// OpenCV INTER_LINEAR) when enlarging, area averaging when shrinking, a copy
// at the same size. Applied to probabilities, every output pixel is a convex
// combination of input pixels, so it still sums to 1.
FloatImage ResizeScores(const FloatImage& scores, int width, int height);

// Softmax at the network's resolution, then ResizeScores. Probabilities, not
// logits, are interpolated: between two confident pixels of classes A and B
// the result is a mixture of A and B, whereas interpolated logits can hand a
// third class (with mid-range logits at both) most of the mass.
FloatImage LogitsToProbabilities(const FloatImage& logits, int width, int height);

// The semrec channels of a label set: "sky", then its occupied label names.
std::vector<std::string> SemrecScoreChannels(const LabelSet& labels);

// Sums the per-class probabilities per semrec channel. Each input channel is
// resolved by name: `mapping`'s external list first, then a label name of
// `mapping` ("free" counts as sky), then "sky"/"Sky". Ignored classes are
// dropped and each pixel is renormalised to sum 1; a pixel whose whole mass
// is ignored (or zero) becomes all zeros (no evidence for the data term).
// ValueError naming `source` for an unresolvable channel or a negative or
// non-finite value.
FloatImage MapToSemrecScores(const FloatImage& class_probs, const LabelSet& mapping,
                             const std::string& source);

// Scores from a label image of another tool: the id's channel gets
// `confidence`, every other channel (1 - confidence) / (channels - 1);
// ignored ids give all zeros. Ids resolve through `mapping`'s external list
// by id; when that list is empty, an id is a semrec label (0 = sky / free).
// ValueError naming `source`, the pixel and the id for an unmapped id, or for
// a confidence outside (1 / channels, 1].
FloatImage ScoresFromLabelImage(const LabelImage& labels, const LabelSet& mapping,
                                double confidence, const std::string& source);

}  // namespace semrec
