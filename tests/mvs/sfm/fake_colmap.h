// A stand-in `colmap` executable for tests: a shell script that answers the
// steps ColmapRunner runs, logs each invocation and fails on demand.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <sqlite3.h>

#include "tests/support/test_support.h"

namespace semrec::testing {

struct FakeColmap {
  std::filesystem::path script;       // the executable
  std::filesystem::path calls;        // one line per invocation: the subcommand
  std::filesystem::path args;         // one line per invocation: every argument
  std::filesystem::path model;        // the model the fake mapper "reconstructs"
  std::filesystem::path database;     // what the fake extractor writes (edit it to add features)
  std::filesystem::path imported;     // the last match list the fake importer was given
  std::vector<std::string> Calls() const;
};

// An empty COLMAP 3.8 database: its tables as COLMAP creates them
// (https://colmap.github.io/database.html), no rows.
void WriteEmptyColmapDatabase(const std::filesystem::path& path);

// Adds image `id` named `name` (camera 1) with `keypoints` (`cols` floats
// each, x and y first) and 128-byte `descriptors` to the database at `path`.
void InsertColmapImage(const std::filesystem::path& path, int id, const std::string& name,
                       const std::vector<float>& keypoints, int cols, const std::vector<std::uint8_t>& descriptors);

// Writes `dir`/colmap. `fail_step` (a COLMAP subcommand or "") exits 1 after
// printing `error_line` to stderr; the extractor copies `database` (an empty
// COLMAP database unless the test adds rows); the importer copies its match
// list to `imported`; the mapper copies `model` (a COLMAP model folder the test
// writes) to <output_path>/0; the undistorter copies the input model and the
// images.
FakeColmap WriteFakeColmap(const std::filesystem::path& dir, const std::string& fail_step = "",
                           const std::string& error_line = "");

inline std::vector<std::string> FakeColmap::Calls() const {
  std::vector<std::string> out;
  std::ifstream in(calls);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline void WriteEmptyColmapDatabase(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) throw std::runtime_error("cannot create " + path.string());
  const char* schema = R"SQL(
CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, model INTEGER NOT NULL,
  width INTEGER NOT NULL, height INTEGER NOT NULL, params BLOB, prior_focal_length INTEGER NOT NULL);
CREATE TABLE images (image_id INTEGER PRIMARY KEY AUTOINCREMENT NOT NULL, name TEXT NOT NULL UNIQUE,
  camera_id INTEGER NOT NULL, prior_qw REAL, prior_qx REAL, prior_qy REAL, prior_qz REAL, prior_tx REAL,
  prior_ty REAL, prior_tz REAL, CONSTRAINT image_id_check CHECK(image_id >= 0 and image_id < 2147483647),
  FOREIGN KEY(camera_id) REFERENCES cameras(camera_id));
CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE descriptors (image_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB, FOREIGN KEY(image_id) REFERENCES images(image_id) ON DELETE CASCADE);
CREATE TABLE matches (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL, cols INTEGER NOT NULL,
  data BLOB);
CREATE TABLE two_view_geometries (pair_id INTEGER PRIMARY KEY NOT NULL, rows INTEGER NOT NULL,
  cols INTEGER NOT NULL, data BLOB, config INTEGER NOT NULL, F BLOB, E BLOB, H BLOB, qvec BLOB, tvec BLOB);
CREATE UNIQUE INDEX index_name ON images(name);
)SQL";
  char* error = nullptr;
  const int rc = sqlite3_exec(db, schema, nullptr, nullptr, &error);
  const std::string why = error ? error : "";
  sqlite3_free(error);
  sqlite3_close(db);
  if (rc != SQLITE_OK) throw std::runtime_error("cannot write the schema into " + path.string() + ": " + why);
}

inline void InsertColmapImage(const std::filesystem::path& path, int id, const std::string& name,
                              const std::vector<float>& keypoints, int cols,
                              const std::vector<std::uint8_t>& descriptors) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) throw std::runtime_error("cannot open " + path.string());
  const int rows = static_cast<int>(descriptors.size() / 128);
  auto run = [&](const char* sql, auto bind) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) throw std::runtime_error(sqlite3_errmsg(db));
    bind(s);
    const int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string("insert into ") + path.string() + " failed");
  };
  run("INSERT INTO images (image_id, name, camera_id) VALUES (?, ?, 1)", [&](sqlite3_stmt* s) {
    sqlite3_bind_int(s, 1, id);
    sqlite3_bind_text(s, 2, name.c_str(), -1, SQLITE_TRANSIENT);
  });
  run("INSERT INTO keypoints VALUES (?, ?, ?, ?)", [&](sqlite3_stmt* s) {
    sqlite3_bind_int(s, 1, id);
    sqlite3_bind_int(s, 2, rows);
    sqlite3_bind_int(s, 3, cols);
    sqlite3_bind_blob(s, 4, keypoints.data(), static_cast<int>(keypoints.size() * sizeof(float)), SQLITE_TRANSIENT);
  });
  run("INSERT INTO descriptors VALUES (?, ?, 128, ?)", [&](sqlite3_stmt* s) {
    sqlite3_bind_int(s, 1, id);
    sqlite3_bind_int(s, 2, rows);
    sqlite3_bind_blob(s, 3, descriptors.data(), static_cast<int>(descriptors.size()), SQLITE_TRANSIENT);
  });
  sqlite3_close(db);
}

inline FakeColmap WriteFakeColmap(const std::filesystem::path& dir, const std::string& fail_step,
                                  const std::string& error_line) {
  namespace fs = std::filesystem;
  FakeColmap f;
  f.script = dir / "colmap";
  f.calls = dir / "calls.txt";
  f.args = dir / "args.txt";
  f.model = dir / "fake_model";
  f.database = dir / "fake_database.db";
  f.imported = dir / "imported_matches.txt";
  if (!fs::exists(f.database)) WriteEmptyColmapDatabase(f.database);
  const std::string script = fmt::format(R"SH(#!/bin/sh
cmd="$1"; shift
echo "$cmd" >> '{calls}'
echo "$cmd $*" >> '{args}'
get() {{ key="$1"; shift; while [ $# -gt 0 ]; do [ "$1" = "$key" ] && {{ echo "$2"; return; }}; shift; done; }}
if [ "$cmd" = '{fail}' ]; then
  echo "Some progress line [1/3]"
  echo '{error}' >&2
  exit 1
fi
case "$cmd" in
  feature_extractor) echo "Processed file [1/3]"; cp '{database}' "$(get --database_path "$@")" ;;
  sequential_matcher|exhaustive_matcher) echo "Matching block [1/1, 1/1]" ;;
  matches_importer) cp "$(get --match_list_path "$@")" '{imported}' ;;
  mapper) out="$(get --output_path "$@")"; echo "Registering image #1 (1)"; cp -r '{model}' "$out/0" ;;
  image_undistorter)
    out="$(get --output_path "$@")"
    mkdir -p "$out/sparse" "$out/images"
    cp "$(get --input_path "$@")"/* "$out/sparse/"
    cp "$(get --image_path "$@")"/* "$out/images/" ;;
  *) echo "unknown command $cmd" >&2; exit 2 ;;
esac
)SH",
                                         fmt::arg("calls", f.calls.string()), fmt::arg("args", f.args.string()),
                                         fmt::arg("database", f.database.string()),
                                         fmt::arg("imported", f.imported.string()), fmt::arg("fail", fail_step),
                                         fmt::arg("error", error_line), fmt::arg("model", f.model.string()));
  WriteBytes(f.script, script);
  fs::permissions(f.script, fs::perms::owner_all, fs::perm_options::add);
  return f;
}


}  // namespace semrec::testing
