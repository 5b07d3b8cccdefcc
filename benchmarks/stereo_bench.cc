// Plane-sweep stereo speed (mvs/stereo): one reference frame against 5
// neighbours, 128 planes per direction. The frame comes from
// $SEMREC_BENCH_DATASET (any dataset semrec reads), else CamVid 0016E5 with
// its COLMAP model under $SEMREC_SHARED_DATA (480x360, SIMPLE_RADIAL:
// undistorted to pinhole before the sweep), else a 480x360 `semrec synth`
// town rendered into a temporary folder. Image loading and undistortion are
// outside the timed loop.
//
//   SEMREC_SHARED_DATA=/work/shared/data build/bin/stereo_bench
//   build/bin/stereo_bench --benchmark_filter=Fronto   # fronto-parallel only
//   build/bin/stereo_bench --benchmark_filter=Warp     # the per-plane warp alone
//
// Arguments: planes per direction, TBB threads (0 = all), window_px.
// Counters: px_planes_per_s (reference pixels x planes x directions per
// second), valid_share (pixels with depth after the filters), process_cpu_s
// (CPU seconds of all threads per frame).
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/global_control.h>
#include <time.h>
#include <unistd.h>

#include "engine/core/log.h"
#include "engine/dataset/load_dataset.h"
#include "engine/synth/synth.h"
#include "mvs/stereo/homography_warp.h"
#include "mvs/stereo/plane_sweep.h"
#include "mvs/stereo/stereo_io.h"
#include "mvs/stereo/view_selection.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

struct Frame {
  Dataset dataset;
  int ref = 0;
  StereoView view;
  std::vector<StereoView> neighbors;
  ViewDepthRange range;
  std::string source;
};

const Frame& BenchFrame() {
  static std::unique_ptr<Frame> frame = [] {
    SetLogLevel("warn");
    auto f = std::make_unique<Frame>();
    fs::path dir;
    const char* shared = std::getenv("SEMREC_SHARED_DATA");
    if (const char* env = std::getenv("SEMREC_BENCH_DATASET")) {
      dir = env;
    } else if (shared && fs::exists(fs::path(shared) / "camvid_0016E5/colmap_sparse")) {
      dir = fs::path(shared) / "camvid_0016E5/colmap_sparse";
    } else {
      dir = fs::temp_directory_path() / ("semrec-stereo-bench-" + std::to_string(::getpid()));
      SynthOptions o;
      o.out_dir = dir;
      o.cameras.width_px = 480;
      o.cameras.height_px = 360;
      o.cameras.street_views = 0;
      o.cameras.aerial_views = 0;
      o.cameras.orbit_views = 36;
      RunSynth(o);
    }
    f->dataset = LoadDataset(dir);
    f->source = dir.string();
    f->ref = static_cast<int>(f->dataset.views.size() / 2);
    PlaneSweepOptions o;
    for (int n : SelectNeighbors(f->dataset, f->ref, o)) f->neighbors.push_back(LoadStereoView(f->dataset, n));
    f->view = LoadStereoView(f->dataset, f->ref);
    f->range = ComputeViewDepthRange(f->dataset, f->ref, o);
    return f;
  }();
  return *frame;
}

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void RunSweep(benchmark::State& state, bool fronto, bool ground) {
  const Frame& f = BenchFrame();
  PlaneSweepOptions o;
  o.num_planes = static_cast<int>(state.range(0));
  o.sweep_fronto_parallel = fronto;
  o.sweep_ground = ground;
  o.window_px = static_cast<int>(state.range(2));
  // Second argument: TBB threads (0 = all). With 1 thread, process_cpu_s is
  // the work itself (no idle workers spinning).
  std::optional<tbb::global_control> limit;
  if (state.range(1) > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(state.range(1)));
  StereoResult r;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    r = ComputeDepthMap(f.view, f.neighbors, f.range, f.dataset.up, o);
    benchmark::DoNotOptimize(r.depth.data.data());
  }
  const double directions = (fronto ? 1 : 0) + (ground && f.dataset.up && f.range.has_ground ? 1 : 0);
  const double work = double(f.view.grey.width) * f.view.grey.height * o.num_planes * directions;
  state.counters["px_planes_per_s"] = benchmark::Counter(work, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["valid_share"] = double(r.num_valid_px) / (double(f.view.grey.width) * f.view.grey.height);
  // CPU seconds of all threads per frame: on 2 idle cores the wall time is
  // at least half of it (the machine running the bench may be shared).
  state.counters["process_cpu_s"] = (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
  state.counters["neighbors"] = static_cast<double>(f.neighbors.size());
  state.SetLabel(fmt::format("{}x{} view {} of {} ({} range {:.2f}..{:.2f})", f.view.grey.width,
                             f.view.grey.height, f.dataset.views[f.ref].name, f.source,
                             f.range.source, f.range.min_depth, f.range.max_depth));
}

void BM_Fronto(benchmark::State& state) { RunSweep(state, true, false); }
void BM_FrontoAndGround(benchmark::State& state) { RunSweep(state, true, true); }

// The per-plane warp alone, one thread: a neighbour image of the frame
// warped into one strip of the sweep (the image's width x 74 rows: 64 rows
// and a 5-row halo on each side for the 11-pixel window) through a mildly
// perspective map. Arg 0: cv::warpPerspective (INTER_LINEAR, inverse map,
// replicated border: what the sweep called before 24 Dec), 1: WarpBilinear's
// scalar path, 2: its AVX2 path (skipped on CPUs without AVX2).
void BM_Warp(benchmark::State& state) {
  const Frame& f = BenchFrame();
  const FloatImage& img = f.neighbors.front().grey;
  const cv::Mat src(img.height, img.width, CV_32F, const_cast<float*>(img.data.data()));
  const int rows = 74, cols = img.width;
  const double m[9] = {0.98, 0.02, 5, -0.01, 0.99, 3, 1e-5, 2e-5, 1};
  const int path = static_cast<int>(state.range(0));
  if (path == 2 && !stereo_detail::WarpAvx2Available()) {
    state.SkipWithError("this CPU has no AVX2");
    return;
  }
  const cv::Mat map(3, 3, CV_64F, const_cast<double*>(m));
  cv::Mat dst;
  cv::setNumThreads(1);  // per strip, as in the sweep (whose tasks run in parallel)
  for (auto _ : state) {
    if (path == 0)
      cv::warpPerspective(src, dst, map, cv::Size(cols, rows), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                          cv::BORDER_REPLICATE);
    else
      stereo_detail::WarpBilinear(src, m, rows, cols, &dst,
                                  path == 1 ? stereo_detail::WarpPath::kScalar : stereo_detail::WarpPath::kAvx2);
    benchmark::DoNotOptimize(dst.data);
  }
  state.counters["px_per_s"] = benchmark::Counter(double(rows) * cols, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(path == 0 ? "cv::warpPerspective" : (path == 1 ? "WarpBilinear scalar" : "WarpBilinear AVX2"));
}
BENCHMARK(BM_Warp)->ArgName("path")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Fronto)->ArgNames({"planes", "threads", "window"})
    ->Args({128, 1, 11})->Args({128, 1, 7})->Args({128, 2, 11})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_FrontoAndGround)->ArgNames({"planes", "threads", "window"})->Args({128, 2, 11})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace semrec

BENCHMARK_MAIN();
