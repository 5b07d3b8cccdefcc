// Accumulation throughput of the data terms on the demo frames (the default
// `semrec synth --scene town` dataset, rendered once into a temporary folder,
// or the dataset in $SEMREC_BENCH_DATASET), at two voxel sizes.
//
//   build/bin/dataterm_bench                      # all terms, 0.5 m and 0.25 m
//
// Counters: rays_per_s (pixels of all views per second), voxel_updates_per_s
// (voxel-view pairs whose voxel projects into the view, per second: the work
// of the inner loop), views_per_s. Each term runs twice: reading the views'
// EXR files in the timed loop, as `semrec reconstruct` does, and on maps
// decoded beforehand (the `_mem` variants, a ViewMapSource), which times the
// accumulation alone. Open3D is not a dependency of semrec: when CMake finds
// it (Debian's libopen3d-dev, optional, benchmarks only), BM_Open3d/Tsdf
// integrates the same frames with Open3D's ScalableTSDFVolume::Integrate, its
// depth maps read from the same EXR files in the timed loop, and
// BM_Open3d/TsdfInMemory on images made beforehand. benchmarks/open3d-ratio
// prints semrec's speed-up over Open3D in each setting (Open3D's median time
// over semrec's, each side in processes of its own).
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include "dataterms/tsdf.h"
#include "dataterms/unary_volume.h"
#include "dataterms/view_evidence.h"
#include "dataterms/voxel_projection.h"
#include "engine/core/log.h"
#include "engine/dataset/load_dataset.h"
#include "engine/image/map_io.h"
#include "engine/synth/synth.h"

#ifdef SEMREC_HAVE_OPEN3D
#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#endif

namespace semrec {
namespace {

namespace fs = std::filesystem;

const Dataset& DemoDataset() {
  static std::unique_ptr<Dataset> dataset = [] {
    SetLogLevel("warn");
    fs::path dir;
    if (const char* env = std::getenv("SEMREC_BENCH_DATASET")) {
      dir = env;
    } else {
      dir = fs::temp_directory_path() / ("semrec-dataterm-bench-" + std::to_string(::getpid()));
      static const struct Cleanup {  // the rendered frames go when the program ends
        fs::path dir;
        ~Cleanup() {
          std::error_code ec;
          fs::remove_all(dir, ec);
        }
      } cleanup{dir};
      SynthOptions options;
      options.out_dir = dir;
      RunSynth(options);
    }
    return std::make_unique<Dataset>(LoadDataset(dir));
  }();
  return *dataset;
}

// Every view's maps, decoded once (depth, confidence, scores: what the
// semantic term reads, a superset of the others').
const std::vector<std::shared_ptr<const ViewMaps>>& DemoMaps() {
  static const std::vector<std::shared_ptr<const ViewMaps>> maps = [] {
    const Dataset& dataset = DemoDataset();
    std::vector<std::shared_ptr<const ViewMaps>> out;
    for (const View& view : dataset.views)
      out.push_back(std::make_shared<const ViewMaps>(ReadViewMaps(view, DataTermOptions{})));
    return out;
  }();
  return maps;
}

ViewMapSource InMemory() {
  const auto& maps = DemoMaps();
  return [&maps](int vi) { return maps[static_cast<size_t>(vi)]; };
}

GridSpec GridFor(const Dataset& dataset, double voxel_m) {
  const Eigen::AlignedBox3d& roi = dataset.roi;
  GridSpec spec;
  spec.voxel_size_m = voxel_m;
  spec.origin_m = roi.min() + Eigen::Vector3d::Constant(0.5 * voxel_m);
  for (int a = 0; a < 3; ++a) spec.dims[a] = static_cast<int>(std::ceil(roi.sizes()[a] / voxel_m));
  return spec;
}

// Voxel-view pairs the inner loop visits (independent of the term).
double VoxelUpdates(const Dataset& dataset, const GridSpec& spec) {
  const BlockLayout layout(spec);
  double updates = 0;
  for (const View& view : dataset.views)
    for (int b = 0; b < layout.num_blocks(); ++b)
      ForEachVoxelInView(layout, b, dataset.CameraOf(view), view.cam_from_world,
                         [&](int, double, int) { updates += 1; });
  return updates;
}

// rays_per_s and views_per_s: the same for any integrator of these frames.
void ReportRays(benchmark::State& state, const Dataset& dataset) {
  double pixels = 0;
  for (const View& view : dataset.views) {
    const Camera& c = dataset.CameraOf(view);
    pixels += static_cast<double>(c.width) * c.height;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["views_per_s"] =
      benchmark::Counter(runs * dataset.views.size(), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(runs * pixels, benchmark::Counter::kIsRate);
}

// Plus the grid's size and semrec's voxel-view pairs per second.
void Report(benchmark::State& state, const Dataset& dataset, const GridSpec& spec) {
  ReportRays(state, dataset);
  const double runs = static_cast<double>(state.iterations());
  state.counters["voxels"] = static_cast<double>(spec.num_voxels());
  state.counters["voxel_updates_per_s"] =
      benchmark::Counter(runs * VoxelUpdates(dataset, spec), benchmark::Counter::kIsRate);
}

void BM_Unaries(benchmark::State& state, DataTermKind kind, bool in_memory) {
  const Dataset& dataset = DemoDataset();
  const GridSpec spec = GridFor(dataset, state.range(0) / 100.0);
  DataTermOptions options;
  options.kind = kind;
  const ViewMapSource maps = in_memory ? InMemory() : ViewMapSource();
  for (auto _ : state) benchmark::DoNotOptimize(AccumulateUnaries(dataset, spec, options, {}, maps));
  Report(state, dataset, spec);
}

// The floor under every term: projecting the grid's voxels into every view
// and nothing else (one thread per block range, as the terms run).
void BM_ProjectOnly(benchmark::State& state) {
  const Dataset& dataset = DemoDataset();
  const GridSpec spec = GridFor(dataset, state.range(0) / 100.0);
  const BlockLayout layout(spec);
  std::vector<ViewProjector> views;
  for (const View& view : dataset.views) views.emplace_back(dataset.CameraOf(view), view.cam_from_world);
  for (auto _ : state) {
    std::atomic<long> pairs{0};
    tbb::parallel_for(tbb::blocked_range<int>(0, layout.num_blocks()), [&](const tbb::blocked_range<int>& r) {
      long local = 0;
      for (int b = r.begin(); b < r.end(); ++b)
        for (const ViewProjector& view : views)
          ForEachVoxelInView(layout, b, view, [&](int, double z, int pixel) { local += pixel + (z > 0); });
      pairs += local;
    });
    benchmark::DoNotOptimize(pairs.load());
  }
  Report(state, dataset, spec);
}
BENCHMARK(BM_ProjectOnly)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();

// The other floor: reading every view's depth and score maps and turning
// them into per-pixel evidence (views in parallel as the batches load them),
// no grid; `mem`: the maps decoded beforehand, only the turning.
void BM_PrepareEvidence(benchmark::State& state, bool in_memory) {
  const Dataset& dataset = DemoDataset();
  DataTermOptions options;  // semantic
  const int n = static_cast<int>(dataset.views.size());
  const ViewMapSource maps = in_memory ? InMemory() : ViewMapSource();
  for (auto _ : state) {
    std::vector<ViewEvidence> evidence(static_cast<size_t>(n));
    tbb::parallel_for(0, n, [&](int v) { evidence[v] = EvidenceOf(dataset, v, options, maps); });
    benchmark::DoNotOptimize(evidence.data());
  }
  ReportRays(state, dataset);
}
BENCHMARK_CAPTURE(BM_PrepareEvidence, files, false)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_PrepareEvidence, mem, true)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Tsdf(benchmark::State& state, bool in_memory) {
  const Dataset& dataset = DemoDataset();
  const GridSpec spec = GridFor(dataset, state.range(0) / 100.0);
  DataTermOptions options;
  options.kind = DataTermKind::kTsdf;
  const ViewMapSource maps = in_memory ? InMemory() : ViewMapSource();
  for (auto _ : state) benchmark::DoNotOptimize(IntegrateTsdf(dataset, spec, options, {}, maps));
  Report(state, dataset, spec);
}

#ifdef SEMREC_HAVE_OPEN3D
namespace o3d = open3d;

// One view as Open3D's Integrate takes it: the depth as a float image (colour
// grey and unused: the volume fuses no colour), intrinsics, world-to-camera.
struct Open3dFrame {
  o3d::geometry::RGBDImage rgbd;
  o3d::camera::PinholeCameraIntrinsic intrinsic;
  Eigen::Matrix4d extrinsic = Eigen::Matrix4d::Identity();
};

Open3dFrame Open3dFrameOf(const Dataset& dataset, const View& view, const FloatImage& depth) {
  const Camera& cam = dataset.CameraOf(view);
  Open3dFrame f;
  f.rgbd.depth_.Prepare(cam.width, cam.height, 1, 4);
  std::memcpy(f.rgbd.depth_.data_.data(), depth.data.data(), depth.data.size() * sizeof(float));
  f.rgbd.color_.Prepare(cam.width, cam.height, 1, 4);
  f.intrinsic = o3d::camera::PinholeCameraIntrinsic(cam.width, cam.height, cam.PinholeK());
  f.extrinsic.topLeftCorner<3, 3>() = view.cam_from_world.RotationMatrix();
  f.extrinsic.topRightCorner<3, 1>() = view.cam_from_world.translation;
  return f;
}

// Open3D's scalable TSDF over all views: the same truncation (3 voxels) and
// voxel size as semrec's TSDF term. `frames` empty: each view's depth EXR is
// read and converted in the loop; else the frames made beforehand.
void IntegrateWithOpen3d(const Dataset& dataset, double voxel_m, const std::vector<Open3dFrame>& frames) {
  DataTermOptions options;
  o3d::pipelines::integration::ScalableTSDFVolume volume(
      voxel_m, options.tsdf_truncation_voxels * voxel_m,
      o3d::pipelines::integration::TSDFVolumeColorType::NoColor);
  for (size_t v = 0; v < dataset.views.size(); ++v) {
    if (frames.empty()) {
      const View& view = dataset.views[v];
      const Open3dFrame f = Open3dFrameOf(dataset, view, ReadDepthMap(view.depth_path));
      volume.Integrate(f.rgbd, f.intrinsic, f.extrinsic);
    } else {
      volume.Integrate(frames[v].rgbd, frames[v].intrinsic, frames[v].extrinsic);
    }
  }
  benchmark::DoNotOptimize(volume.volume_units_.size());
}

// Open3D alone, from the EXR files or from images made beforehand. semrec's
// terms are not timed in the same process: on two cores TBB's and OpenMP's
// idle threads spin against each other, which made Open3D's time vary by 2-3x
// depending on what ran before it (25 Dec). benchmarks/open3d-ratio runs each
// side in processes of its own, interleaved, and prints the ratios.
void BM_Open3d(benchmark::State& state, bool in_memory) {
  const Dataset& dataset = DemoDataset();
  const double voxel_m = state.range(0) / 100.0;
  std::vector<Open3dFrame> frames;
  if (in_memory)
    for (size_t v = 0; v < dataset.views.size(); ++v)
      frames.push_back(Open3dFrameOf(dataset, dataset.views[v], DemoMaps()[v]->depth));
  for (auto _ : state) IntegrateWithOpen3d(dataset, voxel_m, frames);
  ReportRays(state, dataset);  // semrec's voxel-view pairs are not Open3D's work
}
BENCHMARK_CAPTURE(BM_Open3d, Tsdf, false)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Open3d, TsdfInMemory, true)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

BENCHMARK_CAPTURE(BM_Unaries, tvflux, DataTermKind::kTvFlux, false)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Unaries, semantic, DataTermKind::kSemantic, false)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Tsdf, files, false)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Unaries, tvflux_mem, DataTermKind::kTvFlux, true)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Unaries, semantic_mem, DataTermKind::kSemantic, true)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Tsdf, mem, true)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace semrec

BENCHMARK_MAIN();
