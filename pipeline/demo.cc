#include "pipeline/demo.h"

#include <chrono>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/load_dataset.h"

namespace semrec {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

DemoOptions::DemoOptions() {
  // 0.25 m voxels, the GT's size (352x352x74, 9.2M voxels): a perfect volume
  // at 0.5 m scores only miou 0.84 (poles and cars are thinner than a voxel;
  // 0.90 at 0.3 m), so the target miou >= 0.85 needs the finer grid
  // (docs/benchmarks.md, "Demo"). It costs about 8x the solve of 0.5 m.
  reconstruct.grid.voxel_size_m = 0.25;
  reconstruct.solver.max_iterations = 300;
  reconstruct.checkpoint_interval = 0;
  // The hand-set urban prior lets ground run on under buildings and unseen
  // corners (docs/benchmarks.md, "Demo": miou 0.60 against 0.53 isotropic).
  reconstruct.prior = "urban";
  // A denser capture than `semrec synth`'s default (24 views of 320x240):
  // twice the views, each 640x480. On the whole town it lifted miou 0.772 ->
  // 0.818 and f 0.952 -> 0.968 for about 14 s more of synthesis and data
  // term; 1280x960 gave only 0.823 for a minute more of rendering
  // (docs/benchmarks.md, "Demo").
  synth.cameras.street_views = 24;
  synth.cameras.orbit_views = 16;
  synth.cameras.aerial_views = 8;
  synth.cameras.width_px = 640;
  synth.cameras.height_px = 480;
}

bool DemoOptions::Check(std::string* why) const {
  if (out_dir.empty()) {
    if (why) *why = "DemoOptions.out_dir is empty";
    return false;
  }
  SynthOptions s = synth;
  s.out_dir = out_dir / "dataset";
  return s.Check(why) && reconstruct.Check(why);
}

DemoResult RunDemo(const DemoOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  DemoResult result;
  SynthOptions synth = options.synth;
  synth.out_dir = options.out_dir / "dataset";
  auto t0 = std::chrono::steady_clock::now();
  SEMREC_LOG_INFO("demo: synthesizing the town into {}", synth.out_dir.string());
  RunSynth(synth);
  result.synth_s = SecondsSince(t0);

  // The demo knows its sensor: the band follows the depth noise it rendered.
  ReconstructOptions reconstruct = options.reconstruct;
  reconstruct.dataterm.depth_sigma_per_m2 = synth.depth_noise.sigma_per_m2;
  t0 = std::chrono::steady_clock::now();
  const std::filesystem::path recon_dir = options.out_dir / "reconstruction";
  SEMREC_LOG_INFO("demo: reconstructing into {}", recon_dir.string());
  ReconstructResult recon = Reconstruct(LoadDataset(synth.out_dir), recon_dir, reconstruct);
  result.reconstruct_s = SecondsSince(t0);
  result.solver_report = recon.solver.BriefReport();
  result.prior = options.reconstruct.prior;

  t0 = std::chrono::steady_clock::now();
  EvalOptions eval;
  eval.gt = synth.out_dir;
  eval.result = recon_dir / "labels.vdb";
  eval.json_out = options.out_dir / "eval.json";
  result.eval = RunEval(eval);
  result.eval_s = SecondsSince(t0);
  return result;
}

std::string FormatDemoTable(const DemoResult& r) {
  std::string out =
      fmt::format("semrec demo: town scene, semantic data term, {} prior\n", r.prior);
  out += fmt::format("  {:<16} {:.3f}  (tau {:.2f} m)\n", "f_score", r.eval.f_score, r.eval.tau_m);
  out += fmt::format("  {:<16} {:.3f}\n", "miou", r.eval.volume.miou);
  const VolumeMetrics& v = r.eval.volume;
  for (size_t g = 1; g < v.iou.size(); ++g)
    if (v.iou[g]) out += fmt::format("    iou {:<12} {:.3f}\n", v.gt_names[g], *v.iou[g]);
  if (r.eval.hidden_recall)
    out += fmt::format("  {:<16} {:.3f}  ({} hidden GT samples)\n", "hidden_recall",
                       *r.eval.hidden_recall, r.eval.num_hidden_samples);
  out += fmt::format("  {:<16} synth {:.1f} s, reconstruct {:.1f} s, eval {:.1f} s\n", "time",
                     r.synth_s, r.reconstruct_s, r.eval_s);
  out += fmt::format("  solver: {}\n", r.solver_report);
  return out;
}

}  // namespace semrec
