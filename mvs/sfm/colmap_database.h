// COLMAP's feature database (`database.db`, SQLite, the schema of COLMAP 3.8),
// as far as semrec's own matcher needs it: the images, their keypoints and
// SIFT descriptors, the image ids, and the two match tables. COLMAP writes
// the features (`feature_extractor`) and reads the verified matches semrec
// imports (`matches_importer`); the format is COLMAP's, documented at
// https://colmap.github.io/database.html. Both tools open the file in turn,
// never at once.
//
//   ColmapDatabase db("ws/colmap/database.db");
//   db.NumberImagesByName();                       // ids 1..N in name order
//   for (const DatabaseImage& im : db.Images()) {
//     ImageFeatures f = db.Features(im.image_id);  // f.xy: 2 floats per keypoint
//   }
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

struct sqlite3;

namespace semrec {

struct DatabaseImage {
  int image_id = 0;
  int camera_id = 0;
  std::string name;  // relative to the image folder, '/'-separated
  int width = 0, height = 0;  // of its camera, pixels (0 = the camera is not in the database)
};

// One image's features: keypoint positions in pixels (COLMAP's convention:
// the top-left corner of the top-left pixel is (0, 0)) and 128-byte SIFT
// descriptors, row-major, one row per keypoint.
struct ImageFeatures {
  std::vector<float> xy;                 // 2 per keypoint
  std::vector<std::uint8_t> descriptors;  // 128 per keypoint
  int size() const { return static_cast<int>(xy.size() / 2); }
};

class ColmapDatabase {
 public:
  static constexpr int kDescriptorBytes = 128;

  // Opens an existing database for reading and writing. IoError when the
  // file is missing or SQLite cannot open it; FormatError naming the file
  // when it is not a database or lacks one of COLMAP's tables.
  explicit ColmapDatabase(std::filesystem::path path);
  ~ColmapDatabase();
  ColmapDatabase(const ColmapDatabase&) = delete;
  ColmapDatabase& operator=(const ColmapDatabase&) = delete;

  // Every image, sorted by name.
  std::vector<DatabaseImage> Images() const;
  // FormatError naming the file, the image and the sizes when the keypoint or
  // descriptor blob does not hold rows × cols values, the descriptors are not
  // 128 bytes wide or the two counts differ. An image without features has none.
  ImageFeatures Features(int image_id) const;
  // Rows of the `matches` and `two_view_geometries` tables together.
  std::int64_t NumMatchRows() const;
  // Renumbers the images 1..N in name order, in one transaction (keypoints
  // and descriptors follow). COLMAP's multi-threaded extractor numbers them in
  // the order its threads finish, and the mapper's result depends on the ids.
  // ValueError when the match tables are not empty (their pair ids would go
  // stale); nothing changes when the ids already follow the names.
  void NumberImagesByName();
  // Empties `matches` and `two_view_geometries` (COLMAP's importers and
  // matchers skip pairs already there).
  void ClearMatches();

  const std::filesystem::path& path() const { return path_; }

 private:
  void Exec(const std::string& sql) const;
  // Runs `work` between BEGIN and COMMIT; rolls back and rethrows when it throws.
  void InTransaction(const std::function<void()>& work);

  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

// COLMAP's pair id of two image ids (order-independent), as in its database.
std::int64_t ColmapPairId(int image_id1, int image_id2);

}  // namespace semrec
