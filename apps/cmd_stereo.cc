// `semrec stereo DATASET [--out DIR] [options]`: plane-sweep depth and
// confidence maps for every view (mvs/stereo/depth_maps.h, docs/stereo.md);
// with --gt, their accuracy against true depth maps (synthetic datasets).
#include <atomic>
#include <csignal>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "engine/core/errors.h"
#include "engine/dataset/load_dataset.h"
#include "mvs/stereo/depth_accuracy.h"
#include "mvs/stereo/depth_maps.h"

namespace semrec::app {
namespace {

struct StereoCommandOptions {
  std::string dataset;  // any dataset LoadDataset reads
  std::string out;      // root of depth/ and confidence/ (default: the dataset folder)
  std::string gt;       // folder of true depth maps <stem>.exr
  bool no_fronto = false;
  bool no_ground = false;
  PlaneSweepOptions sweep;
};

std::atomic<bool> g_stereo_interrupted{false};
void OnStereoInterrupt(int) { g_stereo_interrupted.store(true); }

void RunStereoCommand(StereoCommandOptions& o) {
  o.sweep.sweep_fronto_parallel = !o.no_fronto;
  o.sweep.sweep_ground = !o.no_ground;
  std::string why;
  if (!o.sweep.Check(&why)) throw ValueError("stereo: " + why);
  const Dataset dataset = LoadDataset(o.dataset);
  namespace fs = std::filesystem;
  fs::path root = o.out;
  if (root.empty()) root = fs::is_directory(o.dataset) ? fs::path(o.dataset) : fs::path(o.dataset).parent_path();
  g_stereo_interrupted.store(false);
  auto previous = std::signal(SIGINT, OnStereoInterrupt);
  DepthMapsSummary s;
  try {
    s = ComputeDepthMaps(dataset, root, o.sweep,
                         [](int, int) { return !g_stereo_interrupted.load(); });
  } catch (...) {
    std::signal(SIGINT, previous);
    throw;
  }
  std::signal(SIGINT, previous);
  fmt::print("stereo: {} views computed, {} skipped (maps existed), {} without neighbours, in {:.1f} s\n",
             s.computed, s.skipped, s.without_neighbors, s.seconds);
  if (s.total_px > 0)
    fmt::print("  {:.1f}% of the pixels of the written maps have depth; maps in {}/depth, {}/confidence\n",
               100.0 * static_cast<double>(s.valid_px) / static_cast<double>(s.total_px),
               root.string(), root.string());
  if (!o.gt.empty()) {
    const DepthAccuracy a = EvaluateDepthMaps(dataset, root, o.gt);
    fmt::print("  against {} ({} views): {:.1f}% within 1%, {:.1f}% within 5% of the true depth, "
               "completeness {:.1f}%\n",
               o.gt, a.views, 100 * a.Within1(), 100 * a.Within5(), 100 * a.Completeness());
  }
}

}  // namespace

void AddStereoCommand(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<StereoCommandOptions>();
  PlaneSweepOptions& s = o->sweep;
  CLI::App* sub = app.add_subcommand("stereo", "Plane-sweep depth and confidence maps for every view");
  sub->add_option("dataset", o->dataset, "Dataset (semrec folder, COLMAP model, ...)")->required();
  sub->add_option("--out", o->out, "Write depth/ and confidence/ here (default: the dataset folder)");
  sub->add_option("--gt", o->gt, "Folder of true depth maps <stem>.exr: report accuracy");
  sub->add_option("--window", s.window_px, "ZNCC window side in pixels (odd)")->capture_default_str();
  sub->add_option("--planes", s.num_planes, "Planes per sweep direction")->capture_default_str();
  sub->add_option("--neighbors", s.num_neighbors, "Neighbour views per view")->capture_default_str();
  sub->add_option("--best-k", s.best_k, "Average the best K neighbour costs")->capture_default_str();
  sub->add_option("--min-depth", s.min_depth_m, "Manual depth range: near (m; 0 = automatic)")
      ->capture_default_str();
  sub->add_option("--max-depth", s.max_depth_m, "Manual depth range: far (m; 0 = automatic)")
      ->capture_default_str();
  sub->add_flag("--no-fronto", o->no_fronto, "No fronto-parallel sweep");
  sub->add_flag("--no-ground", o->no_ground, "No ground-parallel sweep");
  sub->add_option("--max-cost", s.max_cost, "Largest aggregated 1 - ZNCC kept")->capture_default_str();
  sub->add_option("--min-confidence", s.min_confidence, "Smallest uniqueness kept")->capture_default_str();
  sub->add_option("--min-texture", s.min_texture_std, "Smallest window grey std (0..1)")
      ->capture_default_str();
  sub->add_option("--consistent-views", s.min_consistent_views,
                  "Neighbours that must agree with a depth (0 = no check)")
      ->capture_default_str();
  sub->add_option("--consistency", s.consistency_rel_depth, "Relative depth agreement")
      ->capture_default_str();
  sub->add_option("--speckle-px", s.speckle_max_px, "Remove regions up to this size (0 = off)")
      ->capture_default_str();
  sub->add_flag("--overwrite", s.overwrite, "Recompute views whose maps exist");
  commands.Add(sub, [o] { RunStereoCommand(*o); });
}

}  // namespace semrec::app
