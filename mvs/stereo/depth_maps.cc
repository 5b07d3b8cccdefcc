#include "mvs/stereo/depth_maps.h"

#include <atomic>
#include <mutex>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/core/parallel.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/map_io.h"
#include "mvs/stereo/depth_filters.h"
#include "mvs/stereo/plane_sweep.h"
#include "mvs/stereo/stereo_io.h"
#include "mvs/stereo/view_selection.h"

namespace semrec {
namespace fs = std::filesystem;

namespace {

// Runs body(i) for i in [0, n) in parallel, one task per index, reporting
// each finished index to the callback; stops taking new work once cancelled
// and returns how many views it left out (core/parallel.h). A failing view
// rethrows the error of the lowest index.
template <typename Body>
int ForEachView(int n, std::atomic<int>* done, int total, const StereoProgressCallback& callback,
                std::atomic<bool>* cancelled, Body body) {
  std::mutex mutex;
  return ParallelForEachIndexUntilCancelled(n, cancelled, [&](int i) {
    body(i);
    const int d = ++*done;
    if (callback) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!callback(d, total)) cancelled->store(true);
    }
  });
}

}  // namespace

DepthMapsSummary ComputeDepthMaps(const Dataset& dataset, const fs::path& root,
                                  const PlaneSweepOptions& options,
                                  const StereoProgressCallback& callback) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("plane-sweep options: " + why);
  ScopedTimer timer("stereo");
  DepthMapsSummary summary;
  const int num_views = static_cast<int>(dataset.views.size());
  std::vector<int> todo;
  for (int v = 0; v < num_views; ++v) {
    const std::string& name = dataset.views[v].name;
    const bool exists = fs::exists(SemrecMapPath(root, MapKind::kDepth, name)) &&
                        fs::exists(SemrecMapPath(root, MapKind::kConfidence, name));
    if (exists && !options.overwrite) {
      ++summary.skipped;
    } else {
      todo.push_back(v);
    }
  }
  if (todo.empty()) return summary;

  // Neighbours, then every image any of them needs, loaded once.
  std::vector<std::vector<int>> neighbors(num_views);
  std::vector<char> needed(num_views, 0);
  std::vector<int> work;
  for (int v : todo) {
    neighbors[v] = SelectNeighbors(dataset, v, options);
    if (neighbors[v].empty()) {
      SEMREC_LOG_WARN("stereo: view '{}' has no neighbour view; no depth map", dataset.views[v].name);
      ++summary.without_neighbors;
      continue;
    }
    work.push_back(v);
    needed[v] = 1;
    for (int n : neighbors[v]) needed[n] = 1;
  }
  std::vector<std::optional<StereoView>> images(num_views);
  ParallelForEachIndex(num_views, [&](int v) {
    if (needed[v]) images[v] = LoadStereoView(dataset, v);
  });

  const int num_work = static_cast<int>(work.size());
  const bool consistency = options.min_consistent_views > 0;
  const int total = consistency ? 2 * num_work : num_work;
  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  Progress progress("stereo", static_cast<std::uint64_t>(total));
  // Pass 1: raw maps on the pinhole grid of each view.
  std::vector<StereoResult> raw(num_views);
  const int skipped_raw = ForEachView(num_work, &done, total, callback, &cancelled, [&](int i) {
    const int v = work[i];
    std::vector<StereoView> nbrs;
    for (int n : neighbors[v]) nbrs.push_back(*images[n]);
    raw[v] = ComputeDepthMap(*images[v], nbrs, ComputeViewDepthRange(dataset, v, options), dataset.up,
                             options);
    progress.Advance();
  });
  if (skipped_raw > 0) throw CancelledError("stereo: cancelled; no depth map was written");

  // Pass 2: consistency against the neighbours' raw maps (or their maps on
  // disk when they were skipped), speckles, resampling, writing.
  std::vector<FloatImage> disk(num_views);
  std::vector<Camera> pinhole(num_views);
  for (int v = 0; v < num_views; ++v) {
    if (!needed[v]) continue;
    pinhole[v] = images[v]->camera;
    if (consistency && raw[v].depth.empty()) {
      const fs::path p = SemrecMapPath(root, MapKind::kDepth, dataset.views[v].name);
      if (fs::exists(p)) disk[v] = ReadDepthMap(p);
    }
  }
  std::atomic<std::int64_t> valid{0}, pixels{0};
  std::atomic<int> written{0};
  const int skipped_written = ForEachView(num_work, &done, total, callback, &cancelled, [&](int i) {
    const int v = work[i];
    StereoResult r = raw[v];
    if (consistency) {
      std::vector<DepthView> nbrs;
      for (int n : neighbors[v]) {
        if (!raw[n].depth.empty()) {
          nbrs.push_back({&pinhole[n], dataset.views[n].cam_from_world, &raw[n].depth});
        } else if (!disk[n].empty()) {
          nbrs.push_back({&dataset.CameraOf(dataset.views[n]), dataset.views[n].cam_from_world, &disk[n]});
        }
      }
      FilterByConsistency(pinhole[v], dataset.views[v].cam_from_world, nbrs,
                          std::min<int>(options.min_consistent_views, static_cast<int>(nbrs.size())),
                          options.consistency_rel_depth, &r.depth, &r.confidence);
      RemoveSpeckles(&r.depth, &r.confidence, options.speckle_max_px, options.speckle_rel_depth);
      progress.Advance();
    }
    // A view that started is written whole: a cancel stops only views not begun.
    const Camera& camera = dataset.CameraOf(dataset.views[v]);
    const FloatImage depth = ResampleToCamera(r.depth, camera);
    const FloatImage conf = ResampleToCamera(r.confidence, camera);
    std::int64_t n_valid = 0;
    for (float z : depth.data) n_valid += z > 0 ? 1 : 0;
    WriteConfidenceMap(SemrecMapPath(root, MapKind::kConfidence, dataset.views[v].name), conf);
    WriteDepthMap(SemrecMapPath(root, MapKind::kDepth, dataset.views[v].name), depth);
    valid += n_valid;
    pixels += static_cast<std::int64_t>(depth.data.size());
    ++written;
  });
  progress.Finish();
  summary.valid_px = valid.load();
  summary.total_px = pixels.load();
  summary.computed = written.load();
  summary.seconds = timer.ElapsedSeconds();
  if (skipped_written > 0)
    throw CancelledError(fmt::format("stereo: cancelled after {} of {} views", summary.computed,
                                     num_work));
  return summary;
}

}  // namespace semrec
