#include "pipeline/photo_workspace.h"

#include <algorithm>
#include <system_error>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"

namespace semrec {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const char* const kWorkspaceFile = "workspace.json";
const char* const kStagesFile = "stages.json";

fs::path Canonical(const fs::path& p) {
  if (p.empty()) return p;
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p) : c;
}

}  // namespace

const std::vector<std::string>& PhotoWorkspace::StageOrder() {
  static const std::vector<std::string> order = {"poses", "dataset", "depth", "scores", "fill", "fusion"};
  return order;
}

bool PhotoWorkspace::IsWorkspace(const fs::path& dir) { return fs::is_regular_file(dir / kWorkspaceFile); }

PhotoWorkspace PhotoWorkspace::Create(const fs::path& root, const fs::path& images, const fs::path& model) {
  if (IsWorkspace(root)) {
    PhotoWorkspace ws = Open(root);
    if (ws.images_ != Canonical(images) || ws.model_ != Canonical(model))
      throw ValueError(fmt::format(
          "workspace {} was made from images '{}' and model '{}', not '{}' and '{}': choose another --out",
          root.string(), ws.images_.string(), ws.model_.string(), Canonical(images).string(),
          Canonical(model).string()));
    return ws;
  }
  PhotoWorkspace ws;
  ws.root_ = Canonical(root);
  ws.images_ = Canonical(images);
  ws.model_ = Canonical(model);
  std::error_code ec;
  fs::create_directories(ws.root_, ec);
  if (ec) throw IoError(ws.root_, "cannot create the workspace: " + ec.message());
  json j;
  j["semrec_photo_workspace"] = kPhotoWorkspaceVersion;
  j["images"] = ws.images_.string();
  j["model"] = ws.model_.empty() ? json(nullptr) : json(ws.model_.string());
  WriteTextFileAtomically(ws.root_ / kWorkspaceFile, j.dump(2) + "\n");
  return ws;
}

PhotoWorkspace PhotoWorkspace::Open(const fs::path& root) {
  const fs::path file = root / kWorkspaceFile;
  if (!fs::exists(file)) throw FormatError(file, "missing: not a semrec photo workspace");
  const json j = json::parse(ReadFileToString(file), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) throw FormatError(file, "not a JSON object");
  if (j.value("semrec_photo_workspace", 0) != kPhotoWorkspaceVersion)
    throw FormatError(file, fmt::format("'semrec_photo_workspace' must be {}", kPhotoWorkspaceVersion));
  if (!j.contains("images") || !j["images"].is_string()) throw FormatError(file, "missing string 'images'");
  PhotoWorkspace ws;
  ws.root_ = Canonical(root);
  ws.images_ = fs::path(j["images"].get<std::string>());
  if (j.contains("model") && j["model"].is_string()) ws.model_ = fs::path(j["model"].get<std::string>());
  return ws;
}

json PhotoWorkspace::Stages() const {
  const fs::path file = root_ / kStagesFile;
  if (!fs::exists(file)) return json::object();
  json j = json::parse(ReadFileToString(file), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) throw FormatError(file, "not a JSON object (delete it to rerun every stage)");
  return j;
}

bool PhotoWorkspace::StageDone(const std::string& stage, const json& signature) const {
  const json stages = Stages();
  if (!stages.contains(stage)) return false;
  const json stored = stages[stage].value("signature", json());
  // Compare as stored text: what was written is what a rerun must reproduce.
  if (stored.dump() == json::parse(signature.dump()).dump()) return true;
  SEMREC_LOG_INFO("stage '{}': options changed, it runs again (was {}, now {})", stage, stored.dump(),
                  signature.dump());
  return false;
}

void PhotoWorkspace::MarkStageDone(const std::string& stage, const json& signature, double seconds) {
  json stages = Stages();
  stages[stage] = {{"signature", signature}, {"seconds", seconds}};
  WriteTextFileAtomically(root_ / kStagesFile, stages.dump(2) + "\n");
}

void PhotoWorkspace::ForgetFrom(const std::string& stage) {
  json stages = Stages();
  const auto& order = StageOrder();
  bool changed = false;
  for (auto it = std::find(order.begin(), order.end(), stage); it != order.end(); ++it)
    changed |= stages.erase(*it) > 0;
  if (changed) WriteTextFileAtomically(root_ / kStagesFile, stages.dump(2) + "\n");
}

}  // namespace semrec
