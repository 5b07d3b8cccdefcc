// Object prior files (.vdb): round trip, and bad files (truncated, missing
// metadata, wrong direction count, NaN or negative distances, other grids)
// rejected with a FormatError naming the file.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "priors/object_prior.h"
#include "priors/object_prior_io.h"
#include "tests/priors/object_prior_test_util.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

ObjectPrior SmallPrior() {
  ObjectPriorOptions o;
  o.object_label = "car";
  o.directions_level = 1;
  o.voxel_size_m = 0.3;
  o.alignments = {Eigen::Matrix4d::Identity()};
  return TrainObjectPrior({{"e", testing::UvEllipsoid({1.2, 0.8, 0.6}, 16)}}, o);
}

void ExpectFormatError(const fs::path& path, const std::string& needle) {
  try {
    LoadObjectPrior(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

// Reads `in` with OpenVDB, lets `edit` change grids and metadata, writes `out`.
void Rewrite(const fs::path& in, const fs::path& out,
             const std::function<void(openvdb::GridPtrVec&, openvdb::MetaMap&)>& edit) {
  openvdb::initialize();
  openvdb::io::File file(in.string());
  file.open(false);
  openvdb::GridPtrVecPtr grids = file.getGrids();
  openvdb::MetaMap::Ptr meta = file.getMetadata();
  file.close();
  edit(*grids, *meta);
  openvdb::io::File o(out.string());
  o.write(*grids, *meta);
  o.close();
}

openvdb::FloatGrid& Grid(openvdb::GridPtrVec& grids, size_t n) {
  return *openvdb::gridPtrCast<openvdb::FloatGrid>(grids[n]);
}

TEST(ObjectPriorIo, RoundTripKeepsEverything) {
  testing::ScratchDir dir;
  const ObjectPrior a = SmallPrior();
  ASSERT_GT(a.num_trained_voxels(), 20);
  SaveObjectPrior(dir / "p.vdb", a);
  const ObjectPrior b = LoadObjectPrior(dir / "p.vdb");
  EXPECT_EQ(b.object_label, "car");
  EXPECT_EQ(b.directions.level(), 1);
  EXPECT_EQ(b.grid, a.grid);
  EXPECT_EQ(b.slot, a.slot);
  EXPECT_EQ(b.distances, a.distances);
  EXPECT_EQ(b.default_distance, a.default_distance);
  EXPECT_EQ(b.probability_floor, a.probability_floor);
  EXPECT_EQ(b.alignment_json, a.alignment_json);
  EXPECT_EQ(b.training_json, a.training_json);
}

// The same prior gives the same bytes (OpenVDB's random file UUID is
// replaced by one derived from the content); a different prior another UUID.
TEST(ObjectPriorIo, SamePriorSameBytes) {
  testing::ScratchDir dir;
  const ObjectPrior a = SmallPrior();
  SaveObjectPrior(dir / "a.vdb", a);
  SaveObjectPrior(dir / "b.vdb", a);
  const std::string x = ReadFileToString(dir / "a.vdb"), y = ReadFileToString(dir / "b.vdb");
  EXPECT_EQ(x, y);
  ObjectPrior c = a;
  c.distances[0] *= 0.5f;
  SaveObjectPrior(dir / "c.vdb", c);
  const std::string z = ReadFileToString(dir / "c.vdb");
  ASSERT_GT(z.size(), 57u);
  EXPECT_NE(z.substr(21, 36), x.substr(21, 36));  // the header's UUID field
  EXPECT_EQ(LoadObjectPrior(dir / "b.vdb").distances, a.distances);
}

TEST(ObjectPriorIo, BadFilesAreFormatErrorsNamingTheFile) {
  testing::ScratchDir dir;
  const fs::path good = dir / "good.vdb";
  SaveObjectPrior(good, SmallPrior());
  const std::string bytes = ReadFileToString(good);
  // Truncated, at several places.
  for (size_t keep : {size_t{10}, bytes.size() / 3, bytes.size() - 7}) {
    const fs::path cut = dir / fmt::format("cut{}.vdb", keep);
    testing::WriteBytes(cut, bytes.substr(0, keep));
    try {
      LoadObjectPrior(cut);
      ADD_FAILURE() << "no error for " << keep << " bytes";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
    }
  }
  testing::WriteBytes(dir / "text.vdb", "not a vdb file at all");
  ExpectFormatError(dir / "text.vdb", "");
  EXPECT_THROW(LoadObjectPrior(dir / "missing.vdb"), IoError);

  const fs::path f = dir / "bad.vdb";
  Rewrite(good, f, [](auto&, openvdb::MetaMap& m) { m.removeMeta("semrec_default_distance"); });
  ExpectFormatError(f, "semrec_default_distance");
  Rewrite(good, f, [](auto&, openvdb::MetaMap& m) { m.removeMeta("semrec_directions"); });
  ExpectFormatError(f, "semrec_directions");
  Rewrite(good, f, [](auto&, openvdb::MetaMap& m) {
    m.removeMeta("semrec_kind");
    m.insertMeta("semrec_kind", openvdb::StringMetadata("volume"));
  });
  ExpectFormatError(f, "semrec_kind");
  Rewrite(good, f, [](openvdb::GridPtrVec& g, auto&) { g.pop_back(); });  // 41 grids for 42
  ExpectFormatError(f, "41 grids for 42 directions");
  Rewrite(good, f, [](auto&, openvdb::MetaMap& m) {  // level 2 claims 162
    auto text = m.metaValue<std::string>("semrec_directions");
    text.replace(text.find("\"level\":1"), 9, "\"level\":2");
    m.removeMeta("semrec_directions");
    m.insertMeta("semrec_directions", openvdb::StringMetadata(text));
  });
  ExpectFormatError(f, "disagrees with level 2");
  auto first_active = [](openvdb::FloatGrid& g) { return g.cbeginValueOn().getCoord(); };
  Rewrite(good, f, [&](openvdb::GridPtrVec& g, auto&) {
    Grid(g, 5).tree().setValueOn(first_active(Grid(g, 5)), std::nanf(""));
  });
  ExpectFormatError(f, "nan");
  Rewrite(good, f, [&](openvdb::GridPtrVec& g, auto&) {
    Grid(g, 3).tree().setValueOn(first_active(Grid(g, 3)), -0.5f);
  });
  ExpectFormatError(f, "-0.5");
  Rewrite(good, f, [&](openvdb::GridPtrVec& g, auto&) {  // topology differs between directions
    Grid(g, 7).tree().setValueOn(openvdb::Coord(0, 0, 0), 1.0f);
  });
  ExpectFormatError(f, "share their voxels");
  Rewrite(good, f, [&](openvdb::GridPtrVec& g, auto&) {
    Grid(g, 0).setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  });
  ExpectFormatError(f, "transform");
}

// fuzz_object_prior: a lower internal node's values stored "uncompressed"
// with more bytes than the node holds; OpenVDB 10's bloscFromStream read them
// into the node's buffer (a 496-byte heap overflow under ASan). Refused by the
// structure check now (first at its tree buffer count of 5; the chunk itself
// is what VdbTreeCheck.UncompressedChunkLargerThanItsNodeIsRefused checks).
TEST(ObjectPriorIo, FuzzedUncompressedChunkIsRefusedBeforeOpenVdbReadsIt) {
  const fs::path input =
      fs::path(SEMREC_FUZZ_REGRESSIONS_DIR) / "object-prior-uncompressed-chunk-overflow.vdb";
  ASSERT_TRUE(fs::exists(input)) << input;
  ExpectFormatError(input, "corrupt VDB file");
}

TEST(ObjectPriorIo, WriterRefusesAnInvalidPrior) {
  testing::ScratchDir dir;
  ObjectPrior p = SmallPrior();
  p.distances[4] = std::nanf("");
  EXPECT_THROW(SaveObjectPrior(dir / "p.vdb", p), ValueError);
  EXPECT_FALSE(fs::exists(dir / "p.vdb"));
}

}  // namespace
}  // namespace semrec
