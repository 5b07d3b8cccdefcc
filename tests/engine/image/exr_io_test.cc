#include "engine/image/exr_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfPreviewImage.h>
#include <OpenEXR/ImfStringVectorAttribute.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "tests/engine/image/image_test_util.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

using testing::ExpectThrows;
using testing::FileBytes;
using testing::RandomImage;
using testing::ScratchDir;
using testing::WriteBytes;
namespace fs = std::filesystem;

// Writes an EXR directly with OpenEXR (an independent writer): channels in
// `names`, pixel (x, y) of channel c = 1000 c + 10 y + x, data window origin
// at (ox, oy), optional semrec_channels attribute.
void WriteReferenceExr(const std::filesystem::path& path, int w, int h,
                       const std::vector<std::string>& names, int ox = 0, int oy = 0,
                       const std::vector<std::string>* order_attr = nullptr) {
  Imath::Box2i data_window({ox, oy}, {ox + w - 1, oy + h - 1});
  Imf::Header header(data_window, data_window);
  std::vector<std::vector<float>> planes;
  for (size_t c = 0; c < names.size(); ++c) {
    header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
    std::vector<float> plane(static_cast<size_t>(w * h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) plane[static_cast<size_t>(y * w + x)] = 1000.0f * c + 10 * y + x;
    planes.push_back(std::move(plane));
  }
  if (order_attr) header.insert("semrec_channels", Imf::StringVectorAttribute(*order_attr));
  Imf::FrameBuffer fb;
  for (size_t c = 0; c < names.size(); ++c)
    fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, planes[c].data(), data_window));
  Imf::OutputFile out(path.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(h);
}

void ExpectSameImage(const FloatImage& a, const FloatImage& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.channel_names, b.channel_names);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (size_t i = 0; i < a.data.size(); ++i) ASSERT_EQ(a.data[i], b.data[i]) << "index " << i;
}

TEST(ExrIo, FloatRoundTripIsExactAndKeepsChannelOrder) {
  ScratchDir dir;
  // Deliberately not alphabetical: EXR itself would sort them.
  const FloatImage image = RandomImage(13, 7, {"sky", "building", "road"}, -50.0f, 50.0f);
  for (ExrCompression c : {ExrCompression::kNone, ExrCompression::kRle, ExrCompression::kZips,
                           ExrCompression::kZip, ExrCompression::kPiz}) {
    const auto path = dir / "scores.exr";
    WriteExr(path, image, {.pixel_type = ExrPixelType::kFloat, .compression = c});
    ExpectSameImage(ReadExr(path), image);
  }
}

TEST(ExrIo, FileStoresChannelsSortedWithOrderAttribute) {
  ScratchDir dir;
  const auto path = dir / "n.exr";
  WriteExr(path, RandomImage(4, 3, {"nz", "nx", "ny"}, -1.0f, 1.0f));
  Imf::InputFile file(path.c_str());
  std::vector<std::string> stored;
  for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
    stored.emplace_back(it.name());
    EXPECT_EQ(it.channel().type, Imf::FLOAT);
  }
  EXPECT_EQ(stored, (std::vector<std::string>{"nx", "ny", "nz"}));
  const auto* attr =
      file.header().findTypedAttribute<Imf::StringVectorAttribute>("semrec_channels");
  ASSERT_NE(attr, nullptr);
  EXPECT_EQ(attr->value(), (std::vector<std::string>{"nz", "nx", "ny"}));
}

TEST(ExrIo, HalfRoundTripWithinHalfPrecision) {
  ScratchDir dir;
  const auto path = dir / "depth.exr";
  const FloatImage image = RandomImage(31, 17, {"Z"}, 0.0f, 1000.0f);
  WriteExr(path, image, {.pixel_type = ExrPixelType::kHalf});
  const FloatImage back = ReadExr(path);
  ASSERT_EQ(back.channel_names, image.channel_names);
  ASSERT_EQ(back.data.size(), image.data.size());
  double max_rel = 0.0;
  for (size_t i = 0; i < image.data.size(); ++i) {
    // Round to nearest with 11 significant bits: relative error <= 2^-11.
    const double err = std::fabs(back.data[i] - image.data[i]);
    EXPECT_LE(err, std::fabs(image.data[i]) * std::ldexp(1.0, -11) + 1e-7) << i;
    if (image.data[i] > 1.0f) max_rel = std::max(max_rel, err / image.data[i]);
  }
  EXPECT_GT(max_rel, 0.0);  // it really was stored as half
  Imf::InputFile file(path.c_str());
  EXPECT_EQ(file.header().channels().findChannel("Z")->type, Imf::HALF);
}

TEST(ExrIo, NonFiniteValuesSurviveTheGenericReader) {
  ScratchDir dir;
  FloatImage image(3, 1, {"Z"});
  image.at(0, 0) = std::numeric_limits<float>::quiet_NaN();
  image.at(1, 0) = std::numeric_limits<float>::infinity();
  image.at(2, 0) = -std::numeric_limits<float>::infinity();
  for (ExrPixelType type : {ExrPixelType::kFloat, ExrPixelType::kHalf}) {
    WriteExr(dir / "z.exr", image, {.pixel_type = type});
    const FloatImage back = ReadExr(dir / "z.exr");
    EXPECT_TRUE(std::isnan(back.at(0, 0)));
    EXPECT_EQ(back.at(1, 0), std::numeric_limits<float>::infinity());
    EXPECT_EQ(back.at(2, 0), -std::numeric_limits<float>::infinity());
  }
}

TEST(ExrIo, ReadsForeignFileInFileOrderWithDataWindowOffset) {
  ScratchDir dir;
  const auto path = dir / "foreign.exr";
  WriteReferenceExr(path, 4, 3, {"nz", "nx", "ny"}, /*ox=*/10, /*oy=*/-20);
  const FloatImage image = ReadExr(path);
  ASSERT_EQ(image.width, 4);
  ASSERT_EQ(image.height, 3);
  ASSERT_EQ(image.channel_names, (std::vector<std::string>{"nx", "ny", "nz"}));
  // Reference value of channel c (in the writer's order) is 1000 c + 10 y + x.
  EXPECT_EQ(image.at(0, 0, 0), 1000.0f);       // nx was written second
  EXPECT_EQ(image.at(3, 2, 1), 2000.0f + 23);  // ny third
  EXPECT_EQ(image.at(2, 1, 2), 12.0f);         // nz first
}

TEST(ExrIo, ReadsTiledFiles) {
  ScratchDir dir;
  const auto path = dir / "tiled.exr";
  const int w = 37, h = 21;
  std::vector<float> plane(static_cast<size_t>(w * h));
  for (int i = 0; i < w * h; ++i) plane[static_cast<size_t>(i)] = 0.5f * i;
  {
    Imf::Header header(w, h);
    header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    header.setTileDescription(Imf::TileDescription(16, 8, Imf::ONE_LEVEL));
    Imf::TiledOutputFile out(path.c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Z", Imf::Slice::Make(Imf::FLOAT, plane.data(), header.dataWindow()));
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  }
  const FloatImage image = ReadExr(path);
  ASSERT_EQ(image.width, w);
  ASSERT_EQ(image.height, h);
  EXPECT_EQ(image.data, plane);
}

TEST(ExrIo, OrderAttributeThatDoesNotMatchChannelsIsIgnored) {
  ScratchDir dir;
  const std::vector<std::string> wrong = {"b", "zzz"};
  WriteReferenceExr(dir / "a.exr", 2, 2, {"b", "a"}, 0, 0, &wrong);
  EXPECT_EQ(ReadExr(dir / "a.exr").channel_names, (std::vector<std::string>{"a", "b"}));
  const std::vector<std::string> dup = {"b", "b"};
  WriteReferenceExr(dir / "b.exr", 2, 2, {"b", "a"}, 0, 0, &dup);
  EXPECT_EQ(ReadExr(dir / "b.exr").channel_names, (std::vector<std::string>{"a", "b"}));
  const std::vector<std::string> right = {"b", "a"};
  WriteReferenceExr(dir / "c.exr", 2, 2, {"b", "a"}, 0, 0, &right);
  const FloatImage c = ReadExr(dir / "c.exr");
  EXPECT_EQ(c.channel_names, right);
  EXPECT_EQ(c.at(1, 1, 0), 11.0f);  // "b" was written as channel 0
}

TEST(ExrIo, MissingFileIsIoError) {
  ScratchDir dir;
  ExpectThrows<IoError>([&] { ReadExr(dir / "missing.exr"); }, {"missing.exr", "does not exist"});
}

TEST(ExrIo, WrongHeaderIsFormatError) {
  ScratchDir dir;
  WriteBytes(dir / "text.exr", "this is not an EXR file at all, just text\n");
  ExpectThrows<FormatError>([&] { ReadExr(dir / "text.exr"); }, {"text.exr"});
  WriteBytes(dir / "empty.exr", "");
  ExpectThrows<FormatError>([&] { ReadExr(dir / "empty.exr"); }, {"empty.exr"});
}

TEST(ExrIo, TruncatedFileIsFormatError) {
  ScratchDir dir;
  WriteExr(dir / "full.exr", RandomImage(64, 64, {"Z"}, 0.0f, 1.0f),
           {.compression = ExrCompression::kNone});
  const std::string bytes = FileBytes(dir / "full.exr");
  for (size_t keep : {bytes.size() / 2, bytes.size() - 10, size_t{40}}) {
    WriteBytes(dir / "cut.exr", bytes.substr(0, keep));
    ExpectThrows<FormatError>([&] { ReadExr(dir / "cut.exr"); }, {"cut.exr"});
  }
}

// A damaged header whose data window spans 2^28 lines or columns: OpenEXR
// sizes its tables from it while opening, before semrec's size check can
// run. It is refused by OpenEXR's header check under semrec's limit, with a
// message naming the limit (without it: "Early end of file" or "maximum
// bytes per scanline exceeds maximum permissible size").
TEST(ExrIo, HugeDataWindowInTheHeaderIsRefusedBeforeAllocating) {
  ScratchDir dir;
  WriteExr(dir / "small.exr", RandomImage(8, 8, {"Z"}, 0.0f, 1.0f),
           {.compression = ExrCompression::kNone});
  const std::string bytes = FileBytes(dir / "small.exr");
  const std::string key("dataWindow\0box2i\0", 17);
  const size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  // Attribute value after the name, the type and the int32 size: xmin, ymin, xmax, ymax.
  for (const size_t field : {size_t{2}, size_t{3}}) {
    std::string damaged = bytes;
    // 2^28: inside OpenEXR's own validity bound (< 2^30), far above semrec's 2^20.
    const std::int32_t huge = std::int32_t{1} << 28;
    std::memcpy(&damaged[at + key.size() + 4 + 4 * field], &huge, sizeof huge);
    WriteBytes(dir / "huge.exr", damaged);
    ExpectThrows<FormatError>([&] { ReadExr(dir / "huge.exr"); },
                              {"huge.exr", "exceeds the maximum"});
  }
}

// fuzz_exr (a 10 s timeout under ASan): an attribute of unknown type whose
// size field claims ~2 GB in a 116-byte file; OpenEXR allocated and cleared
// that much before reading it. The header walk refuses it first.
TEST(ExrIo, AttributeSizeBeyondTheFileIsRefusedBeforeOpenExrAllocates) {
  ScratchDir dir;
  static const char kBytes[] =
      "\x76\x2f\x31\x01\x02\x00\x00\x00\x63\x68\x61\x6e\x6e\x65\x6c\x25\x73\x00\x63\x68\x6c\x69"
      "\x73\x74\x00\x13\x00\x00\x00\x5a\x00\x02\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x01"
      "\x00\x00\x00\x00\x63\x01\x00\x00\x40\x65\x73\x73\x69\x6f\x6e\x00\x63\x6f\x6d\x70\x72\x65"
      "\x73\x73\x69\x6f\x6e\x00\x01\x00\x00\x00\x43\x01\x00\x00\x00\x00\x00\x00\x00\xf7\xff\x01"
      "\xed\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x3f\x00\x00\x80\x3f\x00\x00\xc0\x3f\x00\x00"
      "\x00\x40\x00\x00\x00\x00";
  WriteBytes(dir / "attr.exr", std::string(kBytes, sizeof(kBytes) - 1));
  ExpectThrows<FormatError>([&] { ReadExr(dir / "attr.exr"); }, {"attr.exr", "claims"});
}

// Offset of the value of attribute `name` of `type` in an EXR file's bytes
// (after its name, type and int32 size).
size_t AttributeValueAt(const std::string& bytes, const std::string& name, const std::string& type) {
  const std::string key = name + std::string(1, '\0') + type + std::string(1, '\0');
  const size_t at = bytes.find(key);
  EXPECT_NE(at, std::string::npos) << name;
  return at + key.size() + 4;
}

void PutInt32(std::string* bytes, size_t at, std::int32_t v) { std::memcpy(&(*bytes)[at], &v, 4); }

// fuzz_exr (out of memory): a string inside the stringvector semrec_channels
// claimed 1.75 GB; OpenEXR sizes each string by its own length, not by the
// attribute's. The committed input is refused by the header walk; the
// constructed one below isolates the string length.
TEST(ExrIo, StringInsideAStringVectorLongerThanItsAttributeIsRefused) {
  const fs::path fuzzed =
      fs::path(SEMREC_FUZZ_REGRESSIONS_DIR) / "exr-stringvector-1.75GB-string.exr";
  ASSERT_TRUE(fs::exists(fuzzed)) << fuzzed;
  ExpectThrows<FormatError>([&] { ReadExr(fuzzed); }, {"corrupt OpenEXR header"});

  ScratchDir dir;
  WriteExr(dir / "good.exr", RandomImage(4, 3, {"Z", "conf"}, 0.0f, 1.0f));
  std::string bytes = FileBytes(dir / "good.exr");
  const size_t value = AttributeValueAt(bytes, "semrec_channels", "stringvector");
  PutInt32(&bytes, value, 1751711944);  // the first string's length
  WriteBytes(dir / "bad.exr", bytes);
  ExpectThrows<FormatError>([&] { ReadExr(dir / "bad.exr"); },
                            {"bad.exr", "stringvector 'semrec_channels'", "1751711944"});
}

// OpenEXR reads a known type at its own size whatever the file declares.
TEST(ExrIo, KnownAttributeTypeWithAnotherSizeIsRefused) {
  ScratchDir dir;
  WriteExr(dir / "good.exr", RandomImage(4, 3, {"Z"}, 0.0f, 1.0f));
  std::string bytes = FileBytes(dir / "good.exr");
  PutInt32(&bytes, AttributeValueAt(bytes, "compression", "compression") - 4, 2);
  WriteBytes(dir / "bad.exr", bytes);
  ExpectThrows<FormatError>([&] { ReadExr(dir / "bad.exr"); },
                            {"bad.exr", "'compression' of type compression", "declares 2 bytes"});
}

// A preview allocates width x height RGBA pixels whatever its attribute holds.
TEST(ExrIo, PreviewLargerThanItsAttributeIsRefused) {
  ScratchDir dir;
  Imf::Header header(2, 2);
  header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  header.setPreviewImage(Imf::PreviewImage(2, 2));
  {
    float px[4] = {1, 2, 3, 4};
    Imf::OutputFile out((dir / "p.exr").c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(px), sizeof(float), 2 * sizeof(float)));
    out.setFrameBuffer(fb);
    out.writePixels(2);
  }
  EXPECT_NO_THROW(ReadExr(dir / "p.exr"));
  std::string bytes = FileBytes(dir / "p.exr");
  PutInt32(&bytes, AttributeValueAt(bytes, "preview", "preview"), 40000);  // width
  WriteBytes(dir / "bad.exr", bytes);
  ExpectThrows<FormatError>([&] { ReadExr(dir / "bad.exr"); },
                            {"bad.exr", "preview 'preview'", "40000x2"});
}

TEST(ExrIo, WriterRejectsBadImages) {
  ScratchDir dir;
  const auto path = dir / "bad.exr";
  ExpectThrows<ValueError>([&] { WriteExr(path, FloatImage()); }, {"bad.exr", "empty"});
  ExpectThrows<ValueError>(
      [&] {
        WriteExr(path, FloatImage(2, 2, {"a", "a"}));
      },
      {"bad.exr", "duplicate channel name 'a'"});
  ExpectThrows<ValueError>([&] { WriteExr(path, FloatImage(2, 2, {""})); }, {"bad.exr"});
  FloatImage short_data(2, 2, {"Z"});
  short_data.data.pop_back();
  ExpectThrows<ValueError>([&] { WriteExr(path, short_data); }, {"bad.exr", "3 values"});
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ExrIo, HalfOverflowIsValueErrorAndLeavesOldFile) {
  ScratchDir dir;
  const auto path = dir / "depth.exr";
  WriteExr(path, FloatImage(3, 2, {"Z"}, 1.0f));
  const std::string before = FileBytes(path);
  FloatImage big(3, 2, {"Z"}, 1.0f);
  big.at(2, 1) = 1.0e5f;
  ExpectThrows<ValueError>([&] { WriteExr(path, big, {.pixel_type = ExrPixelType::kHalf}); },
                           {"depth.exr", "(2, 1)", "100000"});
  EXPECT_EQ(FileBytes(path), before);
  WriteExr(path, big);  // float holds it
  EXPECT_EQ(ReadExr(path).at(2, 1), 1.0e5f);
}

TEST(ExrIo, OptionsCheckNamesFieldAndValue) {
  std::string why;
  EXPECT_TRUE(ExrOptions{}.Check(&why));
  EXPECT_FALSE((ExrOptions{.pixel_type = static_cast<ExrPixelType>(7)}.Check(&why)));
  EXPECT_THAT(why, ::testing::HasSubstr("pixel_type = 7"));
  const ExrOptions bad{.compression = static_cast<ExrCompression>(-1)};
  EXPECT_FALSE(bad.Check(&why));
  EXPECT_THAT(why, ::testing::HasSubstr("compression = -1"));
  ScratchDir dir;
  ExpectThrows<ValueError>([&] { WriteExr(dir / "o.exr", FloatImage(1, 1, {"Z"}), bad); },
                           {"o.exr", "compression = -1"});
}

}  // namespace
}  // namespace semrec
