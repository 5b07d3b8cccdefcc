#include "engine/synth/synth.h"

#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tbb/parallel_for.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/eval/sample_io.h"
#include "engine/image/label_png_io.h"
#include "engine/image/map_io.h"
#include "engine/image/preview.h"
#include "engine/synth/mesh_import.h"
#include "engine/synth/random.h"
#include "engine/synth/synth_visibility.h"
#include "engine/synth/voxelize.h"
#include "engine/volume/volume_io.h"

namespace semrec {
namespace fs = std::filesystem;

bool SynthOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (out_dir.empty()) return fail("out_dir is empty: name the output folder");
  if (source != SceneSource::kTown && input.empty())
    return fail("input is empty: --cityjson / --mesh need a file");
  if (source == SceneSource::kMesh && mesh_label.empty()) return fail("mesh_label is empty");
  if (!(voxel_size_m > 0 && voxel_size_m < 100))
    return fail(fmt::format("voxel_size_m = {} must be in (0, 100)", voxel_size_m));
  std::string sub;
  if (!town.Check(&sub)) return fail("town: " + sub);
  if (!cityjson.Check(&sub)) return fail("cityjson: " + sub);
  if (!mesh.Check(&sub)) return fail(sub);
  if (!cameras.Check(&sub)) return fail("cameras: " + sub);
  if (!depth_noise.Check(&sub)) return fail("depth noise: " + sub);
  if (!score_noise.Check(&sub)) return fail("score noise: " + sub);
  return true;
}

Scene BuildScene(const SynthOptions& o) {
  switch (o.source) {
    case SceneSource::kTown: {
      TownOptions t = o.town;
      t.seed = o.seed;
      return MakeTown(t);
    }
    case SceneSource::kCityJson: {
      CityJsonSceneOptions c = o.cityjson;
      c.seed = o.seed;
      return MakeCityJsonScene(ReadCityJson(o.input), c);
    }
    case SceneSource::kMesh: return MakeMeshScene(o.input, o.mesh_label, o.mesh);
  }
  throw ValueError("unknown scene source");
}

namespace {

// External classes of the score maps and label images: "sky" (id 0) and
// every occupied label under its own name and id.
LabelSet DatasetLabels(const LabelSet& labels) {
  LabelSet out = labels;
  out.MapExternal({"sky", 0, ExternalTarget::kSky, -1});
  for (int l = 1; l < labels.size(); ++l)
    out.MapExternal({labels[l].name, l, ExternalTarget::kLabel, l});
  return out;
}

void WritePng(const fs::path& path, int w, int h, const std::vector<std::uint8_t>& rgb) {
  cv::Mat img(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = 3 * (static_cast<size_t>(y) * w + x);
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(rgb[i + 2], rgb[i + 1], rgb[i]);  // BGR
    }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw IoError(path, "PNG encoding failed");
  WriteTextFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

SynthSummary RunSynth(const SynthOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("synth options: " + why);
  ScopedTimer timer("synth");
  const fs::path out = options.out_dir;
  Scene scene = BuildScene(options);
  SEMREC_LOG_INFO("synth: scene with {} solids, {} triangles", scene.solids.size(),
                  scene.num_triangles());
  const RayCaster caster(scene);
  TrajectoryOptions cams = options.cameras;
  cams.seed = static_cast<std::uint32_t>(Hash(options.seed, 0xCA3) & 0xFFFFFFFFu);
  const std::vector<SynthView> views = MakeTrajectories(scene, caster, cams);

  Dataset dataset;
  dataset.labels = DatasetLabels(scene.labels);
  dataset.up = Eigen::Vector3d::UnitZ();
  dataset.scale_known = true;  // the scene is built in metres
  dataset.image_dir = out / "images";
  const GridSpec spec = GtGridFor(scene, options.voxel_size_m);
  dataset.roi = spec.BoundsM();
  dataset.cameras[1] = views.front().camera;
  std::vector<std::string> class_names = {"sky"};
  for (int l = 1; l < scene.labels.size(); ++l) class_names.push_back(scene.labels[l].name);

  std::vector<FloatImage> clean_depths(views.size());
  Progress progress("render", views.size());
  for (size_t v = 0; v < views.size(); ++v) {
    const SynthView& sv = views[v];
    const RenderedView r = RenderView(scene, caster, sv.camera, sv.cam_from_world, options.render);
    const std::string image_name = sv.name + ".png";
    WritePng(out / "images" / image_name, sv.camera.width, sv.camera.height, r.rgb);
    const std::uint64_t view_seed = Hash(options.seed, v, 0x51E1);
    const FloatImage noisy = ApplyDepthNoise(r.depth, options.depth_noise, Hash(view_seed, 1));
    WriteDepthMap(SemrecMapPath(out, MapKind::kDepth, image_name), noisy);
    WriteDepthMap(out / "gt" / "depth" / (sv.name + ".exr"), r.depth);
    const FloatImage scores =
        MakeScoreMap(r.labels, class_names, options.score_noise, Hash(view_seed, 2));
    WriteScoreMap(SemrecMapPath(out, MapKind::kScores, image_name), scores,
                  {.pixel_type = ExrPixelType::kHalf});
    WriteLabelPng(SemrecMapPath(out, MapKind::kLabels, image_name), r.labels);
    if (options.previews) {
      const auto table = LabelColorTable(scene.labels);
      WriteColorizedDepthPng(out / "previews" / (sv.name + ".depth.png"), r.depth);
      WriteColorizedDepthPng(out / "previews" / (sv.name + ".depth_noisy.png"), noisy);
      WriteLabelColorPng(out / "previews" / (sv.name + ".labels.png"), r.labels, table);
      LabelImage argmax(r.labels.width, r.labels.height);
      for (int y = 0; y < argmax.height; ++y)
        for (int x = 0; x < argmax.width; ++x) {
          int best = 0;
          for (int c = 1; c < scores.channels(); ++c)
            if (scores.at(x, y, c) > scores.at(x, y, best)) best = c;
          argmax.at(x, y) = static_cast<std::uint16_t>(best);
        }
      WriteLabelColorPng(out / "previews" / (sv.name + ".scores.png"), argmax, table);
    }
    View view;
    view.image_id = static_cast<std::uint32_t>(v + 1);
    view.name = image_name;
    view.camera_id = 1;
    view.cam_from_world = sv.cam_from_world;
    dataset.views.push_back(view);
    clean_depths[v] = r.depth;
    progress.Advance();
  }
  progress.Finish();
  WriteSemrecDataset(dataset, out);

  // Ground truth: volume, interface samples with visibility, mesh.
  const std::vector<std::int32_t> labels = VoxelizeScene(scene, spec);
  LabeledVolume volume = LabeledVolume::FromDense(spec, labels, scene.labels, {});
  volume.SetMetadata({"semrec synth", nlohmann::json{{"seed", options.seed},
                                                     {"voxel_size_m", options.voxel_size_m}}
                                          .dump()});
  SaveVolume(out / "gt_labels.vdb", volume);
  std::vector<InterfaceSample> samples = ExtractInterfaceSamples(spec, labels);
  MarkVisibleSamples(views, clean_depths, spec.voxel_size_m, &samples);
  WriteSamplesPly(out / "gt_samples.ply", samples);
  WriteSceneMesh(out / "gt_mesh.ply", scene);

  SynthSummary s;
  s.num_views = static_cast<int>(views.size());
  s.num_solids = static_cast<int>(scene.solids.size());
  s.num_triangles = scene.num_triangles();
  s.num_voxels = spec.num_voxels();
  s.num_samples = static_cast<std::int64_t>(samples.size());
  for (const auto& smp : samples) s.num_hidden_samples += smp.visible ? 0 : 1;
  nlohmann::json j;
  j["seed"] = options.seed;
  j["voxel_size_m"] = options.voxel_size_m;
  j["grid"] = spec.ToJson();
  j["views"] = s.num_views;
  j["solids"] = s.num_solids;
  j["triangles"] = s.num_triangles;
  j["samples"] = s.num_samples;
  j["hidden_samples"] = s.num_hidden_samples;
  if (options.source == SceneSource::kMesh && !scene.solids.empty()) {
    // Where the mesh stands, for placing an object prior on it (docs/priors.md).
    const Solid& solid = scene.solids.back();
    Eigen::AlignedBox3d box;
    for (int t = solid.first_triangle; t < solid.first_triangle + solid.num_triangles; ++t)
      for (int k = 0; k < 3; ++k) box.extend(scene.vertices[scene.triangles[t][k]]);
    j["mesh_box_m"] = {{"min", {box.min().x(), box.min().y(), box.min().z()}},
                       {"max", {box.max().x(), box.max().y(), box.max().z()}}};
  }
  const std::vector<std::int64_t> counts = volume.CountVoxelsPerLabel();
  for (int l = 0; l < scene.labels.size(); ++l) j["voxels_per_label"][scene.labels[l].name] = counts[l];
  WriteTextFileAtomically(out / "synth.json", j.dump(2) + "\n");
  return s;
}

}  // namespace semrec
