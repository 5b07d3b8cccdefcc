#include "mvs/sfm/exact_matcher.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Eigen/Core>
#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "engine/core/errors.h"
#include "engine/core/parallel.h"

namespace semrec {
namespace {

constexpr int kDim = ColmapDatabase::kDescriptorBytes;
// Rows of the first image per block of dot products: 256 × n2 floats (12 MiB
// at 12 000 keypoints), per thread.
constexpr int kBlockRows = 256;

// Dynamic columns: GCC 12 warns (wrongly) inside Eigen's GEMM with 128 fixed ones.
using Descriptors = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Descriptors ToFloat(const ImageFeatures& f) {
  Descriptors d(f.size(), kDim);
  for (int k = 0; k < f.size() * kDim; ++k) d.data()[k] = f.descriptors[static_cast<size_t>(k)];
  return d;
}

// The two largest dot products seen so far and the index of the largest;
// the first index wins a tie, so the result does not depend on the order of
// equal values' discovery beyond index order.
struct Best2 {
  float best = -1, second = -1;
  int index = -1;
  void Add(float dot, int k) {
    if (dot > best) {
      second = best;
      best = dot;
      index = k;
    } else if (dot > second) {
      second = dot;
    }
  }
};

// COLMAP's test of a nearest neighbour (angles of the 512-scaled bytes).
bool Passes(const Best2& b, const ExactMatchOptions& o) {
  if (b.index < 0) return false;
  constexpr float kNorm = 1.0f / (512.0f * 512.0f);
  const float best = std::acos(std::min(kNorm * b.best, 1.0f));
  if (best > o.max_distance_rad) return false;
  const float second = std::acos(std::min(kNorm * std::max(b.second, 0.0f), 1.0f));
  return best < static_cast<float>(o.max_ratio) * second;
}

}  // namespace

bool ExactMatchOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (!(max_ratio > 0 && max_ratio <= 1))
    return fail(fmt::format("exact_matcher.max_ratio = {} must be in (0, 1]", max_ratio));
  if (!(max_distance_rad > 0 && max_distance_rad <= M_PI / 2))
    return fail(fmt::format("exact_matcher.max_distance_rad = {} must be in (0, pi/2]", max_distance_rad));
  if (!(max_error_px > 0 && std::isfinite(max_error_px)))
    return fail(fmt::format("exact_matcher.max_error_px = {} must be > 0", max_error_px));
  if (!(confidence > 0 && confidence < 1))
    return fail(fmt::format("exact_matcher.confidence = {} must be in (0, 1)", confidence));
  if (max_iterations < 1)
    return fail(fmt::format("exact_matcher.max_iterations = {} must be >= 1", max_iterations));
  if (min_inliers < 15)
    return fail(fmt::format("exact_matcher.min_inliers = {} must be >= 15 (below 15 points OpenCV's FM_RANSAC "
                            "runs least median of squares, ignoring max_error_px)",
                            min_inliers));
  return true;
}

nlohmann::json ExactMatchOptions::ToJson() const {
  return {{"max_ratio", max_ratio},       {"max_distance_rad", max_distance_rad},
          {"cross_check", cross_check},   {"max_error_px", max_error_px},
          {"confidence", confidence},     {"max_iterations", max_iterations},
          {"min_inliers", min_inliers}};
}

FeatureMatches MatchDescriptors(const ImageFeatures& a, const ImageFeatures& b, const ExactMatchOptions& o) {
  FeatureMatches out;
  const int n1 = a.size(), n2 = b.size();
  if (n1 == 0 || n2 == 0) return out;
  const Descriptors da = ToFloat(a), db = ToFloat(b);
  std::vector<Best2> rows(static_cast<size_t>(n1)), cols(static_cast<size_t>(n2));
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dots;
  for (int r0 = 0; r0 < n1; r0 += kBlockRows) {
    const int nr = std::min(kBlockRows, n1 - r0);
    dots.noalias() = da.middleRows(r0, nr) * db.transpose();
    for (int r = 0; r < nr; ++r) {
      const float* row = dots.data() + static_cast<size_t>(r) * n2;
      Best2& best = rows[static_cast<size_t>(r0 + r)];
      for (int c = 0; c < n2; ++c) {
        best.Add(row[c], c);
        cols[static_cast<size_t>(c)].Add(row[c], r0 + r);
      }
    }
  }
  for (int i = 0; i < n1; ++i) {
    const Best2& r = rows[static_cast<size_t>(i)];
    if (!Passes(r, o)) continue;
    const int j = r.index;
    if (o.cross_check) {
      const Best2& c = cols[static_cast<size_t>(j)];
      if (!Passes(c, o) || c.index != i) continue;
    }
    out.emplace_back(i, j);
  }
  return out;
}

FeatureMatches VerifyMatches(const ImageFeatures& a, const ImageFeatures& b, const FeatureMatches& matches,
                             const ExactMatchOptions& o) {
  FeatureMatches inliers;
  if (static_cast<int>(matches.size()) < o.min_inliers) return inliers;
  std::vector<cv::Point2f> p1, p2;
  p1.reserve(matches.size());
  p2.reserve(matches.size());
  for (const auto& [i, j] : matches) {
    SEMREC_CHECK(i >= 0 && i < a.size() && j >= 0 && j < b.size(), "match ({}, {}) outside {} x {} keypoints", i,
                 j, a.size(), b.size());
    p1.emplace_back(a.xy[2 * i], a.xy[2 * i + 1]);
    p2.emplace_back(b.xy[2 * j], b.xy[2 * j + 1]);
  }
  std::vector<unsigned char> mask;
  // FM_RANSAC is OpenCV's classic RANSAC, whose generator starts from a fixed
  // seed in every call (the USAC variants are not used here).
  cv::Mat F;
  try {
    F = cv::findFundamentalMat(p1, p2, cv::FM_RANSAC, o.max_error_px, o.confidence, o.max_iterations, mask);
  } catch (const cv::Exception&) {
    return inliers;  // degenerate points (all on one spot): no model
  }
  if (F.empty() || mask.size() != matches.size()) return inliers;
  for (size_t k = 0; k < matches.size(); ++k)
    if (mask[k]) inliers.push_back(matches[k]);
  if (static_cast<int>(inliers.size()) < o.min_inliers) inliers.clear();
  return inliers;
}

ImageFeatures InteriorFeatures(const ImageFeatures& f, int width, int height, double border_px,
                               std::vector<int>* kept) {
  ImageFeatures out;
  if (kept) kept->clear();
  for (int k = 0; k < f.size(); ++k) {
    const double x = f.xy[2 * k], y = f.xy[2 * k + 1];
    if (width > 0 && height > 0 &&
        !(x >= border_px && x <= width - border_px && y >= border_px && y <= height - border_px))
      continue;
    out.xy.insert(out.xy.end(), {f.xy[2 * k], f.xy[2 * k + 1]});
    out.descriptors.insert(out.descriptors.end(), f.descriptors.begin() + static_cast<std::ptrdiff_t>(k) * kDim,
                           f.descriptors.begin() + static_cast<std::ptrdiff_t>(k + 1) * kDim);
    if (kept) kept->push_back(k);
  }
  return out;
}

std::vector<std::pair<int, int>> SequentialPairs(int num_images, int overlap) {
  if (num_images < 0 || overlap < 1)
    throw ValueError(fmt::format("SequentialPairs: num_images = {}, overlap = {} (need >= 0 and >= 1)", num_images,
                                 overlap));
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < num_images; ++i) {
    std::set<int> ahead;
    for (int k = 1; k < overlap; ++k)
      if (i + k < num_images) ahead.insert(i + k);
    for (int k = 0; k < overlap && k < 31; ++k) {
      const long j = static_cast<long>(i) + (1L << k);
      if (j < num_images) ahead.insert(static_cast<int>(j));
    }
    for (int j : ahead) pairs.emplace_back(i, j);
  }
  return pairs;
}

std::vector<std::pair<int, int>> ExhaustivePairs(int num_images) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < num_images; ++i)
    for (int j = i + 1; j < num_images; ++j) pairs.emplace_back(i, j);
  return pairs;
}

std::vector<PairMatches> MatchImagePairs(const std::vector<ImageFeatures>& features,
                                         const std::vector<std::pair<int, int>>& pairs,
                                         const ExactMatchOptions& options, const std::function<void()>& on_pair,
                                         const std::atomic<bool>* cancel) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  const int n = static_cast<int>(features.size());
  for (const auto& [i, j] : pairs)
    if (i < 0 || j < 0 || i >= n || j >= n || i == j)
      throw ValueError(fmt::format("image pair ({}, {}) is not two of the {} images", i, j, n));
  std::vector<PairMatches> out(pairs.size());
  // The error of the lowest failing pair, whatever the thread count.
  const int skipped = ParallelForEachIndexUntilCancelled(static_cast<int>(pairs.size()), cancel, [&](int k) {
    const auto [i, j] = pairs[k];
    out[k].i = i;
    out[k].j = j;
    const FeatureMatches m = MatchDescriptors(features[static_cast<size_t>(i)], features[static_cast<size_t>(j)],
                                              options);
    out[k].inliers = VerifyMatches(features[static_cast<size_t>(i)], features[static_cast<size_t>(j)], m, options);
    if (on_pair) on_pair();
  });
  if (skipped > 0) throw CancelledError("feature matching cancelled");
  return out;
}

}  // namespace semrec
