#include "mvs/sfm/colmap_database.h"

#include <algorithm>
#include <cstring>
#include <system_error>

#include <fmt/format.h>
#include <sqlite3.h>

#include "engine/core/errors.h"

namespace semrec {
namespace fs = std::filesystem;

namespace {

// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const fs::path& path, const std::string& sql) : path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
      throw FormatError(path, fmt::format("not a COLMAP database ({}: {})", sql, sqlite3_errmsg(db)));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  // True while there is a row; throws on an error.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    const std::string why = fmt::format("SQLite: {}", sqlite3_errmsg(sqlite3_db_handle(stmt_)));
    // A damaged file is a format error; busy, full or failing disks are I/O.
    if ((rc & 0xff) == SQLITE_CORRUPT || (rc & 0xff) == SQLITE_NOTADB) throw FormatError(path_, why);
    throw IoError(path_, why);
  }

 private:
  fs::path path_;
  sqlite3_stmt* stmt_ = nullptr;
};

// COLMAP's limit on image ids (its pair ids are id1 · kMaxNumImages + id2).
constexpr std::int64_t kMaxNumImages = 2147483647;

}  // namespace

std::int64_t ColmapPairId(int image_id1, int image_id2) {
  if (image_id1 > image_id2) std::swap(image_id1, image_id2);
  return kMaxNumImages * image_id1 + image_id2;
}

ColmapDatabase::ColmapDatabase(fs::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (!fs::is_regular_file(path_, ec)) throw IoError(path_, "no COLMAP database here");
  if (sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw IoError(path_, "SQLite cannot open it: " + why);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    for (const char* table : {"cameras", "images", "keypoints", "descriptors", "matches", "two_view_geometries"}) {
      Statement s(db_, path_, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
      sqlite3_bind_text(s.get(), 1, table, -1, SQLITE_STATIC);
      if (!s.Step() || sqlite3_column_int(s.get(), 0) != 1)
        throw FormatError(path_, fmt::format("not a COLMAP database: no table '{}'", table));
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ColmapDatabase::~ColmapDatabase() { sqlite3_close(db_); }

void ColmapDatabase::Exec(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string why = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw IoError(path_, fmt::format("SQLite: {} ({})", why, sql));
  }
}

std::vector<DatabaseImage> ColmapDatabase::Images() const {
  std::vector<DatabaseImage> images;
  Statement s(db_, path_,
              "SELECT images.image_id, images.camera_id, images.name, cameras.width, cameras.height FROM images "
              "LEFT JOIN cameras ON images.camera_id = cameras.camera_id");
  while (s.Step()) {
    DatabaseImage im;
    im.image_id = sqlite3_column_int(s.get(), 0);
    im.camera_id = sqlite3_column_int(s.get(), 1);
    const unsigned char* name = sqlite3_column_text(s.get(), 2);
    im.name = name ? reinterpret_cast<const char*>(name) : "";
    im.width = sqlite3_column_int(s.get(), 3);  // NULL (no camera) reads as 0
    im.height = sqlite3_column_int(s.get(), 4);
    images.push_back(std::move(im));
  }
  std::sort(images.begin(), images.end(),
            [](const DatabaseImage& a, const DatabaseImage& b) { return a.name < b.name; });
  return images;
}

ImageFeatures ColmapDatabase::Features(int image_id) const {
  ImageFeatures f;
  int keypoints = 0;
  {
    Statement s(db_, path_, "SELECT rows, cols, data FROM keypoints WHERE image_id = ?");
    sqlite3_bind_int(s.get(), 1, image_id);
    if (s.Step()) {
      const std::int64_t rows = sqlite3_column_int64(s.get(), 0), cols = sqlite3_column_int64(s.get(), 1);
      // Bytes, not floats: a blob need not be aligned for float.
      const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(s.get(), 2));
      const std::int64_t bytes = sqlite3_column_bytes(s.get(), 2);
      // rows <= bytes first, so that the product cannot overflow.
      if (rows < 0 || rows > bytes || cols < 2 || cols > 6 ||
          bytes != rows * cols * static_cast<std::int64_t>(sizeof(float)))
        throw FormatError(path_, fmt::format("image {}: keypoints are {} x {} floats but the blob holds {} bytes",
                                             image_id, rows, cols, bytes));
      keypoints = static_cast<int>(rows);
      f.xy.resize(static_cast<size_t>(rows) * 2);
      for (std::int64_t k = 0; k < rows; ++k)
        std::memcpy(&f.xy[static_cast<size_t>(k) * 2], data + k * cols * sizeof(float), 2 * sizeof(float));
    }
  }
  {
    Statement s(db_, path_, "SELECT rows, cols, data FROM descriptors WHERE image_id = ?");
    sqlite3_bind_int(s.get(), 1, image_id);
    std::int64_t rows = 0;
    if (s.Step()) {
      rows = sqlite3_column_int64(s.get(), 0);
      const std::int64_t cols = sqlite3_column_int64(s.get(), 1);
      const std::int64_t bytes = sqlite3_column_bytes(s.get(), 2);
      if (cols != kDescriptorBytes || rows < 0 || rows > bytes || bytes != rows * cols)
        throw FormatError(path_, fmt::format("image {}: descriptors are {} x {} bytes (need {} wide) but the "
                                             "blob holds {} bytes",
                                             image_id, rows, cols, kDescriptorBytes, bytes));
      const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.get(), 2));
      f.descriptors.assign(data, data + bytes);
    }
    if (rows != keypoints)
      throw FormatError(path_, fmt::format("image {}: {} keypoints but {} descriptors", image_id, keypoints, rows));
  }
  return f;
}

std::int64_t ColmapDatabase::NumMatchRows() const {
  std::int64_t n = 0;
  for (const char* table : {"matches", "two_view_geometries"}) {
    Statement s(db_, path_, fmt::format("SELECT count(*) FROM {}", table));
    if (s.Step()) n += sqlite3_column_int64(s.get(), 0);
  }
  return n;
}

void ColmapDatabase::NumberImagesByName() {
  const std::vector<DatabaseImage> images = Images();
  bool in_order = true;
  for (size_t i = 0; i < images.size(); ++i) in_order = in_order && images[i].image_id == static_cast<int>(i + 1);
  if (in_order) return;
  if (NumMatchRows() > 0)
    throw ValueError(fmt::format("{}: cannot renumber the images of a database that holds matches", path_.string()));
  // Shift every id out of the way first (ids are primary keys), then give
  // each image its place in name order; all or nothing.
  const std::int64_t offset = kMaxNumImages / 2;
  if (static_cast<std::int64_t>(images.size()) >= offset)
    throw ValueError(fmt::format("{}: {} images are too many to renumber", path_.string(), images.size()));
  for (const DatabaseImage& im : images)
    if (im.image_id < 0 || im.image_id >= offset)
      throw FormatError(path_, fmt::format("image '{}' has id {}, outside [0, {})", im.name, im.image_id, offset));
  // The ids move in two passes, which foreign-key enforcement (off by
  // default in SQLite, but a build may turn it on) would refuse halfway.
  Exec("PRAGMA foreign_keys = OFF");
  bool has_sequence = false;
  {
    Statement seq(db_, path_, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'sqlite_sequence'");
    has_sequence = seq.Step() && sqlite3_column_int(seq.get(), 0) == 1;
  }
  InTransaction([&] {
    for (const char* table : {"images", "keypoints", "descriptors"})
      Exec(fmt::format("UPDATE {} SET image_id = image_id + {}", table, offset));
    for (size_t i = 0; i < images.size(); ++i)
      for (const char* table : {"images", "keypoints", "descriptors"})
        Exec(fmt::format("UPDATE {} SET image_id = {} WHERE image_id = {}", table, i + 1,
                         images[i].image_id + offset));
    // The next image COLMAP adds gets id N + 1 (AUTOINCREMENT keeps its
    // counter in sqlite_sequence).
    if (has_sequence) Exec(fmt::format("UPDATE sqlite_sequence SET seq = {} WHERE name = 'images'", images.size()));
  });
}

void ColmapDatabase::ClearMatches() {
  InTransaction([&] {
    Exec("DELETE FROM matches");
    Exec("DELETE FROM two_view_geometries");
  });
}

void ColmapDatabase::InTransaction(const std::function<void()>& work) {
  Exec("BEGIN IMMEDIATE");
  try {
    work();
    Exec("COMMIT");
  } catch (...) {
    char* ignored = nullptr;
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, &ignored);
    sqlite3_free(ignored);
    throw;
  }
}

}  // namespace semrec
