// `semrec synth`: render a synthetic semrec dataset folder with full ground
// truth (docs/formats.md, "Synthetic datasets"):
//   dataset.json, sparse/            cameras and poses (engine/dataset/semrec_dataset.h)
//   images/<view>.png                colour images
//   depth/<view>.exr                 z-depth in metres with the depth noise model (0 = none)
//   scores/<view>.exr                class scores from the GT labels by the score noise model
//   labels/<view>.png                GT labels (semrec label ids; 0 = sky / free)
//   gt/depth/<view>.exr              noise-free depth
//   gt_mesh.ply                      the scene's triangles with a label per face
//   gt_labels.vdb                    GT labeled volume (engine/volume/volume_io.h)
//   gt_samples.ply                   GT interface samples with visibility (engine/eval/sample_io.h)
//   synth.json                       the options, counts and per-class statistics
//   previews/ (--previews)           PNGs of depth, noisy depth, labels and score argmax
//
//   SynthOptions o;  o.out_dir = "D";  o.source = SceneSource::kTown;
//   SynthSummary s = RunSynth(o);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/synth/cityjson.h"
#include "engine/synth/mesh_import.h"
#include "engine/synth/noise.h"
#include "engine/synth/render.h"
#include "engine/synth/town.h"
#include "engine/synth/trajectory.h"

namespace semrec {

enum class SceneSource { kTown, kCityJson, kMesh };

struct SynthOptions {
  // Where the scene comes from.
  SceneSource source = SceneSource::kTown;
  // CityJSON file (kCityJson) or mesh file (kMesh).
  std::filesystem::path input;
  // Label of the imported mesh (kMesh): a DefaultUrban name or a new class.
  std::string mesh_label = "building";
  // Output dataset folder (created; existing files are replaced).
  std::filesystem::path out_dir;
  // Master seed: scene, cameras and noise streams derive from it.
  std::uint32_t seed = 1;
  // Edge of a GT voxel in metres (> 0).
  double voxel_size_m = 0.25;
  // Write PNG previews of depth, labels and scores.
  bool previews = false;
  TownOptions town;
  CityJsonSceneOptions cityjson;
  // Size, ground margin and up axis of the imported mesh (kMesh).
  MeshSceneOptions mesh;
  TrajectoryOptions cameras;
  RenderOptions render;
  DepthNoiseOptions depth_noise;
  ScoreNoiseOptions score_noise;
  bool Check(std::string* why) const;
};

struct SynthSummary {
  int num_views = 0;
  int num_solids = 0;
  std::int64_t num_triangles = 0;
  std::int64_t num_voxels = 0;
  std::int64_t num_samples = 0;
  std::int64_t num_hidden_samples = 0;
};

// The scene of the options (town, CityJSON or mesh). Throws as the readers do.
Scene BuildScene(const SynthOptions& options);

// Writes the folder. Throws ValueError for bad options, IoError / FormatError
// from the readers and writers.
SynthSummary RunSynth(const SynthOptions& options);

}  // namespace semrec
