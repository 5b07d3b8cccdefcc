// Cost of reading a labelled volume (engine/volume): the structure check that
// walks the whole .vdb before OpenVDB reads it, against the whole LoadVolume
// (check + OpenVDB + semrec's value checks). The volume is a 5-label town-like
// slab (ground layer, boxes of building, scattered vegetation) with
// occupancies from the labels, written once by SaveVolume into a temporary
// folder (left there: /tmp/semrec-volume-bench-<pid>).
//
//   build/bin/volume_io_bench
//
// Argument: voxels per side. Counter: file_MB_per_s (file bytes / time).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include "engine/core/label_set.h"
#include "engine/volume/labeled_volume.h"
#include "engine/volume/vdb_file_check.h"
#include "engine/volume/volume_io.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

fs::path VolumeFile(int side) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("semrec-volume-bench-{}", ::getpid());
  const fs::path file = dir / fmt::format("v{}.vdb", side);
  if (fs::exists(file)) return file;
  fs::create_directories(dir);
  GridSpec spec;
  spec.dims = Eigen::Vector3i(side, side, side / 2);
  const auto n = static_cast<size_t>(spec.num_voxels());
  std::vector<std::int32_t> labels(n, 0);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coin(0, 9);
  for (int k = 0; k < spec.dims.z(); ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        int l = 0;
        if (k < 2) l = 1;                                               // ground
        else if ((i / 16 + j / 16) % 3 == 0 && k < side / 4) l = 2;    // buildings
        else if (k < 6 && coin(rng) == 0) l = 3;                       // vegetation
        labels[static_cast<size_t>(i) + side * (static_cast<size_t>(j) + side * k)] = l;
      }
  LabeledVolume v = LabeledVolume::FromDense(spec, labels, LabelSet::DefaultUrban(), {});
  v.SetOccupancyFromLabels();
  SaveVolume(file, v);
  return file;
}

void SetCounters(benchmark::State& state, const fs::path& file) {
  const double mb = static_cast<double>(fs::file_size(file)) / 1e6;
  state.counters["file_MB"] = mb;
  state.counters["file_MB_per_s"] =
      benchmark::Counter(mb * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CheckVdbFileStructure(benchmark::State& state) {
  const fs::path file = VolumeFile(static_cast<int>(state.range(0)));
  for (auto _ : state) CheckVdbFileStructure(file);
  SetCounters(state, file);
}

void BM_LoadVolume(benchmark::State& state) {
  const fs::path file = VolumeFile(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(LoadVolume(file));
  SetCounters(state, file);
}

BENCHMARK(BM_CheckVdbFileStructure)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadVolume)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semrec

BENCHMARK_MAIN();
