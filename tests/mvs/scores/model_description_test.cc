#include "mvs/scores/model_description.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

fs::path RepoModel(const std::string& name) {
  return fs::path(SEMREC_SOURCE_DIR) / "mvs" / "models" / name;
}

ModelDescription TinyModel() {
  ModelDescription m;
  m.name = "tiny";
  m.network = "tiny.onnx";
  m.input_width = 8;
  m.input_height = 4;
  m.channel_order = ChannelOrder::kRgb;
  m.mean = {1, 2, 3};
  m.stddev = {4, 5, 6};
  m.scale = 0.5;
  m.outputs_logits = false;
  m.labels = {"ground", "building"};
  m.classes = {{"Sky", ExternalTarget::kSky, ""},
               {"Road", ExternalTarget::kLabel, "ground"},
               {"House", ExternalTarget::kLabel, "building"},
               {"Void", ExternalTarget::kIgnore, ""}};
  return m;
}

// Expects FormatError whose message names the file and each of `parts`.
void ExpectFormatError(const fs::path& path, const std::vector<std::string>& parts) {
  try {
    ReadModelDescription(path);
    FAIL() << "expected FormatError for " << path;
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << p << " in " << what;
  }
}

TEST(ModelDescription, RoundTrip) {
  testing::ScratchDir dir;
  const ModelDescription m = TinyModel();
  WriteModelDescription(dir / "m.json", m);
  EXPECT_EQ(ReadModelDescription(dir / "m.json"), m);
}

TEST(ModelDescription, RepositoryFilesReadAndHaveTheReadmePreprocessing) {
  const ModelDescription camvid = ReadModelDescription(RepoModel("espnet_camvid_480x360.json"));
  EXPECT_EQ(camvid.network, "espnet_camvid_480x360.onnx");
  EXPECT_EQ(camvid.input_width, 480);
  EXPECT_EQ(camvid.input_height, 360);
  EXPECT_EQ(camvid.channel_order, ChannelOrder::kBgr);
  EXPECT_EQ(camvid.mean, (std::array<double, 3>{110.5, 109.1, 106.1}));
  EXPECT_EQ(camvid.stddev, (std::array<double, 3>{77.6, 78.6, 78.3}));
  EXPECT_DOUBLE_EQ(camvid.scale, 1.0 / 255.0);
  ASSERT_EQ(camvid.classes.size(), 12u);
  EXPECT_EQ(camvid.classes[0].target, ExternalTarget::kSky);
  EXPECT_EQ(camvid.classes[4].name, "Pavement");
  EXPECT_EQ(camvid.classes[4].label, "ground");
  EXPECT_EQ(camvid.classes[11].target, ExternalTarget::kIgnore);
  const LabelSet set = camvid.ToLabelSet();
  EXPECT_EQ(set.size(), 5);
  EXPECT_EQ(set.ResolveExternal("Tree")->label, set.Find("vegetation"));
  EXPECT_EQ(set.ResolveExternal(9)->label, set.Find("clutter"));  // Pedestrian
  EXPECT_EQ(camvid.ScoreChannels(),
            (std::vector<std::string>{"sky", "ground", "building", "vegetation", "clutter"}));

  const ModelDescription city = ReadModelDescription(RepoModel("espnet_cityscapes_1024x512.json"));
  EXPECT_EQ(city.input_width, 1024);
  EXPECT_EQ(city.input_height, 512);
  ASSERT_EQ(city.classes.size(), 20u);
  EXPECT_EQ(city.classes[10].name, "sky");
  EXPECT_EQ(city.classes[10].target, ExternalTarget::kSky);
  EXPECT_EQ(city.classes[19].target, ExternalTarget::kIgnore);
  EXPECT_EQ(city.mean, (std::array<double, 3>{72.39, 82.91, 73.16}));
}

TEST(ModelDescription, BadFilesNameFileKeyAndValue) {
  testing::ScratchDir dir;
  const std::string good_input =
      R"("input": {"width": 8, "height": 4, "channel_order": "BGR", "mean": [0,0,0], "std": [1,1,1], "scale": 1})";
  auto write = [&](const std::string& name, const std::string& body) {
    testing::WriteBytes(dir / name, body);
    return dir / name;
  };
  ExpectFormatError(write("notjson.json", "{\"semrec_model_version\": 1,"), {"JSON"});
  // fuzz_model_description: a number too large for a double is nlohmann's
  // out_of_range, not parse_error; it escaped as an untyped exception.
  ExpectFormatError(write("huge.json", "{\"semrec_model_version\": 111111111E1111}"), {"JSON", "overflow"});
  ExpectFormatError(write("missing.json", R"({"semrec_model_version": 1, "network": "a.onnx", )" +
                                              good_input + R"(, "output": "logits"})"),
                    {"classes", "missing"});
  ExpectFormatError(write("mean.json", R"({"semrec_model_version": 1, "network": "a.onnx",
      "input": {"width": 8, "height": 4, "channel_order": "BGR", "mean": [0,0], "std": [1,1,1], "scale": 1},
      "output": "logits", "classes": [{"name": "A", "to": "sky"}]})"),
                    {"input.mean", "[0,0]"});
  ExpectFormatError(write("order.json", R"({"semrec_model_version": 1, "network": "a.onnx",
      "input": {"width": 8, "height": 4, "channel_order": "BRG", "mean": [0,0,0], "std": [1,1,1], "scale": 1},
      "output": "logits", "classes": [{"name": "A", "to": "sky"}]})"),
                    {"input.channel_order", "BRG"});
  ExpectFormatError(write("unknown.json", R"({"semrec_model_version": 1, "network": "a.onnx", )" +
                                              good_input + R"(, "output": "logits",
      "classes": [{"name": "A", "to": "sky"}, {"name": "Lamp", "to": "streetlight"}]})"),
                    {"classes[1].to", "streetlight", "Lamp"});
  ExpectFormatError(write("size.json", R"({"semrec_model_version": 1, "network": "a.onnx",
      "input": {"width": 0, "height": 4, "channel_order": "BGR", "mean": [0,0,0], "std": [1,1,1], "scale": 1},
      "output": "logits", "classes": [{"name": "A", "to": "sky"}]})"),
                    {"input.width", "0"});
  ExpectFormatError(write("std.json", R"({"semrec_model_version": 1, "network": "a.onnx",
      "input": {"width": 8, "height": 4, "channel_order": "BGR", "mean": [0,0,0], "std": [1,0,1], "scale": 1},
      "output": "logits", "classes": [{"name": "A", "to": "sky"}]})"),
                    {"input.std"});
  ExpectFormatError(write("dup.json", R"({"semrec_model_version": 1, "network": "a.onnx", )" +
                                          good_input + R"(, "output": "logits",
      "classes": [{"name": "A", "to": "sky"}, {"name": "A", "to": "ground"}]})"),
                    {"classes[1].name", "'A'"});
  ExpectFormatError(write("version.json", R"({"semrec_model_version": 7})"),
                    {"semrec_model_version", "7"});
  ExpectFormatError(write("output.json", R"({"semrec_model_version": 1, "network": "a.onnx", )" +
                                             good_input + R"(, "output": "scores",
      "classes": [{"name": "A", "to": "sky"}]})"),
                    {"output", "scores"});
  ExpectFormatError(write("allignored.json", R"({"semrec_model_version": 1, "network": "a.onnx", )" +
                                                 good_input + R"(, "output": "logits",
      "classes": [{"name": "A", "to": "ignore"}]})"),
                    {"ignored"});
  EXPECT_THROW(ReadModelDescription(dir / "absent.json"), IoError);

  ModelDescription bad = TinyModel();
  bad.classes[1].label = "tree";
  EXPECT_THROW(WriteModelDescription(dir / "bad.json", bad), ValueError);
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

TEST(ModelDescription, FindNetworkFileLookupOrder) {
  testing::ScratchDir dir;
  fs::create_directories(dir / "explicit");
  fs::create_directories(dir / "env");
  fs::create_directories(dir / "desc");
  const ModelDescription m = TinyModel();
  testing::WriteBytes(dir / "env" / "tiny.onnx", "x");
  testing::WriteBytes(dir / "desc" / "tiny.onnx", "x");
  const fs::path desc = dir / "desc" / "m.json";
  ::setenv("SEMREC_MODELS", (dir / "env").c_str(), 1);
  EXPECT_EQ(FindNetworkFile(m, desc, ""), dir / "env" / "tiny.onnx");
  ::unsetenv("SEMREC_MODELS");
  EXPECT_EQ(FindNetworkFile(m, desc, ""), dir / "desc" / "tiny.onnx");
  // An explicit folder is the only one tried; the error lists it.
  try {
    FindNetworkFile(m, desc, dir / "explicit");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "explicit" / "tiny.onnx").string()),
              std::string::npos)
        << e.what();
  }
  testing::WriteBytes(dir / "explicit" / "tiny.onnx", "x");
  EXPECT_EQ(FindNetworkFile(m, desc, dir / "explicit"), dir / "explicit" / "tiny.onnx");
}

}  // namespace
}  // namespace semrec
