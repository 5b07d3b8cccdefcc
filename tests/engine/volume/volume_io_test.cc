#include "engine/volume/volume_io.h"

#include <gtest/gtest.h>
#include <openvdb/io/File.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/volume/labeled_volume_vdb.h"
#include "tests/engine/volume/volume_test_util.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

void ExpectSameVolume(const LabeledVolume& a, const LabeledVolume& b) {
  EXPECT_EQ(a.labels(), b.labels());
  EXPECT_EQ(a.spec(), b.spec());
  EXPECT_EQ(a.metadata(), b.metadata());
  EXPECT_EQ(a.ToDenseLabels(), b.ToDenseLabels());
  for (int i = 0; i < a.num_labels(); ++i)
    EXPECT_EQ(a.ToDenseOccupancy(i), b.ToDenseOccupancy(i)) << "label " << i;
}

// FormatError whose message names `path`.
template <typename Fn>
void ExpectFormatError(const fs::path& path, Fn&& fn, const std::string& needle = "") {
  try {
    fn();
    FAIL() << "no exception for " << path;
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    if (!needle.empty()) {
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  }
}

TEST(VolumeIo, RoundTripKeepsEverything) {
  ScratchDir dir;
  LabeledVolume volume = testing::MakeSmallTestVolume();
  GridSpec spec = volume.spec();
  ASSERT_EQ(spec.up_axis, 2);
  SaveVolume(dir / "v.vdb", volume);
  const LabeledVolume again = LoadVolume(dir / "v.vdb");
  ExpectSameVolume(volume, again);
  EXPECT_EQ(again.metadata().producer, "semrec test 0.1");
  EXPECT_EQ(again.CountVoxelsPerLabel(), volume.CountVoxelsPerLabel());
  // No temporaries left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(VolumeIo, RoundTripOtherUpAxisAndCustomLabels) {
  ScratchDir dir;
  LabelSet labels;
  labels.Add("wall", {1, 2, 3});
  labels.Add("roof tile", {200, 100, 50});
  GridSpec spec;
  spec.dims = {3, 4, 5};
  spec.voxel_size_m = 0.125;
  spec.up_axis = 1;
  LabeledVolume volume(labels, spec);
  volume.SetLabel({2, 3, 4}, 2);
  volume.SetOccupancy(2, {2, 3, 4}, 1.0f);
  SaveVolume(dir / "v.vdb", volume);
  ExpectSameVolume(volume, LoadVolume(dir / "v.vdb"));
}

TEST(VolumeIo, FileIsReadableByPlainOpenVdb) {
  ScratchDir dir;
  SaveVolume(dir / "v.vdb", testing::MakeSmallTestVolume());
  openvdb::io::File file((dir / "v.vdb").string());
  file.open();
  EXPECT_TRUE(file.hasGrid("labels"));
  EXPECT_TRUE(file.hasGrid("x_building"));
  EXPECT_TRUE(file.hasGrid("x_free"));
  EXPECT_EQ(file.getMetadata()->metaValue<openvdb::Int32>("semrec_format_version"), 1);
}

// OpenVDB would write a random UUID per file; SaveVolume derives it from the
// content: equal volumes give equal bytes, a changed voxel a different UUID,
// and the field stays a well-formed version-5 UUID that OpenVDB reads back.
TEST(VolumeIo, EqualVolumesGiveByteIdenticalFiles) {
  testing::ScratchDir dir;
  const LabeledVolume volume = testing::MakeSmallTestVolume();
  SaveVolume(dir / "a.vdb", volume);
  SaveVolume(dir / "b.vdb", volume);
  const std::string a = ReadFileToString(dir / "a.vdb");
  EXPECT_TRUE(a == ReadFileToString(dir / "b.vdb"));
  LabeledVolume changed = volume;
  changed.SetLabel({0, 0, 0}, changed.GetLabel({0, 0, 0}) == 1 ? 2 : 1);
  SaveVolume(dir / "c.vdb", changed);
  const std::string c = ReadFileToString(dir / "c.vdb");
  const std::string uuid_a = a.substr(21, 36), uuid_c = c.substr(21, 36);
  EXPECT_NE(uuid_a, uuid_c);
  EXPECT_EQ(uuid_a[14], '5') << uuid_a;  // version nibble
  EXPECT_EQ(uuid_a[8], '-');
  openvdb::io::File file((dir / "a.vdb").string());
  file.open();
  EXPECT_EQ(file.getUniqueTag(), uuid_a);
  file.close();
  EXPECT_EQ(LoadVolume(dir / "c.vdb").GetLabel({0, 0, 0}), changed.GetLabel({0, 0, 0}));
}

TEST(VolumeIo, MissingFileIsIoError) {
  ScratchDir dir;
  EXPECT_THROW(LoadVolume(dir / "none.vdb"), IoError);
}

TEST(VolumeIo, NotAVdbFile) {
  ScratchDir dir;
  testing::WriteBytes(dir / "text.vdb", "this is not a vdb file at all\n");
  ExpectFormatError(dir / "text.vdb", [&] { LoadVolume(dir / "text.vdb"); });
  testing::WriteBytes(dir / "empty.vdb", "");
  ExpectFormatError(dir / "empty.vdb", [&] { LoadVolume(dir / "empty.vdb"); });
}

TEST(VolumeIo, TruncatedFilesAreFormatErrors) {
  ScratchDir dir;
  SaveVolume(dir / "v.vdb", testing::MakeSmallTestVolume());
  const std::string bytes = ReadFileToString(dir / "v.vdb");
  for (size_t keep : {size_t{8}, size_t{100}, bytes.size() / 4, bytes.size() / 2,
                      bytes.size() * 3 / 4, bytes.size() - 40, bytes.size() - 1}) {
    const fs::path path = dir / ("cut" + std::to_string(keep) + ".vdb");
    testing::WriteBytes(path, bytes.substr(0, keep));
    // OpenVDB alone spins for minutes on some of these and loads others
    // silently; the structural pre-check makes each a quick FormatError.
    ExpectFormatError(path, [&] { LoadVolume(path); });
  }
}

// Writes a VDB file with the given grids and semrec metadata edited by `edit`.
void WriteEdited(const fs::path& path, const std::function<void(openvdb::GridPtrVec&,
                                                                openvdb::MetaMap&)>& edit) {
  const fs::path good = path.parent_path() / "good.vdb";
  SaveVolume(good, testing::MakeSmallTestVolume());
  openvdb::io::File in(good.string());
  in.open(false);
  openvdb::GridPtrVecPtr grids = in.getGrids();
  openvdb::MetaMap::Ptr meta = in.getMetadata();
  in.close();
  edit(*grids, *meta);
  openvdb::io::File out(path.string());
  out.write(*grids, *meta);
  out.close();
}

TEST(VolumeIo, MissingLabelsGrid) {
  ScratchDir dir;
  const fs::path path = dir / "nolabels.vdb";
  WriteEdited(path, [](openvdb::GridPtrVec& grids, openvdb::MetaMap&) {
    grids.erase(grids.begin());  // "labels" is written first
  });
  ExpectFormatError(path, [&] { LoadVolume(path); }, "labels");
}

TEST(VolumeIo, MissingOrGarbledMetadata) {
  ScratchDir dir;
  const fs::path a = dir / "nometa.vdb";
  WriteEdited(a, [](openvdb::GridPtrVec&, openvdb::MetaMap& m) { m.removeMeta("semrec_label_set"); });
  ExpectFormatError(a, [&] { LoadVolume(a); }, "semrec_label_set");
  const fs::path b = dir / "garbled.vdb";
  WriteEdited(b, [](openvdb::GridPtrVec&, openvdb::MetaMap& m) {
    m.removeMeta("semrec_grid_spec");
    m.insertMeta("semrec_grid_spec", openvdb::StringMetadata("{\"origin_m\": [0, 0"));
  });
  ExpectFormatError(b, [&] { LoadVolume(b); }, "semrec_grid_spec");
  const fs::path c = dir / "version.vdb";
  WriteEdited(c, [](openvdb::GridPtrVec&, openvdb::MetaMap& m) {
    m.removeMeta("semrec_format_version");
    m.insertMeta("semrec_format_version", openvdb::Int32Metadata(99));
  });
  ExpectFormatError(c, [&] { LoadVolume(c); }, "99");
  const fs::path d = dir / "params.vdb";
  WriteEdited(d, [](openvdb::GridPtrVec&, openvdb::MetaMap& m) {
    m.removeMeta("semrec_parameters");
    m.insertMeta("semrec_parameters", openvdb::StringMetadata("{broken"));
  });
  ExpectFormatError(d, [&] { LoadVolume(d); }, "semrec_parameters");
}

TEST(VolumeIo, LabelSetMismatch) {
  ScratchDir dir;
  const fs::path a = dir / "missing_x.vdb";
  WriteEdited(a, [](openvdb::GridPtrVec& grids, openvdb::MetaMap&) {
    std::erase_if(grids, [](const auto& g) { return g->getName() == "x_vegetation"; });
  });
  ExpectFormatError(a, [&] { LoadVolume(a); }, "x_vegetation");
  const fs::path b = dir / "extra_x.vdb";
  WriteEdited(b, [](openvdb::GridPtrVec& grids, openvdb::MetaMap&) {
    auto extra = openvdb::FloatGrid::create(0.0f);
    extra->setName("x_water");
    grids.push_back(extra);
  });
  ExpectFormatError(b, [&] { LoadVolume(b); }, "x_water");
  const fs::path c = dir / "badlabel.vdb";
  WriteEdited(c, [](openvdb::GridPtrVec& grids, openvdb::MetaMap&) {
    auto labels = openvdb::gridPtrCast<openvdb::Int32Grid>(grids.front());
    labels->tree().setValue(openvdb::Coord(1, 1, 1), 17);
  });
  ExpectFormatError(c, [&] { LoadVolume(c); }, "17");
  const fs::path d = dir / "nan.vdb";
  WriteEdited(d, [](openvdb::GridPtrVec& grids, openvdb::MetaMap&) {
    auto x = openvdb::gridPtrCast<openvdb::FloatGrid>(grids[2]);
    x->tree().setValue(openvdb::Coord(1, 1, 1), std::nanf(""));
  });
  ExpectFormatError(d, [&] { LoadVolume(d); }, "occupancy");
}

// fuzz_vdb (tests/fuzz/regressions/): a grid's metadata name claims 1.7 GB.
// OpenVDB's MetaMap::readMeta allocated and filled two such strings (3.4 GB)
// before finding the file short; the structure check now walks each grid's
// header and refuses the file before OpenVDB reads it.
TEST(VolumeIo, FuzzedGridMetadataSizeIsRefusedBeforeOpenVdbAllocates) {
  const fs::path input =
      fs::path(SEMREC_FUZZ_REGRESSIONS_DIR) / "vdb-grid-metadata-string-1.7GB.vdb";
  ASSERT_TRUE(fs::exists(input)) << input;
  ExpectFormatError(input, [&] { LoadVolume(input); }, "grid metadata");
}

// fuzz_vdb: a leaf's blosc chunk claims 2^58 compressed bytes; OpenVDB's
// bloscFromStream would allocate that before reading (bad_alloc in a normal
// build, an abort under ASan). The tree walk refuses the file first (this
// one already where its topology runs past the block position).
TEST(VolumeIo, FuzzedBloscSizeIsRefusedBeforeOpenVdbAllocates) {
  const fs::path input = fs::path(SEMREC_FUZZ_REGRESSIONS_DIR) / "vdb-blosc-size-2e58.vdb";
  ASSERT_TRUE(fs::exists(input)) << input;
  ExpectFormatError(input, [&] { LoadVolume(input); }, "corrupt VDB file");
}

}  // namespace
}  // namespace semrec
