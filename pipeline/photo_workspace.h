// The photo workspace of `semrec reconstruct IMAGES --out WS` (docs/formats.md,
// "Photo workspace"):
//   WS/workspace.json   what the workspace was made from (images, given model)
//   WS/stages.json      finished stages with their seconds and option signature
//   WS/colmap/          COLMAP workspace: database.db, sparse/, undistorted/, steps.json, logs/
//   WS/dataset/         semrec dataset: dataset.json, sparse/, images/, scene_frame.json,
//                       depth/, confidence/, scores/
//   WS/filled/          depth/, confidence/ after the depth fill (mvs/stereo/depth_fill.h)
//   WS/model/           the fused model: labels.vdb, meshes/, slices/*.png, summary.json
// Both JSON files are written atomically; a stage is listed in stages.json only
// once all its outputs are written, so an interrupted or failed run leaves a
// workspace that continues where it stopped.
//
//   PhotoWorkspace ws = PhotoWorkspace::Open("WS");           // or Create("WS", images, model)
//   if (!ws.StageDone("depth", sig)) { ...; ws.MarkStageDone("depth", sig, seconds); }
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace semrec {

inline constexpr int kPhotoWorkspaceVersion = 1;

class PhotoWorkspace {
 public:
  // Creates (or reopens) a workspace for these inputs: writes workspace.json
  // when absent; throws ValueError naming both when WS was made from other
  // inputs. `model` is empty when poses come from SfM.
  static PhotoWorkspace Create(const std::filesystem::path& root, const std::filesystem::path& images,
                               const std::filesystem::path& model);
  // Opens an existing workspace; FormatError naming the file when
  // workspace.json is missing or malformed.
  static PhotoWorkspace Open(const std::filesystem::path& root);
  // True when `dir` holds a workspace.json.
  static bool IsWorkspace(const std::filesystem::path& dir);

  const std::filesystem::path& root() const { return root_; }
  const std::filesystem::path& images() const { return images_; }
  const std::filesystem::path& model() const { return model_; }
  std::filesystem::path colmap_dir() const { return root_ / "colmap"; }
  std::filesystem::path dataset_dir() const { return root_ / "dataset"; }
  std::filesystem::path filled_dir() const { return root_ / "filled"; }
  std::filesystem::path model_dir() const { return root_ / "model"; }

  // True when stages.json lists `stage` with this option signature.
  bool StageDone(const std::string& stage, const nlohmann::json& signature) const;
  // Records `stage` as finished (callers ForgetFrom(stage) before running it,
  // so the stages after a rerun one run again too).
  void MarkStageDone(const std::string& stage, const nlohmann::json& signature, double seconds);
  // Forgets `stage` and every later stage.
  void ForgetFrom(const std::string& stage);
  // stages.json as read now.
  nlohmann::json Stages() const;

  // The stages in order: poses, dataset, depth, scores, fill, fusion.
  static const std::vector<std::string>& StageOrder();

 private:
  PhotoWorkspace() = default;
  std::filesystem::path root_, images_, model_;
};

}  // namespace semrec
