#include <cstring>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/mesh/obj_io.h"
#include "engine/mesh/ply_io.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

using testing::ScratchDir;
namespace fs = std::filesystem;

TriMesh LabelledMesh(int label_a, int label_b) {
  TriMesh m;
  m.vertices = {{500000.125, 4100000.5, 12.25}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.0 / 3.0}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {0, 2, 3}};
  m.vertex_labels = {label_a, label_a, label_b, label_b};
  m.vertex_colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
  m.face_labels = {label_a, label_a, label_b, label_b};
  m.face_other_labels = {0, label_b, label_a, 0};
  return m;
}

void ExpectSameMesh(const TriMesh& a, const TriMesh& b) {
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.vertex_labels, b.vertex_labels);
  EXPECT_EQ(a.vertex_colors, b.vertex_colors);
  EXPECT_EQ(a.face_labels, b.face_labels);
  EXPECT_EQ(a.face_other_labels, b.face_other_labels);
}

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

TEST(Ply, BinaryRoundTrip) {
  ScratchDir dir;
  for (const auto& [a, b] : {std::pair{1, 2}, std::pair{300, 7}}) {  // uchar and ushort labels
    const TriMesh mesh = LabelledMesh(a, b);
    WritePly(dir / "m.ply", mesh);
    ExpectSameMesh(mesh, ReadPly(dir / "m.ply"));
  }
  TriMesh bare;
  bare.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  bare.triangles = {{0, 1, 2}};
  WritePly(dir / "bare.ply", bare);
  ExpectSameMesh(bare, ReadPly(dir / "bare.ply"));
  const std::string header = ReadFileToString(dir / "bare.ply").substr(0, 40);
  EXPECT_NE(header.find("binary_little_endian"), std::string::npos);
}

TEST(Ply, WriterRejectsBadMesh) {
  ScratchDir dir;
  TriMesh m = LabelledMesh(1, 2);
  m.triangles[0][0] = 9;
  EXPECT_THROW(WritePly(dir / "m.ply", m), ValueError);
  EXPECT_FALSE(fs::exists(dir / "m.ply"));
}

TEST(Ply, ReadsAsciiPolygonsAndExtraProperties) {
  ScratchDir dir;
  testing::WriteBytes(dir / "a.ply",
                      "ply\r\nformat ascii 1.0\r\ncomment hand made\r\nelement vertex 4\r\n"
                      "property float x\r\nproperty float y\r\nproperty float z\r\n"
                      "property float nx\r\nproperty uchar red\r\nproperty uchar green\r\n"
                      "property uchar blue\r\nproperty ushort label\r\n"
                      "element face 1\r\nproperty list uchar uint vertex_index\r\n"
                      "property int label\r\nelement edge 1\r\nproperty int vertex1\r\n"
                      "property int vertex2\r\nend_header\r\n"
                      "0 0 0 9 1 2 3 4\r\n2 0 0 9 1 2 3 4\r\n2 2 0 9 1 2 3 4\r\n0 2 0 9 1 2 3 5\r\n"
                      "4 0 1 2 3 6\r\n0 1\r\n");
  const TriMesh m = ReadPly(dir / "a.ply");
  ASSERT_EQ(m.num_vertices(), 4u);
  ASSERT_EQ(m.num_triangles(), 2u);
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_DOUBLE_EQ(m.Area(), 4.0);
  EXPECT_EQ(m.face_labels, (std::vector<int>{6, 6}));
  EXPECT_EQ(m.vertex_labels, (std::vector<int>{4, 4, 4, 5}));
  EXPECT_EQ(m.vertex_colors[3], (Rgb{1, 2, 3}));
}

TEST(Ply, ReadsBigEndian) {
  ScratchDir dir;
  std::string bytes = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\n"
                      "property list uchar int vertex_indices\nend_header\n";
  auto put_be = [&](auto v) {
    char b[sizeof(v)];
    std::memcpy(b, &v, sizeof(v));
    for (size_t i = sizeof(v); i-- > 0;) bytes.push_back(b[i]);
  };
  for (float v : {0.f, 0.f, 0.f, 3.f, 0.f, 0.f, 0.f, 4.f, 0.f}) put_be(v);
  bytes.push_back(3);
  for (std::int32_t i : {0, 1, 2}) put_be(i);
  testing::WriteBytes(dir / "be.ply", bytes);
  const TriMesh m = ReadPly(dir / "be.ply");
  EXPECT_DOUBLE_EQ(m.Area(), 6.0);
}

TEST(Ply, BadInputsNameTheFile) {
  ScratchDir dir;
  WritePly(dir / "good.ply", LabelledMesh(1, 2));
  const std::string good = ReadFileToString(dir / "good.ply");
  const fs::path cut = dir / "cut.ply";
  testing::WriteBytes(cut, good.substr(0, good.size() - 5));
  ExpectFormatError(cut, [&] { ReadPly(cut); }, "truncated");
  const fs::path no_header_end = dir / "noend.ply";
  testing::WriteBytes(no_header_end, good.substr(0, 60));
  ExpectFormatError(no_header_end, [&] { ReadPly(no_header_end); });
  const fs::path wrong = dir / "wrong.ply";
  testing::WriteBytes(wrong, "plx\nformat ascii 1.0\nend_header\n");
  ExpectFormatError(wrong, [&] { ReadPly(wrong); }, "not a PLY");
  const fs::path type = dir / "type.ply";
  testing::WriteBytes(type, "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n");
  ExpectFormatError(type, [&] { ReadPly(type); }, "quad");
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n";
  const fs::path range = dir / "range.ply";
  testing::WriteBytes(range, head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  ExpectFormatError(range, [&] { ReadPly(range); }, "vertex 3");
  const fs::path nan = dir / "nan.ply";
  testing::WriteBytes(nan, head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  ExpectFormatError(nan, [&] { ReadPly(nan); }, "not finite");
  const fs::path huge = dir / "huge.ply";
  testing::WriteBytes(huge, "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
                            "property float x\nproperty float y\nproperty float z\nend_header\n1234");
  ExpectFormatError(huge, [&] { ReadPly(huge); }, "truncated");
  EXPECT_THROW(ReadPly(dir / "missing.ply"), IoError);
}

// fuzz_ply: two 'vertex' elements, the first with colours and labels, the
// second without; the reader indexed the second's records with the first's
// (missing) property indices (-1: UBSan pointer overflow). One vertex and one
// face element are supported; a second is an error naming the file.
TEST(Ply, SecondVertexElementIsAnError) {
  ScratchDir dir;
  static const char kBytes[] =
      "\x70\x6c\x79\x0a\x66\x6f\x72\x6d\x61\x74\x20\x62\x69\x6e\x61\x72\x79\x5f\x6c\x69\x74\x74"
      "\x6c\x65\x5f\x65\x6e\x64\x69\x61\x6e\x20\x31\x2e\x30\x0a\x63\x6f\x6d\x6d\x65\x6e\x74\x20"
      "\x77\x72\x69\x74\x74\x65\x6e\x20\x62\x79\x20\x73\x65\x6d\x72\x65\x63\x0a\x65\x6c\x65\x6d"
      "\x65\x6e\x74\x20\x76\x65\x72\x74\x65\x78\x20\x36\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20"
      "\x64\x6f\x75\x62\x6c\x65\x20\x78\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x64\x6f\x75\x62"
      "\x6c\x65\x20\x79\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x64\x6f\x75\x62\x6c\x65\x20\x7a"
      "\x0b\x65\x6c\x65\x72\x74\x65\x78\x5f\x69\x6e\x64\x69\x63\x65\x73\x0a\x70\x72\x6f\x70\x65"
      "\x72\x74\x79\x20\x75\x63\x68\x61\x72\x20\x6c\x61\x62\x65\x6c\x0a\x70\x72\x6f\x70\x65\x72"
      "\x74\x79\x20\x75\x63\x68\x61\x72\x20\x6f\x70\x6c\x79\x0a\x66\x6f\x72\x6d\x61\x74\x20\x62"
      "\x69\x6e\x61\x72\x79\x5f\x6c\x69\x74\x74\x6c\x65\x5f\x65\x6e\x64\x69\x61\x6e\x20\x31\x2e"
      "\x30\x0a\x63\x6f\x6d\x6d\x65\x6e\x74\x20\x77\x72\x69\x74\x74\x65\x6e\x20\x62\x79\x20\x73"
      "\x65\x6d\x72\x65\x63\x0a\x65\x6c\x65\x6d\x65\x6e\x74\x20\x76\x65\x72\x74\x65\x78\x20\x34"
      "\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x64\x6f\x75\x62\x6c\x65\x20\x78\x0a\x70\x72\x6f"
      "\x70\x65\x72\x74\x79\x20\x64\x6f\x75\x62\x6c\x65\x20\x79\x0a\x70\x72\x6f\x70\x65\x72\x74"
      "\x79\x20\x64\x6f\x75\x62\x6c\x65\x20\x7a\x0a\x65\x6c\x65\x6d\x65\x6e\x74\x20\x97\x9e\x9c"
      "\x9a\x20\x35\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x6c\x69\x73\x74\x20\x75\x63\x68\x61"
      "\x72\x20\x69\x6e\x74\x20\x76\x65\x72\x74\x65\x78\x5f\x69\x6e\x64\x69\x63\x65\x73\x0a\x65"
      "\x6e\x64\x5f\x68\x65\x61\x64\x65\x72\x0a\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\xf0\x3f\x00\x74\x68\x65\x5c\x72\x5f\x6c\x61\x62\x65\x6c\x0a\x65"
      "\x6e\x64\x5f\x68\x65\x61\x64\x65\x72\x0a\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x5f\x68\x6c\x65\x74\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x62\x65\x6c\x0a\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f\x03\x00\x00"
      "\x00\x00\x02\x00\x00\xf7\xfe\xff\xff\xff\xfd\xff\xfc\x00\x00\x00\x00\x01\x00\x00\x00\x03"
      "\x00\x00\x00\x02\x00\x03\x00\x00\x00\x00\x03\x00\x00\x00\x02\x00\x00\x00\x01\x00\x03\x01"
      "\x00\x00\x00\x02\x00\x00\x00\x03\x00\x64\x6f\x75\x62\x6c\x65\x61\x00\x00\x02\x01\x64\x65";
  testing::WriteBytes(dir / "two.ply", std::string(kBytes, sizeof(kBytes) - 1));
  try {
    ReadPly(dir / "two.ply");
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("two.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("second 'vertex' element"), std::string::npos) << e.what();
  }
}

TEST(Obj, RoundTripWithGroups) {
  ScratchDir dir;
  const LabelSet labels = LabelSet::DefaultUrban();
  TriMesh mesh = LabelledMesh(1, 2);
  mesh.vertex_labels.clear();
  mesh.face_other_labels.clear();
  WriteObj(dir / "m.obj", mesh, labels);
  EXPECT_TRUE(fs::exists(dir / "m.mtl"));
  EXPECT_NE(ReadFileToString(dir / "m.mtl").find("newmtl building"), std::string::npos);
  const std::string text = ReadFileToString(dir / "m.obj");
  EXPECT_NE(text.find("g ground\nusemtl ground\n"), std::string::npos) << text;
  ExpectSameMesh(mesh, ReadObj(dir / "m.obj", labels));  // faces already sorted by label
  const TriMesh plain = ReadObj(dir / "m.obj");
  EXPECT_TRUE(plain.face_labels.empty());
  EXPECT_EQ(plain.triangles, mesh.triangles);
}

TEST(Obj, ReadsPolygonsNegativeIndicesAndExternalNames) {
  ScratchDir dir;
  LabelSet labels = LabelSet::DefaultUrban();
  labels.MapExternal({"Road", 3, ExternalTarget::kLabel, 1});
  testing::WriteBytes(dir / "p.obj", "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\n"
                                     "g Road\nf 1/1 2/1 3/1 4/1\ng building\nf -4//1 -2//1 -1//1\n");
  const TriMesh m = ReadObj(dir / "p.obj", labels);
  ASSERT_EQ(m.num_triangles(), 3u);
  EXPECT_EQ(m.face_labels, (std::vector<int>{1, 1, 2}));
  EXPECT_EQ(m.triangles[2], Eigen::Vector3i(0, 2, 3));
  EXPECT_DOUBLE_EQ(m.Area(), 1.5);
}

TEST(Obj, BadInputsNameTheFile) {
  ScratchDir dir;
  const LabelSet labels = LabelSet::DefaultUrban();
  const fs::path range = dir / "range.obj";
  testing::WriteBytes(range, "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  ExpectFormatError(range, [&] { ReadObj(range); }, "line 3");
  const fs::path nan = dir / "nan.obj";
  testing::WriteBytes(nan, "v 0 nan 0\n");
  ExpectFormatError(nan, [&] { ReadObj(nan); }, "not finite");
  const fs::path garbage = dir / "garbage.obj";
  testing::WriteBytes(garbage, "v 0 x 0\n");
  ExpectFormatError(garbage, [&] { ReadObj(garbage); }, "'x'");
  const fs::path group = dir / "group.obj";
  testing::WriteBytes(group, "v 0 0 0\nv 1 0 0\nv 0 1 0\ng water\nf 1 2 3\n");
  EXPECT_NO_THROW(ReadObj(group));
  ExpectFormatError(group, [&] { ReadObj(group, labels); }, "water");
  const fs::path two = dir / "two.obj";
  testing::WriteBytes(two, "v 0 0 0\nv 1 0 0\nf 1 2\n");
  ExpectFormatError(two, [&] { ReadObj(two); }, "2 corners");
  EXPECT_THROW(ReadObj(dir / "missing.obj"), IoError);
}

}  // namespace
}  // namespace semrec
