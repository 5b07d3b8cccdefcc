// `semrec train-prior --cityjson FILE --out prior.json`: learns a parametric
// smoothness prior per label transition (docs/priors.md) and writes a prior
// file that `semrec reconstruct --prior` reads. With `--object-meshes A.obj
// B.obj ... --out car_prior.vdb` it trains a discrete object shape prior
// (docs/priors.md, "Object shape priors") instead.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/command.h"
#include "engine/core/errors.h"
#include "priors/object_prior_mesh.h"
#include "priors/train_prior_run.h"

namespace semrec::app {
namespace {

struct TrainPriorCommandOptions {
  std::vector<std::string> cityjson;  // CityJSON models
  std::vector<std::string> meshes;    // labelled .ply / .obj
  std::string labels;                 // label set file, empty = DefaultUrban
  std::string out;                    // prior file
  std::vector<std::string> families;  // empty = all
  bool no_infer_terrain = false;
  TrainPriorRunOptions run;
  std::vector<std::string> object_meshes;  // meshes of one object class
  std::string object_alignments;           // JSON alignments file
  ObjectPriorOptions object;
};

void RunTrainObjectPriorCommand(const TrainPriorCommandOptions& o) {
  if (!o.cityjson.empty() || !o.meshes.empty())
    throw ValueError("--object-meshes trains an object prior; it cannot be combined with --cityjson or --mesh");
  ObjectPriorRunOptions run;
  for (const auto& p : o.object_meshes) run.meshes.emplace_back(p);
  run.out = o.out;
  run.alignments = o.object_alignments;
  run.prior = o.object;
  const ObjectPrior prior = RunTrainObjectPrior(run);
  fmt::print("{}", FormatObjectPriorSummary(prior));
  fmt::print("object prior written to {}\n", o.out);
}

void RunTrainPriorCommand(TrainPriorCommandOptions o) {
  if (!o.object_meshes.empty()) return RunTrainObjectPriorCommand(o);
  for (const auto& p : o.cityjson) o.run.cityjson.emplace_back(p);
  for (const auto& p : o.meshes) o.run.meshes.emplace_back(p);
  o.run.labels = o.labels;
  o.run.out = o.out;
  o.run.cityjson_options.up_axis = o.run.train.up_axis;
  o.run.cityjson_options.infer_terrain_from_footprints = !o.no_infer_terrain;
  if (!o.families.empty()) {
    o.run.train.families.clear();
    for (const auto& f : o.families) o.run.train.families.push_back(PsiFamilyFromName(f));
  }
  const TrainedPrior trained = RunTrainPrior(o.run);
  fmt::print("{}", FormatTrainingSummary(trained));
  fmt::print("prior written to {}\n", o.out);
}

}  // namespace

void AddTrainPriorCommand(CLI::App& app, Commands& commands) {
  auto opts = std::make_shared<TrainPriorCommandOptions>();
  TrainPriorCommandOptions& o = *opts;
  CLI::App* sub = app.add_subcommand(
      "train-prior", "Learn parametric Wulff-shape priors from labelled surfaces (CityJSON, meshes)");
  sub->add_option("--cityjson", o.cityjson, "CityJSON model(s) to train from")->check(CLI::ExistingFile);
  sub->add_option("--mesh", o.meshes,
                  "Labelled mesh(es): .ply with face label [other_label], .obj with label groups")
      ->check(CLI::ExistingFile);
  sub->add_option("--labels", o.labels, "Label set file (default: free ground building vegetation clutter)")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", o.out, "Output prior file (JSON; .vdb with --object-meshes)")->required();
  sub->add_option("--up-axis", o.run.train.up_axis, "World axis that points up (0, 1, 2)")
      ->check(CLI::Range(0, 2))
      ->capture_default_str();
  sub->add_option("--families", o.families, "Families to try (default: all)")->delimiter(',');
  sub->add_option("--scale", o.run.train.scale, "Multiplier of the learned costs")->capture_default_str();
  sub->add_option("--complexity-penalty", o.run.train.complexity_penalty,
                  "Multiplier of the BIC penalty (k/2) log N_eff")
      ->capture_default_str();
  sub->add_option("--unseen-area-fraction", o.run.train.unseen_area_fraction,
                  "Pseudo area of every pair, fraction of the total, for P(transition)")
      ->capture_default_str();
  sub->add_option("--normal-blur-deg", o.run.train.normal_blur_deg,
                  "Angular uncertainty of the training normals, degrees")
      ->capture_default_str();
  sub->add_option("--max-strength", o.run.train.max_strength, "Largest kappa, h of the grid")
      ->capture_default_str();
  sub->add_option("--max-z-error", o.run.train.max_z_rel_error,
                  "Bound on the Monte-Carlo relative error of Z (3 sigma)")
      ->capture_default_str();
  sub->add_flag("--no-infer-terrain", o.no_infer_terrain,
                "Do not infer ground-free samples from building footprints when a model has no terrain");
  ObjectPriorOptions& ob = o.object;
  sub->add_option("--object-meshes", o.object_meshes,
                  "Meshes of one object class (any format Assimp reads): train a discrete object prior (.vdb)")
      ->check(CLI::ExistingFile);
  sub->add_option("--object-label", ob.object_label, "Label of the object class")->capture_default_str();
  sub->add_option("--object-alignments", o.object_alignments,
                  "JSON {\"alignments\": [4x4 reference_from_mesh per mesh]} instead of the normalisation")
      ->check(CLI::ExistingFile);
  sub->add_option("--directions-level", ob.directions_level,
                  "Icosahedron subdivision level of the direction set (0..4: 12, 42, 162, 642, 2562)")
      ->capture_default_str();
  sub->add_option("--voxel-size", ob.voxel_size_m, "Voxel of the prior volume, reference metres")
      ->capture_default_str();
  sub->add_option("--reference-extent", ob.reference_extent_m,
                  "Largest bounding-box extent after normalisation, metres")
      ->capture_default_str();
  sub->add_option("--mesh-up-axis", ob.mesh_up_axis, "Axis of the mesh files that points up (0, 1, 2)")
      ->capture_default_str();
  sub->add_option("--direction-smoothing-deg", ob.direction_smoothing_deg,
                  "Sigma of the smoothing across directions, degrees")
      ->capture_default_str();
  sub->add_option("--spatial-smoothing-voxels", ob.spatial_smoothing_voxels,
                  "Sigma of the smoothing across voxels, voxels")
      ->capture_default_str();
  sub->add_option("--probability-floor", ob.probability_floor,
                  "Floor of P(n); -log of it is the default distance")
      ->capture_default_str();
  sub->add_option("--deformed-instances", ob.deformed_instances,
                  "Extra randomly stretched copies per mesh")
      ->capture_default_str();
  sub->add_option("--deform-max-stretch", ob.deform_max_stretch,
                  "Largest relative stretch per axis of the deformed copies")
      ->capture_default_str();
  commands.Add(sub, [opts] { RunTrainPriorCommand(*opts); });
}

}  // namespace semrec::app
