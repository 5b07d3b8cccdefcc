// Every stage, run with --threads 1 and --threads 2 on the same tiny inputs,
// must write byte-identical outputs (DEVELOPERS.md: deterministic whatever
// the thread count). JSON reports are compared after removing what measures
// the run rather than the result: timings (keys ending in "_s"), start/end
// clock times ("_utc"), process memory, the output folder's own path, and the
// "0.06 s (5e6 vox-it/s)" tail of solver reports. Every .vdb carries a
// content-derived UUID (engine/volume/vdb_file_check.h), so it is compared
// byte for byte too. `semrec scores` with the CamVid network needs ../shared
// (skipped without it). SfM through the real COLMAP is covered by
// ColmapReproducible.* (tests/mvs/sfm), not here.
#include <cstdint>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Timings, clock times and process memory: properties of the run.
bool IsMeasurementKey(const std::string& key) {
  return (key.size() > 2 && key.ends_with("_s")) || key.ends_with("_utc") ||
         key.starts_with("peak_") || key == "memory_baseline_bytes";
}

// The JSON without run measurements (see the file comment).
json WithoutMeasurements(const json& j) {
  static const std::regex kReportTime(R"(, [0-9.e+-]+ s \([^)]*\)$)");
  if (j.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : j.items())
      if (!IsMeasurementKey(k)) out[k] = WithoutMeasurements(v);
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(WithoutMeasurements(v));
    return out;
  }
  if (j.is_string()) return std::regex_replace(j.get<std::string>(), kReportTime, "");
  return j;
}

// A CSV table without the measurement columns.
std::string CsvWithoutMeasurements(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (keep.empty())
      for (const auto& c : cells) keep.push_back(!IsMeasurementKey(c) && c != "peak_mib");
    for (size_t i = 0; i < cells.size(); ++i)
      if (i >= keep.size() || keep[i]) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

// Relative path -> content of every file under `root`, JSON and CSV normalised.
std::map<std::string, std::string> Contents(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::string bytes = ReadFileToString(e.path());
    const auto ext = e.path().extension();
    if (ext == ".md") continue;  // the same tables as results.csv, with timings
    if (ext == ".json" || ext == ".csv") {
      // Reports name the output folder, which differs between the two runs.
      const std::string root_text = root.string();
      for (size_t at; (at = bytes.find(root_text)) != std::string::npos;)
        bytes.replace(at, root_text.size(), "{out}");
    }
    if (ext == ".json") bytes = WithoutMeasurements(json::parse(bytes)).dump(1);
    if (ext == ".csv") bytes = CsvWithoutMeasurements(bytes);
    files[fs::relative(e.path(), root).string()] = bytes;
  }
  return files;
}

// Same file names, same (normalised) bytes; names each differing file.
void ExpectSameOutputs(const fs::path& one_thread, const fs::path& two_threads) {
  const auto a = Contents(one_thread), b = Contents(two_threads);
  ASSERT_FALSE(a.empty()) << one_thread;
  std::vector<std::string> names_a, names_b;
  for (const auto& [n, _] : a) names_a.push_back(n);
  for (const auto& [n, _] : b) names_b.push_back(n);
  ASSERT_EQ(names_a, names_b);
  for (const auto& [name, bytes] : a)
    EXPECT_EQ(Fnv1a(bytes), Fnv1a(b.at(name)))
        << name << " differs between --threads 1 and --threads 2";
}

std::string RunSemrecOk(const std::string& args) {
  std::string out;
  EXPECT_EQ(testing::RunSemrec(args, &out), 0) << "semrec " << args << "\n" << out;
  return out;
}

// Both thread counts: semrec --threads N <args with {out} -> dir/tN>.
void RunBoth(const fs::path& dir, const std::string& args_with_out) {
  for (int threads : {1, 2}) {
    std::string args = args_with_out;
    const std::string out = (dir / ("t" + std::to_string(threads))).string();
    for (size_t at; (at = args.find("{out}")) != std::string::npos;) args.replace(at, 5, out);
    RunSemrecOk("--threads " + std::to_string(threads) + " " + args);
  }
}

const char* kTinyTown =
    " --blocks-x 1 --blocks-y 1 --street-views 3 --orbit-views 3 --aerial-views 1"
    " --width 64 --height 48 --voxel-size 0.5";

fs::path MakeTown(const fs::path& dir) {
  RunSemrecOk("--threads 2 synth --out " + (dir / "town").string() + kTinyTown);
  return dir / "town";
}

std::string Reconstruct(const fs::path& town) {
  return "reconstruct " + town.string() +
         " --out {out} --voxel-size 1.0 --iterations 80 --checkpoint-interval 0";
}

TEST(Determinism, SynthIsIdenticalForOneAndTwoThreads) {
  testing::ScratchDir dir;
  RunBoth(dir.path(), std::string("synth --out {out}") + kTinyTown);
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

TEST(Determinism, ReconstructIsIdenticalForOneAndTwoThreads) {
  testing::ScratchDir dir;
  const fs::path town = MakeTown(dir.path());
  RunBoth(dir.path(), Reconstruct(town));
  // labels.vdb, meshes/*.ply, slices/*.png, options.json, summary.json.
  ASSERT_TRUE(fs::exists(dir / "t1" / "labels.vdb"));
  ASSERT_TRUE(fs::is_directory(dir / "t1" / "meshes"));
  ASSERT_TRUE(fs::is_directory(dir / "t1" / "slices"));
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

TEST(Determinism, ReconstructWithTheUrbanPriorAndTsdfIsIdentical) {
  testing::ScratchDir dir;
  const fs::path town = MakeTown(dir.path());
  RunBoth(dir.path(), Reconstruct(town) + " --prior urban --no-slices");
  ExpectSameOutputs(dir / "t1", dir / "t2");
  fs::remove_all(dir / "t1");
  fs::remove_all(dir / "t2");
  RunBoth(dir.path(), Reconstruct(town) + " --dataterm tsdf --no-slices");
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

TEST(Determinism, EvalAndTrainPriorAreIdenticalForOneAndTwoThreads) {
  testing::ScratchDir dir;
  const fs::path town = MakeTown(dir.path());
  RunSemrecOk("--threads 2 " + [&] {
    std::string a = Reconstruct(town);
    return a.replace(a.find("{out}"), 5, (dir / "rec").string()) + " --no-meshes --no-slices";
  }());
  fs::create_directories(dir / "t1");
  fs::create_directories(dir / "t2");
  RunBoth(dir.path(), "eval --gt " + town.string() + " --result " + (dir / "rec" / "labels.vdb").string() +
                          " --views " + town.string() + " --json {out}/eval.json");
  RunBoth(dir.path(), "train-prior --mesh " + (town / "gt_mesh.ply").string() +
                          " --out {out}/prior.json");
  ASSERT_TRUE(fs::exists(dir / "t1" / "eval.json"));
  ASSERT_TRUE(fs::exists(dir / "t1" / "prior.json"));
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

// The object prior: trained .vdb (content-derived UUID) and a reconstruction
// with it (polytopes, estimated pose).
TEST(Determinism, ObjectPriorTrainingAndUseAreIdenticalForOneAndTwoThreads) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "box.obj",
                      "v -1.5 -0.6 0\nv 1.5 -0.6 0\nv 1.5 0.6 0\nv -1.5 0.6 0\n"
                      "v -1.5 -0.6 1\nv 1.5 -0.6 1\nv 1.5 0.6 1\nv -1.5 0.6 1\n"
                      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                      "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  RunSemrecOk("--threads 2 synth --mesh " + (dir / "box.obj").string() +
              " --label car --mesh-margin 1 --voxel-size 0.25 --street-views 0 --orbit-views 4"
              " --orbit-height 3 --aerial-views 1 --width 64 --height 48 --out " + (dir / "scene").string());
  fs::create_directories(dir / "t1");
  fs::create_directories(dir / "t2");
  RunBoth(dir.path(), "train-prior --object-meshes " + (dir / "box.obj").string() +
                          " --mesh-up-axis 2 --directions-level 1 --voxel-size 0.25 --out {out}/box.vdb");
  ExpectSameOutputs(dir / "t1", dir / "t2");
  fs::copy_file(dir / "t1" / "box.vdb", dir / "box.vdb");
  fs::remove_all(dir / "t1");
  fs::remove_all(dir / "t2");
  RunBoth(dir.path(), "reconstruct " + (dir / "scene").string() + " --out {out} --voxel-size 0.25 --iterations 60"
                          " --checkpoint-interval 0 --no-slices --object-prior " + (dir / "box.vdb").string());
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

TEST(Determinism, BenchTablesAreIdenticalForOneAndTwoThreads) {
  testing::ScratchDir dir;
  const fs::path suite = dir / "suite.json";
  WriteTextFileAtomically(suite, R"({"name": "tiny", "description": "determinism test",
 "defaults": {"voxel_size_m": 1.0, "max_iterations": 60, "coarse_levels": 1, "coarse_iterations": 30},
 "scenes": [{"name": "town", "source": "town", "seed": 1, "gt_voxel_size_m": 0.5,
             "town": {"blocks_x": 1, "blocks_y": 1},
             "cameras": {"street_views": 3, "orbit_views": 3, "aerial_views": 1,
                         "width_px": 64, "height_px": 48}}],
 "configurations": [{"name": "tsdf", "dataterm": "tsdf"},
                    {"name": "semantic", "dataterm": "semantic", "prior": "urban"}]})");
  RunBoth(dir.path(), "bench " + suite.string() + " --out {out} --no-plots");
  ASSERT_TRUE(fs::exists(dir / "t1" / "results.csv"));
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

TEST(Determinism, StereoDepthMapsAreIdenticalForOneAndTwoThreads) {
  testing::ScratchDir dir;
  // Orbit views at 160x120: the tiny town's 64x48 frames give no depth at all.
  const fs::path town = dir / "orbit";
  RunSemrecOk("synth --out " + town.string() +
              " --blocks-x 1 --blocks-y 1 --street-views 0 --orbit-views 8 --aerial-views 0"
              " --width 160 --height 120 --voxel-size 0.5");
  RunBoth(dir.path(), "stereo " + town.string() + " --out {out} --planes 32 --neighbors 2 --best-k 1");
  // Not vacuous: some pixels get a depth (completeness 8.7% here).
  const std::string report = RunSemrecOk("stereo " + town.string() + " --out " +
                                         (dir / "t1").string() + " --gt " +
                                         (town / "gt" / "depth").string());
  EXPECT_NE(report.find("completeness"), std::string::npos) << report;
  EXPECT_EQ(report.find("completeness 0.0%"), std::string::npos) << report;
  ASSERT_TRUE(fs::is_directory(dir / "t1" / "depth"));
  ASSERT_TRUE(fs::is_directory(dir / "t1" / "confidence"));
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

// The ESPNet CamVid network through OpenCV's DNN module on two frames: the
// score maps (half-float EXR) must not depend on the thread count.
TEST(Determinism, NetworkScoresAreIdenticalForOneAndTwoThreads) {
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SEMREC_REQUIRE_SHARED_DATA("models");
  testing::ScratchDir dir;
  RunSemrecOk("convert '" + (testing::SharedDataDir() / "camvid_0016E5" / "colmap_sparse").string() +
              "' --out '" + (dir / "ws").string() + "' --to semrec");
  // Two views, no points: keep the first two images of the COLMAP text model.
  std::istringstream in(ReadFileToString(dir / "ws" / "sparse" / "images.txt"));
  std::string kept, line;
  for (int n = 0; n < 4 && std::getline(in, line);)
    if (!line.starts_with("#")) {
      kept += line + "\n";
      ++n;
    }
  WriteTextFileAtomically(dir / "ws" / "sparse" / "images.txt", kept);
  WriteTextFileAtomically(dir / "ws" / "sparse" / "points3D.txt", "");
  RunBoth(dir.path(), "scores '" + (dir / "ws").string() + "' --model '" +
                          (fs::path(SEMREC_SOURCE_DIR) / "mvs" / "models" / "espnet_camvid_480x360.json").string() +
                          "' --model-dir '" + (testing::SharedDataDir() / "models").string() +
                          "' --out {out}");
  ASSERT_EQ(Contents(dir / "t1").size(), 2u);
  ExpectSameOutputs(dir / "t1", dir / "t2");
}

}  // namespace
}  // namespace semrec
