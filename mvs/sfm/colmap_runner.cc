#include "mvs/sfm/colmap_runner.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/colmap_model.h"
#include "mvs/sfm/colmap_database.h"
#include "mvs/sfm/image_folder.h"
#include "mvs/sfm/match_list.h"
#include "mvs/sfm/subprocess.h"

namespace semrec {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const char* const kStepsFile = "steps.json";

void RemoveAll(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
}

void ClearDatabase(const fs::path& ws) {
  for (const char* name : {"database.db", "database.db-shm", "database.db-wal"}) RemoveAll(ws / name);
}
void ClearNothing(const fs::path&) {}  // matchers skip pairs already in the database
void ClearSparse(const fs::path& ws) { RemoveAll(ws / "sparse"); }
void ClearUndistorted(const fs::path& ws) { RemoveAll(ws / "undistorted"); }

json ReadSteps(const fs::path& ws) {
  const fs::path file = ws / kStepsFile;
  if (!fs::exists(file)) return json::object();
  json j = json::parse(ReadFileToString(file), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    SEMREC_LOG_WARN("{} is not a valid step state; every COLMAP step will run again", file.string());
    return json::object();
  }
  return j;
}

// The arguments with the workspace and image paths replaced by placeholders,
// so that a moved workspace still recognises its finished steps.
std::vector<std::string> Signature(const std::vector<std::string>& args, const fs::path& ws,
                                   const fs::path& images) {
  std::vector<std::string> out;
  for (std::string a : args) {
    for (const auto& [from, to] : {std::pair{ws.string(), std::string("<workspace>")},
                                   std::pair{images.string(), std::string("<images>")}}) {
      if (from.empty()) continue;
      for (std::size_t pos = a.find(from); pos != std::string::npos; pos = a.find(from, pos + to.size()))
        a.replace(pos, from.size(), to);
    }
    out.push_back(a);
  }
  return out;
}

// COLMAP's error lines ("ERROR: ...", glog's "Check failed: ..."), else its last lines.
std::string ErrorLine(const ProcessResult& r) {
  if (!r.start_error.empty()) return r.start_error;
  // glog lines look like "E1213 03:25:35.123456 12345 file.cc:12] message".
  static const std::regex glog(R"(^[EF]\d{4} [0-9:.]+ +\d+ [^\]]+\] .*)");
  std::vector<std::string> errors;
  for (const std::string& line : r.tail) {
    if (line.find("ERROR") != std::string::npos || line.find("Check failed") != std::string::npos ||
        line.find("error:") != std::string::npos || std::regex_match(line, glog))
      errors.push_back(line);
  }
  if (errors.empty()) return r.LastLines(3);
  std::string out;
  for (std::size_t i = errors.size() > 3 ? errors.size() - 3 : 0; i < errors.size(); ++i) {
    if (!out.empty()) out += " | ";
    out += errors[i];
  }
  return out;
}

// Follows COLMAP's "[i/N]" and "Registering image #id (n)" lines.
class StepProgress {
 public:
  StepProgress(std::string label, int total) : label_(std::move(label)), total_(total) {}
  void OnLine(const std::string& line) {
    static const std::regex bracket(R"(\[(\d+)/(\d+)(?:, (\d+)/(\d+))?\])");
    static const std::regex registering(R"(Registering image #\d+ \((\d+)\))");
    std::smatch m;
    std::uint64_t done = 0, total = 0;
    if (std::regex_search(line, m, registering)) {
      done = std::stoull(m[1]);
      total = static_cast<std::uint64_t>(std::max(total_, 1));
    } else if (std::regex_search(line, m, bracket)) {
      done = std::stoull(m[1]);
      total = std::stoull(m[2]);
      if (m[3].matched) {  // exhaustive matcher: "[block i/N, j/M]"
        done = (done - 1) * std::stoull(m[4]) + std::stoull(m[3]);
        total *= std::stoull(m[4]);
      }
    } else {
      return;
    }
    if (total == 0) return;
    if (!progress_) progress_ = std::make_unique<Progress>(label_, total);
    done = std::min<std::uint64_t>(done, total);
    if (done > progress_->done()) progress_->Advance(done - progress_->done());
  }

 private:
  std::string label_;
  int total_;
  std::unique_ptr<Progress> progress_;
};

int RegisteredImages(const fs::path& model) {
  try {
    return static_cast<int>(ReadColmapModel(model).views.size());
  } catch (const Error& e) {
    SEMREC_LOG_WARN("cannot read COLMAP model {}: {}", model.string(), e.what());
    return 0;
  }
}

}  // namespace

bool ColmapOptions::Check(std::string* why) const {
  auto fail = [&](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  if (colmap_path.empty()) return fail("colmap.colmap_path is empty (need a path or a name in PATH)");
  if (camera_model.empty() || camera_model.find_first_of(" \t\n") != std::string::npos)
    return fail(fmt::format("colmap.camera_model = '{}' must be one COLMAP model name", camera_model));
  if (exhaustive_max_images < 2)
    return fail(fmt::format("colmap.exhaustive_max_images = {} must be >= 2", exhaustive_max_images));
  if (sequential_overlap < 1)
    return fail(fmt::format("colmap.sequential_overlap = {} must be >= 1", sequential_overlap));
  if (num_threads != -1 && num_threads < 1)
    return fail(fmt::format("colmap.num_threads = {} must be -1 (all) or >= 1", num_threads));
  if (max_image_size_px < 100)
    return fail(fmt::format("colmap.max_image_size_px = {} must be >= 100", max_image_size_px));
  if (max_num_features < 100)
    return fail(fmt::format("colmap.max_num_features = {} must be >= 100", max_num_features));
  if (min_registered_images < 2)
    return fail(fmt::format("colmap.min_registered_images = {} must be >= 2", min_registered_images));
  std::string sub;
  if (!exact_matcher.Check(&sub)) return fail("colmap." + sub);
  return true;
}

const std::vector<std::string>& ColmapRunner::StepNames() {
  static const std::vector<std::string> names = {"feature_extractor", "matcher", "mapper",
                                                 "image_undistorter"};
  return names;
}

ColmapRunner::ColmapRunner(fs::path workspace, fs::path image_dir, ColmapOptions options)
    : workspace_(fs::absolute(std::move(workspace))),
      image_dir_(fs::absolute(std::move(image_dir))),
      options_(std::move(options)) {
  std::string why;
  if (!options_.Check(&why)) throw ValueError(why);
  const std::vector<fs::path> images = ListImages(image_dir_);
  num_images_ = static_cast<int>(images.size());
  matcher_ = ChooseMatcher(images, options_.matcher, options_.exhaustive_max_images);
  std::error_code ec;
  fs::create_directories(workspace_ / "logs", ec);
  if (ec) throw IoError(workspace_, "cannot create the COLMAP workspace: " + ec.message());
}

bool ColmapRunner::StepDone(const std::string& step, const std::vector<std::string>& args, bool outputs_exist,
                            const std::vector<std::string>& extra_signature) const {
  std::vector<std::string> all = args;
  all.insert(all.end(), extra_signature.begin(), extra_signature.end());
  const json steps = ReadSteps(workspace_);
  return outputs_exist && steps.contains(step) &&
         steps[step].value("args", json()) == json(Signature(all, workspace_, image_dir_));
}

void ColmapRunner::RunStep(const std::string& step, const std::vector<std::string>& args, int progress_total,
                           bool outputs_exist, void (*clear_outputs)(const fs::path&),
                           const std::vector<std::string>& extra_signature) {
  if (StepDone(step, args, outputs_exist, extra_signature)) {
    SEMREC_LOG_INFO("COLMAP {}: already done, skipped", step);
    return;
  }
  std::vector<std::string> all = args;
  all.insert(all.end(), extra_signature.begin(), extra_signature.end());
  const json signature = Signature(all, workspace_, image_dir_);
  // This step and all after it are stale from here on.
  ForgetStepsFrom(step);
  json steps = ReadSteps(workspace_);
  clear_outputs(workspace_);

  std::vector<std::string> argv = {options_.colmap_path};
  argv.insert(argv.end(), args.begin(), args.end());
  const fs::path log_path = workspace_ / "logs" / (step + ".log");
  std::ofstream log(log_path, std::ios::trunc);  // a diagnostic, not an output: written as it comes
  SEMREC_LOG_INFO("COLMAP {}: running (log: {})", step, log_path.string());
  StepProgress progress("colmap " + step, progress_total);
  const auto start = std::chrono::steady_clock::now();
  const ProcessResult r = RunProcess(argv, [&](const std::string& line) {
    if (log) log << line << '\n';
    SEMREC_LOG_DEBUG("colmap {}: {}", step, line);
    progress.OnLine(line);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log.close();
  if (r.exit_code != 0) {
    clear_outputs(workspace_);
    throw Error(fmt::format("COLMAP step '{}' failed (exit status {}): {} (full log: {})", step, r.exit_code,
                            ErrorLine(r), log_path.string()));
  }
  steps[step] = {{"args", signature}, {"seconds", seconds}};
  WriteTextFileAtomically(workspace_ / kStepsFile, steps.dump(2) + "\n");
  SEMREC_LOG_INFO("COLMAP {}: done in {:.1f} s", step, seconds);
}

void ColmapRunner::ExtractFeatures() {
  const std::string threads = std::to_string(options_.num_threads);
  RunStep("feature_extractor",
          {"feature_extractor", "--database_path", database_path().string(), "--image_path",
           image_dir_.string(), "--ImageReader.camera_model", options_.camera_model,
           "--ImageReader.single_camera", options_.single_camera ? "1" : "0", "--SiftExtraction.use_gpu", "0",
           "--SiftExtraction.num_threads", threads, "--SiftExtraction.max_image_size",
           std::to_string(options_.max_image_size_px), "--SiftExtraction.max_num_features",
           std::to_string(options_.max_num_features)},
          num_images_, fs::exists(database_path()), ClearDatabase);
}

bool ColmapRunner::MatchReproducibly() {
  const fs::path list = workspace_ / "matches.txt";
  const std::vector<std::string> args = {"matches_importer", "--database_path", database_path().string(),
                                         "--match_list_path", list.string(), "--match_type", "inliers",
                                         "--SiftMatching.use_gpu", "0"};
  const ExactMatchOptions& m = options_.exact_matcher;
  const std::vector<std::string> settings = {fmt::format("semrec-matcher: interior 1 SIFT px, {} overlap {}, {}",
                                                         MatcherKindName(matcher_), options_.sequential_overlap,
                                                         m.ToJson().dump())};
  const bool outputs_exist = fs::exists(database_path()) && fs::exists(list);
  if (!StepDone("matcher", args, outputs_exist, settings)) {
    // From here on the database's matches are being replaced: a run stopped
    // before the import must not find an old matcher record to skip.
    ForgetStepsFrom("matcher");
    RemoveAll(list);
    std::vector<DatabaseImage> images;
    std::vector<ImageFeatures> features;
    std::vector<std::vector<int>> database_index;  // per image: keypoint index in the database
    {
      ColmapDatabase db(database_path());
      images = db.Images();
      for (const DatabaseImage& im : images) {
        if (!IsMatchListName(im.name)) {
          SEMREC_LOG_WARN(
              "image '{}' has white space in its name, which COLMAP's matches_importer cannot read: COLMAP's "
              "own matcher is used, and the poses will differ from run to run",
              im.name);
          return false;
        }
      }
      db.ClearMatches();
      db.NumberImagesByName();
      images = db.Images();
      // One pixel of the image SIFT ran on (downscaled to max_image_size_px) from the edge.
      for (const DatabaseImage& im : images) {
        if (im.width <= 0 || im.height <= 0)
          SEMREC_LOG_WARN("{}: image '{}' has no camera size; its edge keypoints are kept", database_path().string(),
                          im.name);
        const double border = std::max(1.0, std::max(im.width, im.height) / double(options_.max_image_size_px));
        features.push_back(InteriorFeatures(db.Features(im.image_id), im.width, im.height, border,
                                            &database_index.emplace_back()));
      }
    }
    const int n = static_cast<int>(images.size());
    const std::vector<std::pair<int, int>> pairs = matcher_ == MatcherKind::kSequential
                                                       ? SequentialPairs(n, options_.sequential_overlap)
                                                       : ExhaustivePairs(n);
    SEMREC_LOG_INFO("semrec matcher: {} pairs of {} images ({}), exact", pairs.size(), n, MatcherKindName(matcher_));
    const auto start = std::chrono::steady_clock::now();
    std::vector<PairMatches> matched;
    {
      Progress progress("match", pairs.size());
      matched = MatchImagePairs(features, pairs, m, [&] { progress.Advance(); }, options_.cancel_flag);
    }
    std::vector<MatchListEntry> entries;
    std::size_t inliers = 0;
    for (const PairMatches& p : matched) {
      if (p.inliers.empty()) continue;
      inliers += p.inliers.size();
      const std::vector<int>& index1 = database_index[static_cast<size_t>(p.i)];
      const std::vector<int>& index2 = database_index[static_cast<size_t>(p.j)];
      FeatureMatches m;
      for (const auto& [a, b] : p.inliers) m.emplace_back(index1[static_cast<size_t>(a)], index2[static_cast<size_t>(b)]);
      entries.push_back({images[static_cast<size_t>(p.i)].name, images[static_cast<size_t>(p.j)].name, std::move(m)});
    }
    WriteMatchList(list, entries);
    SEMREC_LOG_INFO("semrec matcher: {} of {} pairs verified, {} inlier matches, {:.1f} s", entries.size(),
                    pairs.size(), inliers,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  // The importer runs only when the list is new; RunStep skips it otherwise.
  RunStep("matcher", args, num_images_, outputs_exist, ClearNothing, settings);
  return true;
}

void ColmapRunner::ForgetStepsFrom(const std::string& step) {
  json steps = ReadSteps(workspace_);
  const auto& names = StepNames();
  for (auto it = std::find(names.begin(), names.end(), step); it != names.end(); ++it) steps.erase(*it);
  WriteTextFileAtomically(workspace_ / kStepsFile, steps.dump(2) + "\n");
}

void ColmapRunner::MatchFeatures() {
  if (options_.reproducible && MatchReproducibly()) return;
  const std::string threads = std::to_string(options_.num_threads);
  std::vector<std::string> args;
  if (matcher_ == MatcherKind::kSequential) {
    args = {"sequential_matcher", "--database_path", database_path().string(), "--SiftMatching.use_gpu", "0",
            "--SiftMatching.num_threads", threads, "--SequentialMatching.overlap",
            std::to_string(options_.sequential_overlap)};
  } else {
    args = {"exhaustive_matcher", "--database_path", database_path().string(), "--SiftMatching.use_gpu", "0",
            "--SiftMatching.num_threads", threads};
  }
  // COLMAP's matchers skip pairs already in the database, which resumes an
  // interrupted match; matches of other settings (or semrec's, imported)
  // must go first.
  if (fs::exists(database_path()) && !StepDone("matcher", args, true)) {
    const json steps = ReadSteps(workspace_);
    if (steps.contains("matcher") || fs::exists(workspace_ / "matches.txt")) {
      ForgetStepsFrom("matcher");
      RemoveAll(workspace_ / "matches.txt");
      ColmapDatabase(database_path()).ClearMatches();
    }
  }
  RunStep("matcher", args, num_images_, fs::exists(database_path()), ClearNothing);
}

fs::path ColmapRunner::Map() {
  const fs::path sparse = workspace_ / "sparse";
  auto best_model = [&]() -> std::optional<std::pair<fs::path, int>> {
    std::optional<std::pair<fs::path, int>> best;
    std::error_code ec;
    if (!fs::is_directory(sparse, ec)) return best;
    std::vector<fs::path> models;
    for (const fs::directory_entry& e : fs::directory_iterator(sparse, ec))
      if (e.is_directory() && DetectColmapModel(e.path())) models.push_back(e.path());
    std::sort(models.begin(), models.end());
    for (const fs::path& m : models) {
      const int n = RegisteredImages(m);
      if (!best || n > best->second) best = std::pair{m, n};
    }
    return best;
  };
  const bool have_model = best_model().has_value();
  std::error_code ec;
  fs::create_directories(sparse, ec);
  std::vector<std::string> args = {"mapper", "--database_path", database_path().string(), "--image_path",
                                   image_dir_.string(), "--output_path", sparse.string(), "--Mapper.num_threads",
                                   options_.reproducible ? "1" : std::to_string(options_.num_threads)};
  if (options_.reproducible) args.insert(args.end(), {"--random_seed", "0"});
  RunStep("mapper", args, num_images_, have_model, [](const fs::path& ws) {
            ClearSparse(ws);
            std::error_code e;
            fs::create_directories(ws / "sparse", e);
          });
  const auto best = best_model();
  if (!best)
    throw Error(fmt::format("COLMAP step 'mapper' made no model from the {} images of {} (see {})", num_images_,
                            image_dir_.string(), (workspace_ / "logs" / "mapper.log").string()));
  if (best->second < options_.min_registered_images)
    throw Error(fmt::format(
        "COLMAP step 'mapper' registered only {} of the {} images of {} (need at least {}: the photos "
        "overlap too little or lack texture)",
        best->second, num_images_, image_dir_.string(), options_.min_registered_images));
  SEMREC_LOG_INFO("COLMAP mapper: {} of {} images registered in {}", best->second, num_images_,
                  best->first.string());
  return best->first;
}

fs::path ColmapRunner::Undistort(const fs::path& model) {
  const fs::path out = undistorted_dir();
  RunStep("image_undistorter",
          {"image_undistorter", "--image_path", image_dir_.string(), "--input_path", fs::absolute(model).string(),
           "--output_path", out.string(), "--output_type", "COLMAP"},
          num_images_, DetectColmapModel(out / "sparse").has_value() && fs::is_directory(out / "images"),
          ClearUndistorted);
  if (!DetectColmapModel(out / "sparse"))
    throw Error(fmt::format("COLMAP step 'image_undistorter' wrote no model into {}", (out / "sparse").string()));
  return out;
}

fs::path ColmapRunner::Run() {
  SEMREC_LOG_INFO("COLMAP on {} images of {} ({} matcher)", num_images_, image_dir_.string(),
                  MatcherKindName(matcher_));
  ExtractFeatures();
  MatchFeatures();
  const fs::path model = Map();
  return Undistort(model);
}

}  // namespace semrec
