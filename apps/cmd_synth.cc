// `semrec synth --scene town | --cityjson FILE | --mesh FILE --label NAME --out DIR`:
// render a synthetic dataset with full ground truth (engine/synth/synth.h).
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/command.h"
#include "engine/core/errors.h"
#include "engine/synth/synth.h"

namespace semrec::app {
namespace {

struct SynthCommandOptions {
  SynthOptions synth;
  std::string scene;     // "town" (default when no file is given)
  std::string cityjson;  // CityJSON file
  std::string mesh;      // mesh file
};

void RunSynthCommand(SynthCommandOptions& o) {
  const int sources = (!o.scene.empty()) + (!o.cityjson.empty()) + (!o.mesh.empty());
  if (sources > 1) throw ValueError("give one of --scene, --cityjson, --mesh");
  if (!o.scene.empty() && o.scene != "town")
    throw ValueError(fmt::format("--scene '{}': the only procedural scene is 'town'", o.scene));
  if (!o.cityjson.empty()) {
    o.synth.source = SceneSource::kCityJson;
    o.synth.input = o.cityjson;
  } else if (!o.mesh.empty()) {
    o.synth.source = SceneSource::kMesh;
    o.synth.input = o.mesh;
  }
  const SynthSummary s = RunSynth(o.synth);
  fmt::print("wrote {}: {} views, {} solids, {} triangles, {} voxels, {} GT samples ({} seen by no camera)\n",
             o.synth.out_dir.string(), s.num_views, s.num_solids, s.num_triangles, s.num_voxels,
             s.num_samples, s.num_hidden_samples);
}

}  // namespace

void AddSynthCommand(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<SynthCommandOptions>();
  CLI::App* sub = app.add_subcommand("synth", "Render a synthetic dataset with ground truth");
  SynthOptions& s = o->synth;
  sub->add_option("--scene", o->scene, "Procedural scene: town (default)");
  sub->add_option("--cityjson", o->cityjson, "CityJSON 1.1/2.0 city model");
  sub->add_option("--mesh", o->mesh, "Mesh file (OBJ, PLY, OFF, AC3D, ...) as one class");
  sub->add_option("--label", s.mesh_label, "Class of --mesh")->capture_default_str();
  sub->add_option("--mesh-size", s.mesh.scale_to_m, "Largest extent of --mesh in metres (0 = as stored)")
      ->capture_default_str();
  sub->add_option("--mesh-margin", s.mesh.margin_m, "Ground around --mesh (m)")->capture_default_str();
  sub->add_option("--mesh-up-axis", s.mesh.up_axis, "Axis of --mesh that points up (OBJ: often 1)")
      ->capture_default_str();
  sub->add_option("--out", s.out_dir, "Output dataset folder")->required();
  sub->add_option("--seed", s.seed, "Seed of the scene, cameras and noise")->capture_default_str();
  sub->add_option("--voxel-size", s.voxel_size_m, "GT voxel edge in metres")->capture_default_str();
  sub->add_flag("--previews", s.previews, "Write PNG previews of depth, labels, scores");
  sub->add_option("--street-views", s.cameras.street_views, "Street-level views")->capture_default_str();
  sub->add_option("--orbit-views", s.cameras.orbit_views, "Orbit views")->capture_default_str();
  sub->add_option("--aerial-views", s.cameras.aerial_views, "Aerial views")->capture_default_str();
  sub->add_option("--width", s.cameras.width_px, "Image width in pixels")->capture_default_str();
  sub->add_option("--height", s.cameras.height_px, "Image height in pixels")->capture_default_str();
  sub->add_option("--hfov", s.cameras.hfov_deg, "Horizontal field of view in degrees")->capture_default_str();
  sub->add_option("--street-height", s.cameras.street_height_m, "Street camera height (m)")->capture_default_str();
  sub->add_option("--orbit-height", s.cameras.orbit_height_m, "Orbit camera height (m)")->capture_default_str();
  sub->add_option("--aerial-height", s.cameras.aerial_height_m, "Aerial height above the top (m)")->capture_default_str();
  sub->add_option("--blocks-x", s.town.blocks_x, "Town blocks along x")->capture_default_str();
  sub->add_option("--blocks-y", s.town.blocks_y, "Town blocks along y")->capture_default_str();
  sub->add_option("--trees", s.cityjson.trees, "CityJSON: trees to scatter")->capture_default_str();
  sub->add_option("--clutter", s.cityjson.clutter, "CityJSON: cars and poles to scatter")->capture_default_str();
  sub->add_option("--max-extent", s.cityjson.max_extent_m, "CityJSON: window of buildings kept (m)")->capture_default_str();
  sub->add_option("--depth-sigma", s.depth_noise.sigma_per_m2, "Depth noise sigma per m^2 of depth")->capture_default_str();
  sub->add_option("--depth-outliers", s.depth_noise.outlier_fraction, "Share of depth outliers")->capture_default_str();
  sub->add_option("--depth-holes", s.depth_noise.hole_fraction, "Share of depth holes")->capture_default_str();
  sub->add_option("--score-confusion", s.score_noise.confusion, "Probability of a wrong-class blob")->capture_default_str();
  sub->add_option("--score-blob", s.score_noise.blob_px, "Size of wrong-class blobs (px)")->capture_default_str();
  sub->add_option("--score-blur", s.score_noise.boundary_blur_px, "Blur of score logits (px)")->capture_default_str();
  sub->add_option("--score-noise", s.score_noise.logit_noise, "Per-pixel logit noise")->capture_default_str();
  sub->add_option("--score-temperature", s.score_noise.temperature, "Softmax temperature")->capture_default_str();
  commands.Add(sub, [o] { RunSynthCommand(*o); });
}

}  // namespace semrec::app
