// semrec's own feature matcher for COLMAP's SIFT features: exact nearest
// neighbours and a seeded RANSAC, so that the same features always give the
// same matches, whatever the thread count. COLMAP 3.8's CPU matcher gives
// other matches on every run, even on one thread (docs/reliability.md,
// "Reproducible SfM").
//
// Matching follows COLMAP's CPU matcher: descriptors are the database's bytes
// (COLMAP's unit-length SIFT vectors × 512); the distance of two is the angle
// acos(a·b / 512²); a match is the nearest neighbour of a keypoint when that
// angle is at most `max_distance_rad` and less than `max_ratio` × the second
// nearest's (Lowe's ratio test), kept when it is also the nearest in the
// other direction (`cross_check`). The dot products of bytes are integers
// below 2^24, exact in float, so block order and SIMD change nothing.
// Verification: a fundamental matrix by OpenCV's RANSAC (fixed seed) with an
// epipolar distance of `max_error_px` (COLMAP thresholds the Sampson error
// instead, and also tries E and H; its min_inlier_ratio is not applied); a
// pair keeps its inliers when they are at least `min_inliers`. Pairs run in
// parallel on semrec's threads (`semrec --threads`), not COLMAP's.
//
//   std::vector<ImageFeatures> f = ...;                   // ColmapDatabase::Features, name order
//   auto pairs = SequentialPairs(f.size(), 10);           // or ExhaustivePairs
//   std::vector<PairMatches> m = MatchImagePairs(f, pairs, ExactMatchOptions{});
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "mvs/sfm/colmap_database.h"

namespace semrec {

struct ExactMatchOptions {
  // Lowe's ratio test: nearest angle < max_ratio × second nearest (in (0, 1]).
  double max_ratio = 0.8;
  // Largest descriptor angle of a match, radians (in (0, π/2]).
  double max_distance_rad = 0.7;
  // Keep a match only when it is the nearest neighbour both ways.
  bool cross_check = true;
  // Largest distance of an inlier from its epipolar line, pixels (> 0).
  double max_error_px = 4.0;
  // RANSAC confidence (in (0, 1)).
  double confidence = 0.999;
  // RANSAC iterations at most (>= 1).
  int max_iterations = 10000;
  // A pair with fewer inliers is dropped (>= 15: OpenCV's FM_RANSAC needs 15
  // points to run RANSAC; COLMAP's default is 15 too).
  int min_inliers = 15;

  bool Check(std::string* why) const;
  // Every field by name: workspace signatures compare it to decide whether
  // old matches still hold.
  nlohmann::json ToJson() const;
};

// (keypoint index in the first image, keypoint index in the second).
using FeatureMatches = std::vector<std::pair<int, int>>;

// Matches of `a`'s keypoints in `b`, sorted by the first index. Empty when
// either has no features.
FeatureMatches MatchDescriptors(const ImageFeatures& a, const ImageFeatures& b, const ExactMatchOptions& options);

// The inliers of `matches` under one fundamental matrix (in their order);
// empty when fewer than min_inliers remain or no model is found.
FeatureMatches VerifyMatches(const ImageFeatures& a, const ImageFeatures& b, const FeatureMatches& matches,
                             const ExactMatchOptions& options);

// The keypoints of `f` at least `border_px` inside a width × height image,
// and in `kept` (may be null) their indices in `f`. The descriptors COLMAP's
// CPU SIFT gives keypoints on the image's edge change from run to run
// (measured: 7 of 129 142 on Sceaux, every one within 0.5 px of the bottom
// row); they are left out of matching. A width or height of 0 keeps every
// keypoint.
ImageFeatures InteriorFeatures(const ImageFeatures& f, int width, int height, double border_px,
                               std::vector<int>* kept);

// Image pairs (i < j, indices into name order) as COLMAP 3.8's sequential
// matcher forms them with `overlap` and its default quadratic overlap: each
// image with the next overlap − 1 images and with those 2^k ahead, k < overlap.
std::vector<std::pair<int, int>> SequentialPairs(int num_images, int overlap);
// Every pair i < j.
std::vector<std::pair<int, int>> ExhaustivePairs(int num_images);

struct PairMatches {
  int i = 0, j = 0;         // image indices
  FeatureMatches inliers;   // empty: the pair is not matched
};

// Matches and verifies every pair, pairs in parallel (TBB); the result is
// in the order of `pairs` and the same for any thread count. `on_pair` (may
// be empty) is called once per finished pair, from any thread. When `cancel`
// (may be null) turns true, pairs not yet begun are skipped and
// CancelledError is thrown (when none was left, the matches are returned).
// ValueError when the options fail Check().
std::vector<PairMatches> MatchImagePairs(const std::vector<ImageFeatures>& features,
                                         const std::vector<std::pair<int, int>>& pairs,
                                         const ExactMatchOptions& options,
                                         const std::function<void()>& on_pair = {},
                                         const std::atomic<bool>* cancel = nullptr);

}  // namespace semrec
