#include "priors/train_prior_run.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/mesh/obj_io.h"
#include "engine/mesh/ply_io.h"
#include "engine/synth/cityjson.h"

namespace semrec {

bool TrainPriorRunOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (cityjson.empty() && meshes.empty())
    return fail("train-prior: give at least one --cityjson or --mesh input (or --object-meshes for an object prior)");
  if (out.empty()) return fail("train-prior: out (the prior file) is empty");
  std::string inner;
  if (!cityjson_options.Check(&inner)) return fail("cityjson options: " + inner);
  if (!train.Check(&inner)) return fail("train options: " + inner);
  if (cityjson_options.up_axis != train.up_axis)
    return fail(fmt::format("up axes disagree: cityjson {} vs train {}", cityjson_options.up_axis,
                            train.up_axis));
  return true;
}

TrainedPrior RunTrainPrior(const TrainPriorRunOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  TrainingSamples samples(options.labels.empty() ? LabelSet::DefaultUrban()
                                                 : LabelSet::Load(options.labels));
  for (const auto& path : options.cityjson) {
    const CityJsonModel model = ReadCityJson(path);
    try {
      const CityJsonSampleStats s = AddCityJsonSamples(model, options.cityjson_options, &samples);
      SEMREC_LOG_INFO("{}: {} roof, {} wall, {} ground ({} untyped building) triangles, {} terrain, "
                      "{} vegetation{}", path.string(), s.roof, s.wall, s.ground, s.untyped_building,
                      s.terrain, s.vegetation,
                      s.terrain_inferred ? "; terrain inferred from the footprints" : "");
    } catch (const ValueError& e) {
      throw ValueError(fmt::format("{}: {}", path.string(), e.what()));
    }
  }
  for (const auto& path : options.meshes) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    TriMesh mesh;
    if (ext == ".ply")
      mesh = ReadPly(path);
    else if (ext == ".obj")
      mesh = ReadObj(path, samples.labels());
    else
      throw ValueError(fmt::format("{}: training meshes must be .ply or .obj", path.string()));
    AddMeshSamples(mesh, path, &samples);
  }
  TrainedPrior trained = TrainPrior(samples, options.train);
  WriteTrainedPriorFile(options.out, trained);
  return trained;
}

std::string FormatTrainingSummary(const TrainedPrior& t) {
  std::string s = fmt::format("{:<22} {:<38} {:>7} {:>7} {:>8} {:>10} {:>7}\n", "transition",
                              "family (axis z)", "kappa", "h", "P", "area m2", "Z err");
  std::vector<std::string> without;
  for (const TransitionFit& f : t.transitions) {
    const std::string name = t.labels[f.from].name + "-" + t.labels[f.to].name;
    if (!f.from_data) without.push_back(name);
    const std::string fam = fmt::format("{}{}", PsiFamilyName(f.psi.family),
                                        f.psi.HasKappa() ? fmt::format(" ({:+.0f})",
                                                                       f.psi.axis[t.options.up_axis])
                                                         : "");
    s += fmt::format("{:<22} {:<38} {:>7.3f} {:>7.3f} {:>8.4f} {:>10.1f} {:>6.2f}%\n", name,
                     f.from_data ? fam : "isotropic (no data)", f.psi.kappa, f.psi.h,
                     f.probability, f.area_m2, 100 * f.z_rel_error);
  }
  if (!without.empty()) s += fmt::format("no training data (isotropic): {}\n", fmt::join(without, ", "));
  return s;
}

}  // namespace semrec
