// Camera poses for a folder of photos by driving the `colmap` binary (COLMAP
// 3.8, CPU only) as a subprocess, step by step, in a workspace folder:
//   <workspace>/database.db          features and matches (feature_extractor, then
//                                    semrec's matcher + matches_importer, or COLMAP's *_matcher)
//   <workspace>/matches.txt          semrec's verified matches as imported (reproducible runs)
//   <workspace>/sparse/<k>/          mapper models (binary); the largest is used
//   <workspace>/undistorted/         image_undistorter output: images/ + sparse/ (PINHOLE)
//   <workspace>/logs/<step>.log      COLMAP's full output of each step
//   <workspace>/steps.json           which steps finished, with their arguments
// A step counts as done when steps.json records it with the same arguments
// and its outputs exist; rerunning skips it. Running a step again clears the
// state of the steps after it (they depend on it). steps.json is written
// atomically after each step.
// Reproducible runs (the default, `reproducible`): the same photos give the
// same model whatever num_threads — images numbered by name after
// extraction, semrec's exact matcher (exact_matcher.h) in place of COLMAP's
// approximate one, and the mapper on one thread with a fixed seed (COLMAP's
// multi-threaded mapper differs from run to run; docs/reliability.md).
//
//   ColmapOptions options;  options.num_threads = 2;
//   ColmapRunner colmap("ws/colmap", "photos", options);
//   std::filesystem::path undistorted = colmap.Run();   // all four steps, resumable
//   Dataset d = LoadDataset(undistorted / "sparse");
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "mvs/sfm/exact_matcher.h"
#include "mvs/sfm/matcher_choice.h"

namespace semrec {

struct ColmapOptions {
  // The COLMAP executable: a path, or a name looked up in PATH.
  std::string colmap_path = "colmap";
  // COLMAP camera model of the photos (SIMPLE_RADIAL, RADIAL, OPENCV, PINHOLE, ...).
  std::string camera_model = "SIMPLE_RADIAL";
  // One camera for all photos of the folder (same device and zoom); false =
  // one camera per image.
  bool single_camera = true;
  // Matcher; kAuto applies the rule of matcher_choice.h.
  MatcherKind matcher = MatcherKind::kAuto;
  // kAuto: at most this many images are matched exhaustively (>= 2).
  int exhaustive_max_images = 50;
  // Sequential matcher: each image is matched with the next overlap − 1 and
  // those 2^k ahead, k < overlap (COLMAP's quadratic overlap) (>= 1).
  int sequential_overlap = 10;
  // CPU threads for COLMAP's steps (-1 = all cores, else >= 1); reproducible runs map on one.
  int num_threads = -1;
  // Images are downscaled for SIFT so their longer side is at most this (>= 100).
  int max_image_size_px = 3200;
  // SIFT features kept per image (>= 100).
  int max_num_features = 8192;
  // The mapper must register at least this many images (>= 2), else Run fails.
  int min_registered_images = 3;
  // Same photos, same poses (see above); false = COLMAP's own matchers and a
  // multi-threaded mapper: faster mapping, a different model each run.
  bool reproducible = true;
  // semrec's matcher in reproducible runs (it runs on semrec's threads,
  // `semrec --threads`; num_threads is COLMAP's).
  ExactMatchOptions exact_matcher;
  // When it turns true (Ctrl-C), semrec's matcher stops between pairs and
  // throws CancelledError (may be null). COLMAP's steps get the signal itself.
  const std::atomic<bool>* cancel_flag = nullptr;

  bool Check(std::string* why) const;
};

class ColmapRunner {
 public:
  // `workspace` is created when missing; `image_dir` holds the photos
  // (ListImages order). Throws ValueError when the options fail Check().
  ColmapRunner(std::filesystem::path workspace, std::filesystem::path image_dir, ColmapOptions options);

  // The four steps; each is skipped when already done. On failure each throws
  // Error naming the step, COLMAP's exit status and its error line (the
  // "ERROR"/"Check failed" lines of its output, else its last lines), and the
  // log file; the outputs of the failed step are removed so a rerun starts it
  // afresh.
  void ExtractFeatures();
  void MatchFeatures();
  // Returns the model folder with the most registered images. Throws Error
  // when COLMAP made no model or fewer than min_registered_images images.
  std::filesystem::path Map();
  // Undistorts `model` to PINHOLE cameras; returns the undistorted folder.
  std::filesystem::path Undistort(const std::filesystem::path& model);
  // All four in order; returns Undistort's folder.
  std::filesystem::path Run();

  // The matcher Run will use (kAuto resolved for this folder).
  MatcherKind matcher() const { return matcher_; }
  const std::filesystem::path& workspace() const { return workspace_; }
  std::filesystem::path database_path() const { return workspace_ / "database.db"; }
  std::filesystem::path undistorted_dir() const { return workspace_ / "undistorted"; }
  // The names of the steps in steps.json: feature_extractor, matcher, mapper, image_undistorter.
  static const std::vector<std::string>& StepNames();

 private:
  // Runs colmap with `args` as step `step` unless already done with the same
  // arguments; `outputs_exist` tells whether its outputs are still there and
  // `clear_outputs` removes them before a fresh run or after a failure.
  // `extra_signature` joins the arguments in steps.json (settings of work
  // semrec does itself before the step).
  void RunStep(const std::string& step, const std::vector<std::string>& args, int progress_total,
               bool outputs_exist, void (*clear_outputs)(const std::filesystem::path& workspace),
               const std::vector<std::string>& extra_signature = {});
  // True when steps.json records `step` with these arguments and its outputs exist.
  bool StepDone(const std::string& step, const std::vector<std::string>& args, bool outputs_exist,
                const std::vector<std::string>& extra_signature = {}) const;
  // Erases `step` and the steps after it from steps.json (atomically).
  void ForgetStepsFrom(const std::string& step);
  // semrec's matcher, then COLMAP's matches_importer; false when an image
  // name cannot go into a match list (COLMAP's matcher is used instead).
  bool MatchReproducibly();

  std::filesystem::path workspace_;
  std::filesystem::path image_dir_;
  ColmapOptions options_;
  int num_images_ = 0;
  MatcherKind matcher_ = MatcherKind::kExhaustive;
};

}  // namespace semrec
