#include "pipeline/bench.h"

#include <atomic>
#include <chrono>
#include <ctime>
#include <exception>
#include <fstream>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/core/memory.h"
#include "engine/dataset/load_dataset.h"
#include "engine/eval/eval.h"
#include "engine/version.h"
#include "pipeline/bench_report.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Linux resets the peak RSS (VmHWM) to the current RSS when "5" is written to
// /proc/self/clear_refs; then VmHWM after a pair is that pair's peak.
bool ResetPeakResident() {
  std::ofstream f("/proc/self/clear_refs");
  if (!f) return false;
  f << "5";
  f.flush();
  return static_cast<bool>(f);
}

std::int64_t CurrentResidentBytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
  return 0;
}

// Reads a JSON file written by an earlier run; null when absent or unreadable.
json ReadJsonOrNull(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return nullptr;
  try {
    return json::parse(ReadFileToString(path));
  } catch (const std::exception&) {
    return nullptr;  // a damaged record is recomputed, not trusted
  }
}

// Runs fn(i) for i < n on `jobs` threads, each inside its own TBB arena of
// threads_per_job threads; returns the exception of each item (or null).
std::vector<std::exception_ptr> ParallelFor(int n, int jobs,
                                            const std::function<void(int)>& fn) {
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  const int total = static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  const int workers = std::max(1, std::min(jobs, n));
  const int threads = std::max(1, total / workers);
  std::atomic<int> next{0};
  auto work = [&] {
    tbb::task_arena arena(threads);
    for (int i = next++; i < n; i = next++) {
      try {
        arena.execute([&] { fn(i); });
      } catch (...) {
        errors[static_cast<size_t>(i)] = std::current_exception();
      }
    }
  };
  if (workers == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  return errors;
}

std::string ErrorText(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown error";
  }
}

void RethrowIfCancelled(const std::exception_ptr& e) {
  if (!e) return;
  try {
    std::rethrow_exception(e);
  } catch (const CancelledError&) {
    throw;
  } catch (...) {
  }
}

struct SceneState {
  fs::path dataset, gt;
  json record;
};

SceneState PrepareScene(const BenchScene& scene, const fs::path& out_dir, bool resume) {
  SceneState s;
  if (!scene.synthetic) {
    s.dataset = scene.dataset;
    s.gt = scene.gt;
    s.record = {{"name", scene.name}, {"dataset", s.dataset.string()}, {"gt", s.gt.string()},
                {"synth_s", nullptr}, {"reused", false}};
    return s;
  }
  const fs::path dir = out_dir / "scenes" / scene.name;
  s.dataset = s.gt = dir;
  const fs::path marker = dir / "bench_scene.json";
  const json spec = {{"scene", scene.spec}, {"semrec_version", SEMREC_VERSION}};
  json old = resume ? ReadJsonOrNull(marker) : json(nullptr);
  if (old.is_object() && old.value("key", json()) == spec) {
    SEMREC_LOG_INFO("bench: scene {} already rendered", scene.name);
    s.record = old["record"];
    s.record["reused"] = true;
    return s;
  }
  std::error_code ec;
  fs::remove(marker, ec);
  SynthOptions synth = scene.synth;
  synth.out_dir = dir;
  SEMREC_LOG_INFO("bench: rendering scene {}", scene.name);
  const auto t0 = std::chrono::steady_clock::now();
  const SynthSummary summary = RunSynth(synth);
  s.record = {{"name", scene.name},           {"dataset", dir.string()},
              {"gt", dir.string()},           {"synth_s", SecondsSince(t0)},
              {"views", summary.num_views},   {"gt_voxels", summary.num_voxels},
              {"gt_samples", summary.num_samples},
              {"gt_hidden_samples", summary.num_hidden_samples}};
  WriteTextFileAtomically(marker, json{{"key", spec}, {"record", s.record}}.dump(2) + "\n");
  s.record["reused"] = false;
  return s;
}

// Trains the configuration's prior (when it has one) into out_dir/priors and
// returns the prior option the reconstruction uses.
std::string PreparePrior(const BenchConfiguration& config, const fs::path& out_dir, bool resume,
                         json* record) {
  if (!config.train_prior) return config.reconstruct.prior;
  const fs::path out = out_dir / "priors" / (config.name + ".json");
  const fs::path marker = out_dir / "priors" / (config.name + ".bench.json");
  const json spec = {{"prior", config.spec.value("prior", json())},
                     {"semrec_version", SEMREC_VERSION}};
  json old = resume ? ReadJsonOrNull(marker) : json(nullptr);
  if (old.is_object() && old.value("key", json()) == spec && fs::exists(out)) {
    *record = old["record"];
    return out.string();
  }
  TrainPriorRunOptions o = *config.train_prior;
  o.out = out;
  SEMREC_LOG_INFO("bench: training the prior of {}", config.name);
  const auto t0 = std::chrono::steady_clock::now();
  RunTrainPrior(o);
  *record = {{"configuration", config.name}, {"file", out.string()}, {"train_s", SecondsSince(t0)}};
  WriteTextFileAtomically(marker, json{{"key", spec}, {"record", *record}}.dump(2) + "\n");
  return out.string();
}

json OptionalJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json RunPair(const BenchScene& scene, const SceneState& state, const ReconstructOptions& options,
             const fs::path& dir, bool exclusive_memory) {
  const std::int64_t baseline = CurrentResidentBytes();
  const bool reset = exclusive_memory && ResetPeakResident();
  const auto t0 = std::chrono::steady_clock::now();
  ReconstructResult recon = Reconstruct(LoadDataset(state.dataset), dir / "reconstruction", options);
  const double reconstruct_s = SecondsSince(t0);

  EvalOptions eval;
  eval.gt = state.gt;
  eval.result = dir / "reconstruction" / "labels.vdb";
  eval.json_out = dir / "eval.json";
  if (scene.reproj_view_stride > 0) {
    eval.reproj.views = state.dataset;
    eval.reproj.view_stride = scene.reproj_view_stride;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const EvalReport r = RunEval(eval);
  const double eval_s = SecondsSince(t1);

  json rec;
  rec["metrics"] = {{"f_score", r.f_score},
                    {"precision", r.precision},
                    {"recall", r.recall},
                    {"tau_m", r.tau_m},
                    {"accuracy_median_m", r.surface.accuracy.median_m},
                    {"completeness_median_m", r.surface.completeness.median_m},
                    {"miou", r.volume.miou},
                    {"overall_accuracy", r.volume.overall_accuracy},
                    {"hidden_recall", OptionalJson(r.hidden_recall)},
                    {"reproj_miou", r.reproj ? json(r.reproj->miou) : json(nullptr)}};
  rec["iou"] = json::object();
  for (size_t g = 1; g < r.volume.iou.size(); ++g)
    rec["iou"][r.volume.gt_names[g]] = OptionalJson(r.volume.iou[g]);
  rec["curve"] = {{"tau_m", r.surface.tau_m},
                  {"precision", r.surface.precision},
                  {"recall", r.surface.recall},
                  {"f_score", r.surface.f_score}};
  rec["solver"] = {{"iterations", recon.solver.iterations},
                   {"termination", recon.summary.contains("solver")
                                       ? recon.summary["solver"]["termination"]
                                       : json("none (no solve)")}};
  rec["grid"] = recon.summary.value("grid", json());
  rec["timings_s"] = recon.summary.value("timings_s", json::object());
  rec["timings_s"]["reconstruct"] = reconstruct_s;
  rec["timings_s"]["eval"] = eval_s;
  rec["peak_memory_bytes"] = PeakResidentBytes();
  rec["memory_baseline_bytes"] = baseline;
  rec["memory_scope"] = reset              ? "pair"
                        : exclusive_memory ? "process (peak not resettable here)"
                                           : "process (pairs ran concurrently)";
  return rec;
}

fs::path FindPlotScript(const fs::path& suite) {
  std::vector<fs::path> starts = {fs::absolute(suite).parent_path()};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) starts.push_back(exe.parent_path());
  for (fs::path dir : starts) {
    for (; !dir.empty(); dir = dir.parent_path()) {
      const fs::path candidate = dir / "benchmarks" / "plot_bench.gp";
      if (fs::exists(candidate, ec)) return candidate;
      if (dir == dir.parent_path()) break;
    }
  }
  return {};
}

}  // namespace

bool BenchOptions::Check(std::string* why) const {
  if (out_dir.empty()) {
    if (why) *why = "BenchOptions.out_dir is empty";
    return false;
  }
  if (jobs < 1) {
    if (why) *why = fmt::format("BenchOptions.jobs = {} must be >= 1", jobs);
    return false;
  }
  return true;
}

fs::path BenchPairDir(const fs::path& out_dir, const std::string& configuration,
                      const std::string& scene) {
  return out_dir / "runs" / (configuration + "__" + scene);
}

BenchReport RunBench(const BenchOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  return RunBenchSuite(LoadBenchSuite(options.suite), options);
}

BenchReport RunBenchSuite(const BenchSuite& suite, const BenchOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  const auto t_start = std::chrono::steady_clock::now();
  const std::string started = UtcNow();
  const fs::path& out = options.out_dir;
  fs::create_directories(out);

  // Priors first (cheap, and a bad training file should fail before hours of work).
  std::vector<std::string> priors;
  json prior_records = json::array();
  for (const BenchConfiguration& c : suite.configurations) {
    json rec;
    priors.push_back(PreparePrior(c, out, options.resume, &rec));
    if (!rec.is_null()) prior_records.push_back(rec);
  }

  const int num_scenes = static_cast<int>(suite.scenes.size());
  std::vector<SceneState> scenes(suite.scenes.size());
  const auto scene_errors = ParallelFor(num_scenes, options.jobs, [&](int i) {
    scenes[i] = PrepareScene(suite.scenes[i], out, options.resume);
  });
  for (const auto& e : scene_errors) RethrowIfCancelled(e);

  const int num_configs = static_cast<int>(suite.configurations.size());
  const int num_pairs = num_scenes * num_configs;
  std::vector<json> records(static_cast<size_t>(num_pairs));
  std::vector<bool> reused(static_cast<size_t>(num_pairs), false);
  std::vector<int> todo;
  std::vector<json> keys(static_cast<size_t>(num_pairs));
  std::vector<ReconstructOptions> pair_options(static_cast<size_t>(num_pairs));
  for (int s = 0; s < num_scenes; ++s) {
    for (int c = 0; c < num_configs; ++c) {
      const int p = s * num_configs + c;
      const BenchConfiguration& config = suite.configurations[c];
      const BenchScene& scene = suite.scenes[s];
      records[p] = {{"configuration", config.name}, {"scene", scene.name}};
      if (scene_errors[s]) {
        records[p]["status"] = "failed";
        records[p]["error"] = "scene: " + ErrorText(scene_errors[s]);
        continue;
      }
      ReconstructOptions o = config.reconstruct;
      o.prior = priors[c];
      o.checkpoint_interval = 0;
      o.resume = false;
      o.write_meshes = o.write_interfaces = o.write_slices = false;
      // A rendered scene knows its depth noise; the band follows it (as in
      // `semrec demo`) unless the configuration sets depth_sigma_per_m2.
      if (scene.synthetic && !config.spec.contains("depth_sigma_per_m2")) {
        o.dataterm.depth_sigma_per_m2 = scene.synth.depth_noise.sigma_per_m2;
      }
      pair_options[p] = o;
      keys[p] = {{"scene", scene.spec},
                 {"configuration", config.spec},
                 {"reconstruct_options", o.ToJson()},
                 {"reproj_view_stride", scene.reproj_view_stride},
                 {"semrec_version", SEMREC_VERSION}};
      const json old = options.resume
                           ? ReadJsonOrNull(BenchPairDir(out, config.name, scene.name) / "pair.json")
                           : json(nullptr);
      if (old.is_object() && old.value("status", "") == "done" && old.value("key", json()) == keys[p]) {
        records[p] = old;
        reused[p] = true;
      } else {
        todo.push_back(p);
      }
    }
  }
  SEMREC_LOG_INFO("bench: {} pairs, {} finished earlier, {} to run with {} job(s)", num_pairs,
                  std::count(reused.begin(), reused.end(), true), todo.size(), options.jobs);

  std::mutex log_mutex;
  std::atomic<int> finished{0};
  const bool exclusive = options.jobs == 1 || todo.size() <= 1;
  const auto pair_errors = ParallelFor(static_cast<int>(todo.size()), options.jobs, [&](int t) {
    const int p = todo[t];
    const BenchScene& scene = suite.scenes[p / num_configs];
    const std::string& config = suite.configurations[p % num_configs].name;
    const fs::path dir = BenchPairDir(out, config, scene.name);
    std::error_code ec;
    fs::remove(dir / "pair.json", ec);
    json rec = RunPair(scene, scenes[p / num_configs], pair_options[p], dir, exclusive);
    rec["configuration"] = config;
    rec["scene"] = scene.name;
    rec["status"] = "done";
    rec["key"] = keys[p];
    rec["reconstruct_options"] = pair_options[p].ToJson();
    WriteTextFileAtomically(dir / "pair.json", rec.dump(2) + "\n");
    records[p] = std::move(rec);
    std::lock_guard lock(log_mutex);
    SEMREC_LOG_INFO("bench: [{}/{}] {} on {}: f_score {:.3f}, miou {:.3f}", ++finished, todo.size(),
                    config, scene.name, records[p]["metrics"]["f_score"].get<double>(),
                    records[p]["metrics"]["miou"].get<double>());
  });

  BenchReport report;
  for (size_t t = 0; t < todo.size(); ++t) {
    RethrowIfCancelled(pair_errors[t]);
    if (pair_errors[t]) {
      json& rec = records[static_cast<size_t>(todo[t])];
      rec["status"] = "failed";
      rec["error"] = ErrorText(pair_errors[t]);
      SEMREC_LOG_WARN("bench: {} on {} failed: {}", rec["configuration"].get<std::string>(),
                      rec["scene"].get<std::string>(), rec["error"].get<std::string>());
    }
  }
  for (size_t p = 0; p < records.size(); ++p) {
    if (records[p].value("status", "") == "failed") ++report.num_failed;
    else if (reused[p]) ++report.num_reused;
    else ++report.num_run;
  }
  report.pairs = records;

  json scene_records = json::array();
  for (int s = 0; s < num_scenes; ++s)
    scene_records.push_back(scene_errors[s] ? json{{"name", suite.scenes[s].name},
                                                   {"error", ErrorText(scene_errors[s])}}
                                            : scenes[s].record);
  bool dirty = false;
  const std::string revision = GitRevision(fs::absolute(suite.source).parent_path(), &dirty);

  if (options.plots) {
    const fs::path script = options.plot_script.empty() ? FindPlotScript(suite.source)
                                                        : options.plot_script;
    report.plot_status = script.empty() ? "skipped: benchmarks/plot_bench.gp not found"
                                        : DrawBenchPlots(records, out, script, &report.plots);
    if (report.plot_status != "drawn") SEMREC_LOG_WARN("bench: plots {}", report.plot_status);
  } else {
    report.plot_status = "skipped: plots off";
  }

  json results = {
      {"producer", "semrec bench " SEMREC_VERSION},
      {"suite",
       {{"file", suite.source.string()},
        {"name", suite.name},
        {"description", suite.description},
        {"spec", suite.spec}}},
      {"run",
       {{"git_revision", revision},
        {"git_dirty", dirty},
        {"started_utc", started},
        {"finished_utc", UtcNow()},
        {"wall_s", SecondsSince(t_start)},
        {"jobs", options.jobs},
        {"resume", options.resume},
        {"pairs_run", report.num_run},
        {"pairs_reused", report.num_reused},
        {"pairs_failed", report.num_failed},
        {"plots", report.plot_status},
        {"machine", BenchMachineJson()}}},
      {"priors", prior_records},
      {"scenes", scene_records},
      {"pairs", records}};
  report.results_json = out / "results.json";
  report.results_csv = out / "results.csv";
  report.results_md = out / "results.md";
  WriteTextFileAtomically(report.results_json, results.dump(2) + "\n");
  WriteTextFileAtomically(report.results_csv, FormatBenchCsv(records));
  const std::string md = fmt::format(
      "# {}\n\n{}{}Suite `{}`, git {}{}, {} cores, {:.1f} GiB; best per scene in **bold**.\n\n{}",
      suite.name, suite.description, suite.description.empty() ? "" : "\n\n",
      suite.source.string(), revision, dirty ? " (with local changes)" : "",
      results["run"]["machine"].value("cores", 0),
      results["run"]["machine"].value("memory_bytes", std::int64_t{0}) / 1073741824.0,
      FormatBenchMarkdown(records));
  WriteTextFileAtomically(report.results_md, md);
  return report;
}

}  // namespace semrec
