#include "mvs/sfm/colmap_database.h"

#include <gtest/gtest.h>

#include <sqlite3.h>

#include <string>

#include "engine/core/errors.h"
#include "tests/mvs/sfm/fake_colmap.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

void Exec(const fs::path& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "") << " in " << sql;
  sqlite3_free(error);
  sqlite3_close(db);
}

// An image with `n` keypoints of `cols` floats (x = 10 k + id, y = k) and
// descriptors whose bytes are id + k.
void AddImage(const fs::path& path, int id, const std::string& name, int n, int cols = 6) {
  std::vector<float> kp(static_cast<size_t>(n) * cols, 1.0f);
  std::vector<std::uint8_t> desc(static_cast<size_t>(n) * 128);
  for (int k = 0; k < n; ++k) {
    kp[k * cols] = static_cast<float>(10 * k + id);
    kp[k * cols + 1] = static_cast<float>(k);
    for (int b = 0; b < 128; ++b) desc[k * 128 + b] = static_cast<std::uint8_t>(id + k);
  }
  testing::InsertColmapImage(path, id, name, kp, cols, desc);
}

TEST(ColmapDatabase, ReadsImagesByNameAndTheirFeatures) {
  testing::ScratchDir dir;
  const fs::path path = dir / "database.db";
  testing::WriteEmptyColmapDatabase(path);
  AddImage(path, 1, "b.jpg", 3);
  AddImage(path, 2, "a.jpg", 2, 2);
  AddImage(path, 3, "c.jpg", 0);
  const ColmapDatabase db(path);
  const auto images = db.Images();
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0].name, "a.jpg");
  EXPECT_EQ(images[0].image_id, 2);
  EXPECT_EQ(images[2].name, "c.jpg");
  const ImageFeatures b = db.Features(1);  // 6 floats per keypoint: x, y taken
  ASSERT_EQ(b.size(), 3);
  EXPECT_EQ(b.xy, (std::vector<float>{1, 0, 11, 1, 21, 2}));
  EXPECT_EQ(b.descriptors[128 * 2 + 5], 3);
  const ImageFeatures a = db.Features(2);  // 2 floats per keypoint
  EXPECT_EQ(a.xy, (std::vector<float>{2, 0, 12, 1}));
  EXPECT_EQ(db.Features(3).size(), 0);
  EXPECT_EQ(db.NumMatchRows(), 0);
}

TEST(ColmapDatabase, NumbersImagesByNameWithTheirFeatures) {
  testing::ScratchDir dir;
  const fs::path path = dir / "database.db";
  testing::WriteEmptyColmapDatabase(path);
  // Ids in the order extraction threads finished.
  AddImage(path, 1, "frame_2.png", 4);
  AddImage(path, 2, "frame_0.png", 2);
  AddImage(path, 3, "frame_1.png", 3);
  {
    ColmapDatabase db(path);
    db.NumberImagesByName();
  }
  const ColmapDatabase db(path);
  const auto images = db.Images();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(images[i].name, "frame_" + std::to_string(i) + ".png");
    EXPECT_EQ(images[i].image_id, i + 1);
  }
  // frame_0 was image 2: its keypoints (x = 10 k + 2) and bytes (2 + k) moved with it.
  const ImageFeatures f0 = db.Features(1);
  ASSERT_EQ(f0.size(), 2);
  EXPECT_EQ(f0.xy[2], 12.0f);
  EXPECT_EQ(f0.descriptors[128], 3);
  EXPECT_EQ(db.Features(3).size(), 4);
  // The next image COLMAP adds gets id 4.
  Exec(path, "INSERT INTO images (name, camera_id) VALUES ('frame_3.png', 1)");
  EXPECT_EQ(ColmapDatabase(path).Images().back().image_id, 4);
}

TEST(ColmapDatabase, RenumberingRefusesADatabaseWithMatchesAndClearMatchesEmptiesThem) {
  testing::ScratchDir dir;
  const fs::path path = dir / "database.db";
  testing::WriteEmptyColmapDatabase(path);
  AddImage(path, 2, "a.jpg", 1);
  AddImage(path, 1, "b.jpg", 1);
  Exec(path, "INSERT INTO matches VALUES (" + std::to_string(ColmapPairId(2, 1)) + ", 0, 2, NULL)");
  Exec(path, "INSERT INTO two_view_geometries (pair_id, rows, cols, config) VALUES (7, 0, 2, 2)");
  ColmapDatabase db(path);
  EXPECT_EQ(db.NumMatchRows(), 2);
  EXPECT_THROW(db.NumberImagesByName(), ValueError);
  EXPECT_EQ(db.Images()[0].image_id, 2);  // unchanged
  db.ClearMatches();
  EXPECT_EQ(db.NumMatchRows(), 0);
  db.NumberImagesByName();
  EXPECT_EQ(db.Images()[0].image_id, 1);
  EXPECT_EQ(ColmapPairId(1, 2), ColmapPairId(2, 1));
  EXPECT_EQ(ColmapPairId(1, 2), 2147483647LL + 2);
}

TEST(ColmapDatabase, BadFilesAreNamed) {
  testing::ScratchDir dir;
  auto expect_error = [](const fs::path& p, const std::string& part) {
    try {
      ColmapDatabase db(p);
      FAIL() << "expected an error for " << p;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  expect_error(dir / "missing.db", "no COLMAP database");
  testing::WriteBytes(dir / "text.db", "this is not a database, just text long enough to be read as a header..");
  expect_error(dir / "text.db", "not a COLMAP database");
  Exec(dir / "other.db", "CREATE TABLE cameras (camera_id INTEGER); CREATE TABLE images (image_id INTEGER)");
  expect_error(dir / "other.db", "no table 'keypoints'");

  // Blobs that disagree with their sizes.
  const fs::path path = dir / "database.db";
  testing::WriteEmptyColmapDatabase(path);
  AddImage(path, 1, "a.jpg", 3);
  Exec(path, "UPDATE keypoints SET rows = 4 WHERE image_id = 1");
  AddImage(path, 2, "b.jpg", 3);
  Exec(path, "UPDATE descriptors SET rows = 2 WHERE image_id = 2");
  AddImage(path, 3, "c.jpg", 3);
  Exec(path, "UPDATE descriptors SET cols = 64 WHERE image_id = 3");
  const ColmapDatabase db(path);
  auto expect_format = [&](int id, const std::string& part) {
    try {
      db.Features(id);
      FAIL() << "expected FormatError for image " << id;
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find("image " + std::to_string(id)), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  expect_format(1, "keypoints are 4 x 6 floats but the blob holds 72 bytes");
  expect_format(2, "descriptors are 2 x 128 bytes");
  expect_format(3, "need 128 wide");
}

}  // namespace
}  // namespace semrec
