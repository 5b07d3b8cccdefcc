#include "mvs/sfm/colmap_runner.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/colmap_model.h"
#include "mvs/sfm/colmap_database.h"
#include "mvs/sfm/match_list.h"
#include "tests/mvs/sfm/fake_colmap.h"
#include "tests/mvs/sfm/synthetic_features.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

// A folder of `n` image files (the fake never decodes them) and a COLMAP model
// registering the first `registered` of them.
void MakeInputs(const fs::path& images, const fs::path& model, int n, int registered) {
  Dataset d;
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, 64, 48, {50, 50, 32, 24});
  for (int i = 0; i < n; ++i) {
    const std::string name = fmt::format("frame_{:03d}.png", i);
    testing::WriteBytes(images / name, "not decoded by the fake");
    if (i >= registered) continue;
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.name = name;
    v.camera_id = 1;
    v.cam_from_world.translation = Eigen::Vector3d(-0.1 * i, 0, 0);
    d.views.push_back(v);
  }
  WriteColmapModel(d, model, ColmapModelFormat::kText);
}

ColmapOptions FakeOptions(const testing::FakeColmap& fake) {
  ColmapOptions o;
  o.colmap_path = fake.script.string();
  o.num_threads = 1;
  return o;
}

TEST(ColmapRunner, FailingStepIsNamedWithColmapsMessage) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path(), "mapper", "ERROR: failed to create sparse model");
  MakeInputs(dir / "images", fake.model, 3, 3);
  ColmapRunner runner(dir / "ws", dir / "images", FakeOptions(fake));
  EXPECT_EQ(runner.matcher(), MatcherKind::kExhaustive);  // 3 images
  try {
    runner.Run();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'mapper'"), std::string::npos) << what;
    EXPECT_NE(what.find("ERROR: failed to create sparse model"), std::string::npos) << what;
    EXPECT_NE(what.find("exit status 1"), std::string::npos) << what;
    EXPECT_NE(what.find("mapper.log"), std::string::npos) << what;
  }
  // The finished steps are recorded, the failed one is not, and it left no model.
  const auto steps = nlohmann::json::parse(ReadFileToString(dir / "ws" / "steps.json"));
  EXPECT_TRUE(steps.contains("feature_extractor"));
  EXPECT_TRUE(steps.contains("matcher"));
  EXPECT_FALSE(steps.contains("mapper"));
  EXPECT_FALSE(fs::exists(dir / "ws" / "sparse" / "0"));
  EXPECT_NE(ReadFileToString(dir / "ws" / "logs" / "mapper.log").find("failed to create"), std::string::npos);
}

TEST(ColmapRunner, RerunSkipsFinishedStepsAndRedoesChangedOnes) {
  testing::ScratchDir dir;
  auto fake = testing::WriteFakeColmap(dir.path(), "mapper", "ERROR: boom");
  MakeInputs(dir / "images", fake.model, 4, 4);
  EXPECT_THROW(ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run(), Error);
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"feature_extractor", "matches_importer", "mapper"}));

  fs::remove(fake.calls);
  fake = testing::WriteFakeColmap(dir.path());  // now every step succeeds
  const fs::path undistorted = ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run();
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"mapper", "image_undistorter"}));
  EXPECT_EQ(ReadColmapModel(undistorted / "sparse").views.size(), 4u);

  fs::remove(fake.calls);
  ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run();
  EXPECT_TRUE(fake.Calls().empty());

  // A different camera model invalidates everything from feature extraction on.
  ColmapOptions other = FakeOptions(fake);
  other.camera_model = "OPENCV";
  ColmapRunner(dir / "ws", dir / "images", other).Run();
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"feature_extractor", "matches_importer", "mapper",
                                                    "image_undistorter"}));
}

TEST(ColmapRunner, FastSfmRunsColmapsOwnMatcherAndAMultiThreadedMapper) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 3, 3);
  ColmapOptions o = FakeOptions(fake);
  o.reproducible = false;
  o.num_threads = 2;
  ColmapRunner(dir / "ws", dir / "images", o).Run();
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"feature_extractor", "exhaustive_matcher", "mapper",
                                                    "image_undistorter"}));
  const std::string args = ReadFileToString(fake.args);
  EXPECT_NE(args.find("--Mapper.num_threads 2"), std::string::npos) << args;
  EXPECT_EQ(args.find("--random_seed"), std::string::npos) << args;
}

void InsertImage(const fs::path& path, int id, const std::string& name, const ImageFeatures& f) {
  testing::InsertColmapImage(path, id, name, f.xy, 2, f.descriptors);
}

TEST(ColmapRunner, ReproducibleRunNumbersImagesMatchesExactlyAndMapsOnOneThread) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 3, 3);
  // The extractor's database: ids in the order threads finished; frames 0 and
  // 1 share 120 points, frame 2 sees other things. Each image's first 5
  // keypoints lie on the edge of its 640x480 camera (left out of matching),
  // so the shared points are keypoints 5.. in the database.
  const testing::TwoViews shared = testing::MakeTwoViews(120, 40, 1);
  const testing::TwoViews other = testing::MakeTwoViews(0, 150, 2);
  std::mt19937 rng(9);
  auto with_edge = [&](const ImageFeatures& f) {
    ImageFeatures out;
    for (int k = 0; k < 5; ++k) testing::AddKeypoint(&out, 0.2, 40.0 * k, testing::RandomDescriptor(rng));
    out.xy.insert(out.xy.end(), f.xy.begin(), f.xy.end());
    out.descriptors.insert(out.descriptors.end(), f.descriptors.begin(), f.descriptors.end());
    return out;
  };
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(fake.database.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "INSERT INTO cameras VALUES (1, 1, 640, 480, NULL, 0)", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  InsertImage(fake.database, 1, "frame_001.png", with_edge(shared.b));
  InsertImage(fake.database, 2, "frame_002.png", with_edge(other.a));
  InsertImage(fake.database, 3, "frame_000.png", with_edge(shared.a));

  auto run = [&](const fs::path& ws, int threads) {
    ColmapOptions o = FakeOptions(fake);
    o.num_threads = threads;
    ColmapRunner(ws, dir / "images", o).Run();
    return ReadFileToString(ws / "matches.txt");
  };
  const std::string list = run(dir / "ws1", 1);
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"feature_extractor", "matches_importer", "mapper",
                                                    "image_undistorter"}));
  const std::string args = ReadFileToString(fake.args);
  EXPECT_NE(args.find("--match_type inliers"), std::string::npos) << args;
  EXPECT_NE(args.find("--Mapper.num_threads 1 --random_seed 0"), std::string::npos) << args;
  EXPECT_EQ(ReadFileToString(fake.imported), list);

  // Images numbered by name, features with them.
  const ColmapDatabase db(dir / "ws1" / "database.db");
  const auto images = db.Images();
  ASSERT_EQ(images.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(images[i].image_id, i + 1) << images[i].name;
  EXPECT_EQ(db.Features(1).xy, with_edge(shared.a).xy);
  // Only the pair that shares points is imported, with the planted matches.
  const auto entries = ReadMatchList(dir / "ws1" / "matches.txt");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].name1, "frame_000.png");
  EXPECT_EQ(entries[0].name2, "frame_001.png");
  int planted = 0;  // database indices: the planted point k is keypoint k + 5 in both
  for (const auto& [i, j] : entries[0].matches) planted += (i == j && i >= 5 && i < shared.num_shared + 5);
  EXPECT_GE(planted, 115);
  EXPECT_EQ(static_cast<int>(entries[0].matches.size()), planted);

  // Rerun: nothing to do. Another workspace on two threads: the same list.
  fs::remove(fake.calls);
  EXPECT_EQ(run(dir / "ws1", 1), list);
  EXPECT_TRUE(fake.Calls().empty());
  EXPECT_EQ(run(dir / "ws2", 2), list);

  // Another matcher setting: matched and imported again, mapped again.
  fs::remove(fake.calls);
  ColmapOptions stricter = FakeOptions(fake);
  stricter.exact_matcher.max_ratio = 0.5;
  ColmapRunner(dir / "ws1", dir / "images", stricter).Run();
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"matches_importer", "mapper", "image_undistorter"}));
}

TEST(ColmapRunner, SwitchingMatchersStartsFromAnEmptyMatchTable) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 3, 3);
  ColmapRunner(dir / "ws", dir / "images", FakeOptions(fake)).Run();
  ASSERT_TRUE(fs::exists(dir / "ws" / "matches.txt"));
  // What the importer would have written (the fake writes nothing).
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open((dir / "ws" / "database.db").c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "INSERT INTO two_view_geometries (pair_id, rows, cols, config) VALUES (7, 0, 2, 2)",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  ColmapOptions fast = FakeOptions(fake);
  fast.reproducible = false;
  fs::remove(fake.calls);
  ColmapRunner(dir / "ws", dir / "images", fast).Run();
  // COLMAP's matcher would skip pairs it finds: semrec's matches are gone first.
  EXPECT_EQ(fake.Calls(), (std::vector<std::string>{"exhaustive_matcher", "mapper", "image_undistorter"}));
  EXPECT_EQ(ColmapDatabase(dir / "ws" / "database.db").NumMatchRows(), 0);
  EXPECT_FALSE(fs::exists(dir / "ws" / "matches.txt"));
}

TEST(ColmapRunner, TooFewRegisteredImagesFail) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 5, 2);
  ColmapOptions o = FakeOptions(fake);
  o.min_registered_images = 3;
  try {
    ColmapRunner(dir / "ws", dir / "images", o).Run();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("registered only 2 of the 5 images"), std::string::npos) << e.what();
  }
}

TEST(ColmapRunner, MissingExecutableIsNamed) {
  testing::ScratchDir dir;
  const auto fake = testing::WriteFakeColmap(dir.path());
  MakeInputs(dir / "images", fake.model, 3, 3);
  ColmapOptions o;
  o.colmap_path = (dir / "no-such-colmap").string();
  try {
    ColmapRunner(dir / "ws", dir / "images", o).ExtractFeatures();
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'feature_extractor'"), std::string::npos) << what;
    EXPECT_NE(what.find("no-such-colmap"), std::string::npos) << what;
  }
}

TEST(ColmapRunner, OptionsAreChecked) {
  ColmapOptions o;
  std::string why;
  EXPECT_TRUE(o.Check(&why));
  o.num_threads = 0;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("num_threads"), std::string::npos);
  o = ColmapOptions{};
  o.camera_model = "PINHOLE; rm -rf /";
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("camera_model"), std::string::npos);
}

}  // namespace
}  // namespace semrec
