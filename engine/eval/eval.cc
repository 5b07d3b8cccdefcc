#include "engine/eval/eval.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/eval/sample_io.h"
#include "engine/volume/volume_io.h"

namespace semrec {
namespace fs = std::filesystem;

bool EvalOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (gt.empty() && reproj.views.empty())
    return fail("gt is empty: name the GT folder or volume (it may be left out only with reproj views)");
  if (result.empty()) return fail("result is empty: name the result volume");
  if (!(tau_m >= 0 && std::isfinite(tau_m))) return fail(fmt::format("tau_m = {} must be >= 0", tau_m));
  for (double t : curve_tau_voxels)
    if (!(t > 0 && std::isfinite(t)))
      return fail(fmt::format("curve_tau_voxels holds {}; each must be > 0", t));
  std::string sub;
  if (!reproj.views.empty() && !reproj.Check(&sub)) return fail("reproj: " + sub);
  return true;
}

EvalReport Evaluate(const LabeledVolume& gt, const std::vector<InterfaceSample>& gt_samples,
                    const LabeledVolume& result, const EvalOptions& options) {
  EvalReport r;
  const GridSpec& gs = gt.spec();
  r.gt_voxel_size_m = gs.voxel_size_m;
  r.tau_m = options.tau_m > 0 ? options.tau_m : 2.0 * gs.voxel_size_m;
  // Volume: result labels at GT voxel centres (free outside the result grid).
  const std::vector<std::int32_t> gt_dense = gt.ToDenseLabels();
  const std::vector<std::int32_t> res_dense = result.ToDenseLabels();
  const GridSpec& rs = result.spec();
  std::vector<std::int32_t> res_on_gt(gt_dense.size(), 0);
  const bool same_grid = rs == gs;
  for (std::int64_t i = 0; i < gs.num_voxels(); ++i) {
    if (same_grid) {
      res_on_gt[static_cast<size_t>(i)] = res_dense[static_cast<size_t>(i)];
      continue;
    }
    const Eigen::Vector3i v = rs.WorldToVoxel(gs.VoxelCenter(gs.FromLinearIndex(i)));
    if (rs.Contains(v)) res_on_gt[static_cast<size_t>(i)] = res_dense[static_cast<size_t>(rs.LinearIndex(v))];
  }
  r.volume = ComputeVolumeMetrics(gt.labels(), gt_dense, result.labels(), res_on_gt);
  // Surfaces: result samples (labels renamed to GT ids; unmatched -> -1 + 1e6 marker).
  Eigen::AlignedBox3d region = gs.BoundsM();
  std::vector<InterfaceSample> res_samples =
      SamplesInRegion(ExtractInterfaceSamples(rs, res_dense), region);
  const std::vector<int> match = MatchLabelsByName(gt.labels(), result.labels());
  for (auto& s : res_samples) {
    // Unmatched labels get ids beyond the GT set so they never pair with GT.
    s.label_lo = match[s.label_lo] >= 0 ? match[s.label_lo] : gt.labels().size() + s.label_lo;
    s.label_hi = match[s.label_hi] >= 0 ? match[s.label_hi] : gt.labels().size() + s.label_hi;
  }
  std::vector<Eigen::Vector3d> rp, gp;
  for (const auto& s : res_samples) rp.push_back(s.position_m);
  for (const auto& s : gt_samples) gp.push_back(s.position_m);
  std::vector<double> taus;
  for (double t : options.curve_tau_voxels) taus.push_back(t * gs.voxel_size_m);
  taus.push_back(r.tau_m);
  std::sort(taus.begin(), taus.end());
  taus.erase(std::unique(taus.begin(), taus.end()), taus.end());
  r.surface = ComputeSurfaceMetrics(rp, gp, taus);
  for (size_t k = 0; k < r.surface.tau_m.size(); ++k)
    if (r.surface.tau_m[k] == r.tau_m) {
      r.precision = r.surface.precision[k];
      r.recall = r.surface.recall[k];
      r.f_score = r.surface.f_score[k];
    }
  r.hidden = HiddenRecallByPair(gt_samples, res_samples, r.tau_m);
  r.hidden_recall = r.hidden.semantic;
  for (const auto& s : gt_samples) r.num_hidden_samples += s.visible ? 0 : 1;
  return r;
}

namespace {

// "ground|building": the GT names of a hidden pair (a label index past the
// GT set, a result-only label, by its number).
std::string PairName(const VolumeMetrics& volume, const HiddenPairRecall& p) {
  auto name = [&](std::int32_t l) {
    return l < static_cast<std::int32_t>(volume.gt_names.size()) ? volume.gt_names[l] : std::to_string(l);
  };
  return name(p.label_lo) + "|" + name(p.label_hi);
}

}  // namespace

nlohmann::json EvalReport::ToJson() const {
  using json = nlohmann::json;
  json j;
  if (!has_gt) {
    j["reproj_miou"] = reproj ? json(reproj->miou) : json(nullptr);
    j["reproj"] = reproj ? reproj->ToJson() : json(nullptr);
    return j;
  }
  j["tau_m"] = tau_m;
  j["gt_voxel_size_m"] = gt_voxel_size_m;
  j["accuracy_m"] = surface.accuracy.median_m;
  j["accuracy_mean_m"] = surface.accuracy.mean_m;
  j["accuracy_p90_m"] = surface.accuracy.p90_m;
  j["completeness_m"] = surface.completeness.median_m;
  j["completeness_mean_m"] = surface.completeness.mean_m;
  j["completeness_p90_m"] = surface.completeness.p90_m;
  j["num_result_samples"] = surface.accuracy.count;
  j["num_gt_samples"] = surface.completeness.count;
  j["precision"] = precision;
  j["recall"] = recall;
  j["f_score"] = f_score;
  j["curves"] = {{"tau_m", surface.tau_m}, {"precision", surface.precision},
                 {"recall", surface.recall}, {"f_score", surface.f_score}};
  j["miou"] = volume.miou;
  j["free_iou"] = volume.free_iou ? json(*volume.free_iou) : json(nullptr);
  j["overall_accuracy"] = volume.overall_accuracy;
  json per = json::object();
  for (size_t g = 1; g < volume.gt_names.size(); ++g)
    per[volume.gt_names[g]] = volume.iou[g] ? json(*volume.iou[g]) : json(nullptr);
  j["per_class_iou"] = per;
  j["confusion"] = {{"gt_labels", volume.gt_names}, {"result_labels", volume.result_names},
                    {"counts", volume.confusion}};
  j["hidden_recall"] = hidden_recall ? json(*hidden_recall) : json(nullptr);
  j["num_hidden_samples"] = num_hidden_samples;
  j["hidden_recall_geometric"] = hidden.geometric ? json(*hidden.geometric) : json(nullptr);
  json pairs = json::object();
  for (const auto& p : hidden.per_pair)
    pairs[PairName(volume, p)] = {{"hidden", p.hidden}, {"recall", p.recall}};
  j["hidden_recall_per_pair"] = pairs;
  j["reproj_miou"] = reproj ? json(reproj->miou) : json(nullptr);
  j["reproj"] = reproj ? reproj->ToJson() : json(nullptr);
  return j;
}

namespace {

// The rows of the volume and surface metrics (everything but reproj).
template <typename Row, typename Opt>
void FormatVolumeRows(const EvalReport& r, Row& row, Opt& opt) {
  row("tau_m", fmt::format("{:.4f}", r.tau_m));
  row("accuracy_m", fmt::format("median {:.4f}  mean {:.4f}  p90 {:.4f}", r.surface.accuracy.median_m,
                                r.surface.accuracy.mean_m, r.surface.accuracy.p90_m));
  row("completeness_m", fmt::format("median {:.4f}  mean {:.4f}  p90 {:.4f}",
                                    r.surface.completeness.median_m, r.surface.completeness.mean_m,
                                    r.surface.completeness.p90_m));
  row("precision", fmt::format("{:.4f}", r.precision));
  row("recall", fmt::format("{:.4f}", r.recall));
  row("f_score", fmt::format("{:.4f}", r.f_score));
  row("miou", fmt::format("{:.4f}", r.volume.miou));
  for (size_t g = 1; g < r.volume.gt_names.size(); ++g) row("  iou " + r.volume.gt_names[g], opt(r.volume.iou[g]));
  row("free_iou", opt(r.volume.free_iou));
  row("hidden_recall", fmt::format("{} ({} hidden GT samples)", opt(r.hidden_recall), r.num_hidden_samples));
  for (const auto& p : r.hidden.per_pair)
    row("  " + PairName(r.volume, p), fmt::format("{:.4f} ({} samples)", p.recall, p.hidden));
  row("  geometric", opt(r.hidden.geometric));
}

}  // namespace

std::string FormatEvalTable(const EvalReport& r) {
  std::string s;
  auto row = [&s](const std::string& k, const std::string& v) { s += fmt::format("{:<22} {}\n", k, v); };
  auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{:.4f}", *v) : std::string("n/a"); };
  if (r.has_gt) FormatVolumeRows(r, row, opt);
  if (r.reproj) {
    row("reproj_miou", fmt::format("{:.4f} ({} views, {} pixels, pixel accuracy {:.4f})", r.reproj->miou,
                                   r.reproj->num_views, r.reproj->num_pixels, r.reproj->pixel_accuracy));
    for (size_t c = 0; c < r.reproj->class_names.size(); ++c)
      row("  iou " + r.reproj->class_names[c], opt(r.reproj->iou[c]));
  }
  return s;
}

EvalReport RunEval(const EvalOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("eval options: " + why);
  if (options.gt.empty()) {
    EvalReport report;
    report.has_gt = false;
    report.reproj = EvaluateReprojection(LoadVolume(options.result), options.reproj);
    if (!options.json_out.empty()) WriteTextFileAtomically(options.json_out, report.ToJson().dump(2) + "\n");
    return report;
  }
  const bool folder = fs::is_directory(options.gt);
  const fs::path gt_volume_path = folder ? options.gt / "gt_labels.vdb" : options.gt;
  const LabeledVolume gt = LoadVolume(gt_volume_path);
  std::vector<InterfaceSample> gt_samples;
  if (folder && fs::exists(options.gt / "gt_samples.ply")) {
    gt_samples = ReadSamplesPly(options.gt / "gt_samples.ply");
  } else {
    gt_samples = ExtractInterfaceSamples(gt.spec(), gt.ToDenseLabels());
    for (auto& s : gt_samples) s.visible = 1;  // unknown: no hidden_recall
  }
  for (const auto& s : gt_samples)
    if (s.label_lo >= gt.labels().size() || s.label_hi >= gt.labels().size())
      throw FormatError(options.gt / "gt_samples.ply",
                        fmt::format("sample labels {} / {} outside the GT label set (size {})",
                                    s.label_lo, s.label_hi, gt.labels().size()));
  const LabeledVolume result = LoadVolume(options.result);
  EvalReport report = Evaluate(gt, gt_samples, result, options);
  if (!options.reproj.views.empty()) report.reproj = EvaluateReprojection(result, options.reproj);
  if (!options.json_out.empty()) WriteTextFileAtomically(options.json_out, report.ToJson().dump(2) + "\n");
  return report;
}

}  // namespace semrec
