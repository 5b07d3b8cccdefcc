// `semrec bench` on a tiny suite: results files, agreement with a direct
// reconstruction + RunEval of the same pair, resume, exact reruns, bad suites.
#include "pipeline/bench.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/load_dataset.h"
#include "engine/eval/eval.h"
#include "pipeline/bench_report.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One small town, two configurations, 2 m voxels: well under a second a pair.
json TinySuite() {
  return json::parse(R"({
    "name": "tiny",
    "defaults": {"voxel_size_m": 2.0, "max_iterations": 30, "coarse_levels": 0},
    "scenes": [{"name": "t", "source": "town", "seed": 3, "gt_voxel_size_m": 1.0,
                "town": {"blocks_x": 1, "blocks_y": 1, "trees_per_side": 1, "clutter_per_side": 1},
                "cameras": {"street_views": 3, "orbit_views": 3, "aerial_views": 1,
                            "width_px": 64, "height_px": 48}}],
    "configurations": [{"name": "tvflux", "dataterm": "tvflux"},
                       {"name": "semantic+urban", "dataterm": "semantic", "prior": "urban"}]
  })");
}

fs::path WriteSuite(const fs::path& dir, const json& suite, const std::string& name = "suite.json") {
  const fs::path p = dir / name;
  WriteTextFileAtomically(p, suite.dump(2));
  return p;
}

BenchOptions Options(const fs::path& suite, const fs::path& out) {
  BenchOptions o;
  o.suite = suite;
  o.out_dir = out;
  o.plots = false;  // gnuplot is optional; the plots are checked by hand (docs/benchmarks.md)
  return o;
}

const json& Pair(const BenchReport& r, const std::string& config) {
  for (const json& p : r.pairs)
    if (p["configuration"] == config) return p;
  throw std::runtime_error("no pair " + config);
}

class BenchTest : public ::testing::Test {
 protected:
  void SetUp() override { SetLogLevel("warn"); }
  testing::ScratchDir dir_;
};

TEST_F(BenchTest, WritesResultsThatAgreeWithADirectReconstructionAndEval) {
  const fs::path suite = WriteSuite(dir_.path(), TinySuite());
  const BenchReport r = RunBench(Options(suite, dir_ / "B"));
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_EQ(r.num_run, 2);
  EXPECT_EQ(r.num_failed, 0);
  for (const fs::path& p : {r.results_json, r.results_csv, r.results_md}) EXPECT_TRUE(fs::exists(p)) << p;

  // The same pair computed without the bench: the semantic term, urban prior.
  ReconstructOptions o;
  o.dataterm.kind = DataTermKind::kSemantic;
  o.prior = "urban";
  o.grid.voxel_size_m = 2.0;
  o.solver.max_iterations = 30;
  o.coarse_levels = 0;
  o.checkpoint_interval = 0;
  o.write_meshes = o.write_interfaces = o.write_slices = false;
  const fs::path scene = dir_ / "B" / "scenes" / "t";
  Reconstruct(LoadDataset(scene), dir_ / "direct", o);
  EvalOptions e;
  e.gt = scene;
  e.result = dir_ / "direct" / "labels.vdb";
  e.reproj.views = scene;
  e.reproj.view_stride = 2;  // the default stride of synthetic scenes
  const EvalReport direct = RunEval(e);

  const json& rec = Pair(r, "semantic+urban");
  ASSERT_EQ(rec["status"], "done");
  EXPECT_EQ(rec["metrics"]["f_score"].get<double>(), direct.f_score);
  EXPECT_EQ(rec["metrics"]["precision"].get<double>(), direct.precision);
  EXPECT_EQ(rec["metrics"]["miou"].get<double>(), direct.volume.miou);
  ASSERT_TRUE(direct.hidden_recall && direct.reproj);
  EXPECT_EQ(rec["metrics"]["hidden_recall"].get<double>(), *direct.hidden_recall);
  EXPECT_EQ(rec["metrics"]["reproj_miou"].get<double>(), direct.reproj->miou);
  EXPECT_EQ(rec["iou"]["building"].get<double>(), *direct.volume.iou[2]);
  EXPECT_EQ(rec["curve"]["f_score"].get<std::vector<double>>(), direct.surface.f_score);
  EXPECT_EQ(rec["solver"]["iterations"].get<int>(), 30);
  EXPECT_EQ(rec["memory_scope"], "pair");
  EXPECT_GT(rec["peak_memory_bytes"].get<std::int64_t>(), 0);

  // results.json holds the same records, the machine and the revision.
  const json results = json::parse(ReadFileToString(r.results_json));
  EXPECT_EQ(results["pairs"][1]["metrics"], rec["metrics"]);
  EXPECT_GE(results["run"]["machine"]["cores"].get<int>(), 1);
  EXPECT_TRUE(results["run"]["git_revision"].is_string());

  // The CSV row carries f_score exactly (17 digits), the Markdown one rounded.
  const std::string csv = ReadFileToString(r.results_csv);
  EXPECT_NE(csv.find(fmt::format("t,semantic+urban,done,{:.17g},", direct.f_score)), std::string::npos)
      << csv;
  const std::string md = ReadFileToString(r.results_md);
  EXPECT_NE(md.find(fmt::format("{:.3f}", direct.f_score)), std::string::npos) << md;
  EXPECT_NE(md.find("| t | tvflux |"), std::string::npos);
}

TEST_F(BenchTest, ResumeSkipsFinishedPairsAndRerunsChangedOnes) {
  const fs::path suite = WriteSuite(dir_.path(), TinySuite());
  const BenchReport first = RunBench(Options(suite, dir_ / "B"));
  const fs::path vdb = BenchPairDir(dir_ / "B", "tvflux", "t") / "reconstruction" / "labels.vdb";
  const auto written = fs::last_write_time(vdb);

  const BenchReport again = RunBench(Options(suite, dir_ / "B"));
  EXPECT_EQ(again.num_run, 0);
  EXPECT_EQ(again.num_reused, 2);
  EXPECT_EQ(fs::last_write_time(vdb), written);
  EXPECT_EQ(Pair(again, "tvflux")["metrics"], Pair(first, "tvflux")["metrics"]);

  // A changed configuration reruns that pair only.
  json changed = TinySuite();
  changed["configurations"][1]["smoothness"] = 3.0;
  const BenchReport third = RunBench(Options(WriteSuite(dir_.path(), changed), dir_ / "B"));
  EXPECT_EQ(third.num_run, 1);
  EXPECT_EQ(third.num_reused, 1);
  EXPECT_EQ(fs::last_write_time(vdb), written);

  // --no-resume reruns everything.
  BenchOptions fresh = Options(suite, dir_ / "B");
  fresh.resume = false;
  EXPECT_EQ(RunBench(fresh).num_run, 2);
}

TEST_F(BenchTest, ARerunInANewFolderReproducesTheMetricsWhateverTheJobs) {
  const fs::path suite = WriteSuite(dir_.path(), TinySuite());
  const BenchReport a = RunBench(Options(suite, dir_ / "A"));
  BenchOptions two = Options(suite, dir_ / "B");
  two.jobs = 2;
  const BenchReport b = RunBench(two);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (size_t i = 0; i < a.pairs.size(); ++i) {
    EXPECT_EQ(a.pairs[i]["metrics"], b.pairs[i]["metrics"]) << i;
    EXPECT_EQ(a.pairs[i]["iou"], b.pairs[i]["iou"]) << i;
    EXPECT_EQ(a.pairs[i]["curve"], b.pairs[i]["curve"]) << i;
  }
  EXPECT_EQ(b.pairs[0]["memory_scope"], "process (pairs ran concurrently)");
}

// The message of the FormatError thrown for `suite`.
std::string SuiteError(const fs::path& dir, const json& suite) {
  const fs::path p = WriteSuite(dir, suite, "bad_suite.json");
  try {
    LoadBenchSuite(p);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "no FormatError";
}

TEST_F(BenchTest, BadSuitesFailNamingTheFileAndTheKey) {
  auto expect = [&](json suite, const std::string& key) {
    const std::string what = SuiteError(dir_.path(), suite);
    EXPECT_NE(what.find("bad_suite.json"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  };
  json s = TinySuite();
  s["configurations"][1]["smoothnes"] = 2.0;
  expect(s, "configurations[1].smoothnes");
  s = TinySuite();
  s["configurations"][0]["max_iterations"] = "many";
  expect(s, "configurations[0].max_iterations");
  s = TinySuite();
  s["configurations"][0]["smoothness"] = -1.0;
  expect(s, "smoothness");
  s = TinySuite();
  s["configurations"][0]["dataterm"] = "poisson";
  expect(s, "configurations[0].dataterm");
  s = TinySuite();
  s["scenes"][0]["depth_noise"] = {{"sigma", 0.1}};
  expect(s, "scenes[0].depth_noise.sigma");
  s = TinySuite();
  s["scenes"][0]["source"] = "moon";
  expect(s, "scenes[0].source");
  s = TinySuite();
  s["scenes"][0]["depth_noise"] = {{"outlier_fraction", 2.0}};
  expect(s, "outlier_fraction");
  s = TinySuite();
  s["configurations"][1]["name"] = "tvflux";
  expect(s, "configurations[1].name");
  s = TinySuite();
  s["configurations"][1]["name"] = "a/b";
  expect(s, "configurations[1].name");
  s = TinySuite();
  s.erase("scenes");
  expect(s, "scenes");
  s = TinySuite();
  s["defaults"]["prior"] = 7;
  expect(s, "defaults.prior");
  s = TinySuite();
  s["scenes"][0] = {{"name", "d"}, {"source", "dataset"}, {"dataset", "x"}};
  expect(s, "scenes[0].gt");

  // Not JSON at all, and a file that does not exist.
  testing::WriteBytes(dir_ / "bad_suite.json", "{\"scenes\": [");
  EXPECT_THROW(LoadBenchSuite(dir_ / "bad_suite.json"), FormatError);
  try {
    LoadBenchSuite(dir_ / "missing.json");
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos);
  }
}

TEST_F(BenchTest, PathsAreRelativeToTheSuiteFile) {
  json s = TinySuite();
  s["configurations"][1]["prior"] = "priors/mine.json";
  s["scenes"].push_back({{"name", "d"}, {"source", "dataset"}, {"dataset", "data"}, {"gt", "gt.vdb"}});
  const BenchSuite suite = ParseBenchSuite(s, dir_ / "sub" / "suite.json");
  EXPECT_EQ(suite.configurations[1].reconstruct.prior, (dir_ / "sub" / "priors/mine.json").string());
  EXPECT_EQ(suite.scenes[1].dataset, dir_ / "sub" / "data");
  EXPECT_EQ(suite.scenes[1].gt, dir_ / "sub" / "gt.vdb");
  EXPECT_FALSE(suite.scenes[1].synthetic);
  // Defaults apply, the entry overrides them.
  EXPECT_EQ(suite.configurations[0].reconstruct.solver.max_iterations, 30);
  EXPECT_EQ(suite.configurations[0].reconstruct.grid.voxel_size_m, 2.0);
}

TEST_F(BenchTest, ClassLayerKeysReachTheDataTermOptions) {
  json s = TinySuite();
  s["configurations"][1]["class_offset_sigmas"] = 1.5;
  s["configurations"][1]["free_class_cost_mix"] = 0.25;
  s["configurations"][1]["class_precision_weighting"] = false;
  s["configurations"][1]["evidence_budget_mib"] = 64;
  s["configurations"][1]["band_spread"] = 0.75;
  const BenchSuite suite = ParseBenchSuite(s, dir_ / "suite.json");
  const DataTermOptions& set = suite.configurations[1].reconstruct.dataterm;
  EXPECT_EQ(set.evidence_budget_mib, 64);
  EXPECT_EQ(set.band_spread, 0.75);
  EXPECT_EQ(set.class_offset_sigmas, 1.5);
  EXPECT_EQ(set.free_class_cost_mix, 0.25);
  EXPECT_FALSE(set.class_precision_weighting);
  // The other configuration keeps the defaults.
  const DataTermOptions defaults;
  const DataTermOptions& other = suite.configurations[0].reconstruct.dataterm;
  EXPECT_EQ(other.class_offset_sigmas, defaults.class_offset_sigmas);
  EXPECT_EQ(other.free_class_cost_mix, defaults.free_class_cost_mix);
  EXPECT_EQ(other.class_precision_weighting, defaults.class_precision_weighting);
  EXPECT_EQ(other.band_spread, defaults.band_spread);
  s["configurations"][1]["free_class_cost_mix"] = 2.0;
  try {
    ParseBenchSuite(s, dir_ / "suite.json");
    ADD_FAILURE() << "mix 2 accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("free_class_cost_mix"), std::string::npos) << e.what();
  }
}

TEST(BenchTable, BoldsTheBestValuePerSceneAndColumn) {
  auto pair = [](const std::string& scene, const std::string& config, double f, double t) {
    return json{{"scene", scene}, {"configuration", config}, {"status", "done"},
                {"metrics", {{"f_score", f}}}, {"timings_s", {{"reconstruct", t}}}};
  };
  const std::string md = FormatBenchMarkdown(
      {pair("a", "x", 0.5, 10), pair("a", "y", 0.7, 20), pair("b", "x", 0.2, 5), pair("b", "y", 0.1, 6)});
  EXPECT_NE(md.find("| a | x | 0.500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| a | y | **0.700** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | x | **0.200** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | y | 0.100 |"), std::string::npos) << md;
  // Time: lower is better.
  EXPECT_NE(md.find("| **10.0** |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **5.0** |"), std::string::npos) << md;
}

}  // namespace
}  // namespace semrec
