// TrainObjectPrior: align the meshes (and their deformed copies), splat the
// area of every triangle into voxel × direction bins, smooth across
// directions and voxels, and turn the histogram into d_n = −log P(n).
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "priors/object_prior.h"

namespace semrec {
namespace {

struct Instance {
  std::vector<Eigen::Vector3d> vertices;  // reference frame
  const std::vector<Eigen::Vector3i>* triangles;
  bool flip;  // reverse the winding so that normals point out
};

void CheckMesh(const ObjectTrainingMesh& m) {
  if (m.mesh.triangles.empty())
    throw ValueError(fmt::format("training mesh '{}' holds no triangles", m.name));
  for (size_t v = 0; v < m.mesh.vertices.size(); ++v)
    if (!m.mesh.vertices[v].allFinite())
      throw ValueError(fmt::format("training mesh '{}': vertex {} is not finite", m.name, v));
  std::string why;
  if (!m.mesh.Check(&why)) throw ValueError(fmt::format("training mesh '{}': {}", m.name, why));
  if (!(m.mesh.Area() > 0)) throw ValueError(fmt::format("training mesh '{}' has zero area", m.name));
}

// Uniform in [0, 1) from the top 53 bits (portable, unlike std distributions).
double Uniform(std::uint64_t& state) {
  state = state * 6364136223846793005ULL + 1442695040888963407ULL;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

double SignedVolume6(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& t) {
  double s = 0;
  for (const auto& f : t) s += v[f[0]].dot(v[f[1]].cross(v[f[2]]));
  return s;
}

// Gaussian weights exp(−k²/2σ²), k = −r..r, normalised; {1} for σ = 0.
std::vector<double> Kernel1d(double sigma) {
  if (sigma <= 0) return {1.0};
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> w(static_cast<size_t>(2 * r + 1));
  double sum = 0;
  for (int k = -r; k <= r; ++k) sum += w[static_cast<size_t>(k + r)] = std::exp(-k * k / (2 * sigma * sigma));
  for (double& x : w) x /= sum;
  return w;
}

// Separable smoothing of the dense [voxel][direction] array along one axis.
void SmoothAxis(std::vector<float>& h, const GridSpec& g, int nd, int axis,
                const std::vector<double>& w) {
  const int r = static_cast<int>(w.size() / 2);
  if (r == 0) return;
  std::vector<float> out(h.size(), 0.0f);
  const std::int64_t stride = axis == 0 ? 1 : axis == 1 ? g.dims.x() : std::int64_t{g.dims.x()} * g.dims.y();
  for (std::int64_t v = 0; v < g.num_voxels(); ++v) {
    const Eigen::Vector3i ijk = g.FromLinearIndex(v);
    for (int k = -r; k <= r; ++k) {
      const int c = ijk[axis] + k;
      if (c < 0 || c >= g.dims[axis]) continue;
      const float* src = h.data() + (v + k * stride) * nd;
      float* dst = out.data() + v * nd;
      const float wk = static_cast<float>(w[static_cast<size_t>(k + r)]);
      for (int n = 0; n < nd; ++n) dst[n] += wk * src[n];
    }
  }
  h.swap(out);
}

nlohmann::json MatrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

nlohmann::json OptionsJson(const ObjectPriorOptions& o) {
  return {{"object_label", o.object_label},
          {"directions_level", o.directions_level},
          {"voxel_size_m", o.voxel_size_m},
          {"reference_extent_m", o.reference_extent_m},
          {"mesh_up_axis", o.mesh_up_axis},
          {"margin_voxels", o.margin_voxels},
          {"direction_smoothing_deg", o.direction_smoothing_deg},
          {"spatial_smoothing_voxels", o.spatial_smoothing_voxels},
          {"probability_floor", o.probability_floor},
          {"cost_scale", o.cost_scale},
          {"deformed_instances", o.deformed_instances},
          {"deform_max_stretch", o.deform_max_stretch},
          {"deform_seed", o.deform_seed}};
}

}  // namespace

ObjectPrior TrainObjectPrior(const std::vector<ObjectTrainingMesh>& meshes,
                             const ObjectPriorOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (meshes.empty()) throw ValueError("object prior: no training meshes");
  if (!options.alignments.empty() && options.alignments.size() != meshes.size())
    throw ValueError(fmt::format("object prior: {} alignments for {} meshes; give one per mesh",
                                 options.alignments.size(), meshes.size()));
  ObjectPrior prior;
  prior.directions = DirectionSet::Icosahedron(options.directions_level);
  prior.object_label = options.object_label;
  const int nd = prior.directions.size();

  // Aligned instances (each mesh, then its deformed copies).
  nlohmann::json align = {{"mode", options.alignments.empty() ? "normalize" : "given"},
                          {"reference_up_axis", 2},
                          {"meshes", nlohmann::json::array()}};
  std::vector<Instance> instances;
  std::uint64_t rng = options.deform_seed;
  for (size_t m = 0; m < meshes.size(); ++m) {
    CheckMesh(meshes[m]);
    const Eigen::Matrix4d a = options.alignments.empty()
                                  ? NormalizingAlignment(meshes[m].mesh, meshes[m].name, options)
                                  : options.alignments[m];
    nlohmann::json entry = {{"name", meshes[m].name}, {"reference_from_mesh", MatrixJson(a)},
                            {"stretches", nlohmann::json::array()}};
    Instance base{{}, &meshes[m].mesh.triangles, false};
    for (const auto& v : meshes[m].mesh.vertices)
      base.vertices.push_back(a.topLeftCorner<3, 3>() * v + a.topRightCorner<3, 1>());
    // Outward normals: positive enclosed volume (as engine/synth/mesh_import.cc).
    base.flip = SignedVolume6(base.vertices, meshes[m].mesh.triangles) < 0;
    instances.push_back(base);
    for (int k = 0; k < options.deformed_instances; ++k) {
      Eigen::Vector3d s;
      for (int c = 0; c < 3; ++c)
        s[c] = 1 + options.deform_max_stretch * (2 * Uniform(rng) - 1);
      Instance d = base;
      for (auto& v : d.vertices) v = v.cwiseProduct(s);
      instances.push_back(std::move(d));
      entry["stretches"].push_back({s.x(), s.y(), s.z()});
    }
    align["meshes"].push_back(std::move(entry));
  }

  // Reference volume: the union of the boxes plus a margin that holds the kernel.
  Eigen::AlignedBox3d box;
  for (const auto& in : instances)
    for (const auto& v : in.vertices) box.extend(v);
  const double vs = options.voxel_size_m;
  const std::vector<double> kernel = Kernel1d(options.spatial_smoothing_voxels);
  const int margin = std::max(options.margin_voxels, static_cast<int>(kernel.size() / 2) + 1);
  GridSpec& g = prior.grid;
  g.voxel_size_m = vs;
  g.up_axis = 2;
  g.origin_m = box.min() - Eigen::Vector3d::Constant(margin * vs);
  for (int c = 0; c < 3; ++c)
    g.dims[c] = static_cast<int>(std::ceil(box.sizes()[c] / vs)) + 1 + 2 * margin;
  if (!g.Check(&why)) throw ValueError("object prior grid: " + why);
  if (g.num_voxels() * nd > 400'000'000LL)
    throw ValueError(fmt::format("object prior: {} voxels x {} directions is too large; raise "
                                 "voxel_size_m or lower directions_level", g.num_voxels(), nd));

  // Area per instance into [voxel][nearest direction]; each triangle is cut
  // into m² congruent pieces (edge <= voxel/3) that go to their centroid's voxel.
  std::vector<float> h(static_cast<size_t>(g.num_voxels() * nd), 0.0f);
  const double per_instance = 1.0 / static_cast<double>(instances.size());
  for (const auto& in : instances) {
    for (const auto& t : *in.triangles) {
      const Eigen::Vector3d& p0 = in.vertices[t[0]];
      Eigen::Vector3d e1 = in.vertices[t[1]] - p0, e2 = in.vertices[t[2]] - p0;
      if (in.flip) std::swap(e1, e2);
      const Eigen::Vector3d cr = e1.cross(e2);
      const double area = 0.5 * cr.norm();
      if (!(area > 0)) continue;  // degenerate faces carry no normal
      const int bin = prior.directions.Nearest(cr / (2 * area));
      const double edge = std::max({e1.norm(), e2.norm(), (e2 - e1).norm()});
      const int pieces = std::max(1, static_cast<int>(std::ceil(edge / (vs / 3))));
      const float share = static_cast<float>(area * per_instance / (pieces * pieces));
      for (int i = 0; i < pieces; ++i)
        for (int j = 0; i + j < pieces; ++j)
          for (int down = 0; down < (i + j + 1 < pieces ? 2 : 1); ++down) {
            const double o = down ? 2.0 / 3.0 : 1.0 / 3.0;
            const Eigen::Vector3d p = p0 + ((i + o) / pieces) * e1 + ((j + o) / pieces) * e2;
            const Eigen::Vector3i ijk = g.WorldToVoxel(p);
            if (!g.Contains(ijk)) continue;
            h[static_cast<size_t>(g.LinearIndex(ijk) * nd + bin)] += share;
          }
    }
  }

  // Direction smoothing: each bin spread over directions within 3σ, weights
  // exp(−θ²/2σ²) normalised per source bin (mass preserving).
  if (options.direction_smoothing_deg > 0) {
    const double sigma = options.direction_smoothing_deg * M_PI / 180.0;
    std::vector<std::vector<std::pair<int, float>>> spread(static_cast<size_t>(nd));
    for (int a = 0; a < nd; ++a) {
      double sum = 0;
      for (int b = 0; b < nd; ++b) {
        const double th = std::acos(std::clamp(prior.directions[a].dot(prior.directions[b]), -1.0, 1.0));
        if (th > 3 * sigma) continue;
        const double w = std::exp(-th * th / (2 * sigma * sigma));
        spread[static_cast<size_t>(a)].emplace_back(b, static_cast<float>(w));
        sum += w;
      }
      for (auto& [b, w] : spread[static_cast<size_t>(a)]) w = static_cast<float>(w / sum);
    }
    std::vector<float> tmp(static_cast<size_t>(nd));
    for (std::int64_t v = 0; v < g.num_voxels(); ++v) {
      float* row = h.data() + v * nd;
      if (std::all_of(row, row + nd, [](float x) { return x == 0.0f; })) continue;
      std::fill(tmp.begin(), tmp.end(), 0.0f);
      for (int a = 0; a < nd; ++a)
        if (row[a] != 0.0f)
          for (const auto& [b, w] : spread[static_cast<size_t>(a)]) tmp[static_cast<size_t>(b)] += w * row[a];
      std::copy(tmp.begin(), tmp.end(), row);
    }
  }
  for (int axis = 0; axis < 3; ++axis) SmoothAxis(h, g, nd, axis, kernel);

  // P_v(n) = min(1, area with normal n per instance / voxel face area);
  // d_n = cost_scale · −log max(P, ε). Voxels with every P below ε are default.
  const double eps = options.probability_floor;
  prior.probability_floor = static_cast<float>(eps);
  prior.default_distance = static_cast<float>(-options.cost_scale * std::log(eps));
  const double face = vs * vs;
  prior.slot.assign(static_cast<size_t>(g.num_voxels()), -1);
  std::int32_t next = 0;
  for (std::int64_t v = 0; v < g.num_voxels(); ++v) {
    const float* row = h.data() + v * nd;
    if (*std::max_element(row, row + nd) / face <= eps) continue;
    prior.slot[static_cast<size_t>(v)] = next++;
    for (int n = 0; n < nd; ++n) {
      const double p = std::clamp(row[n] / face, eps, 1.0);
      prior.distances.push_back(static_cast<float>(-options.cost_scale * std::log(p)));
    }
  }
  align["instances"] = instances.size();
  align["box_min"] = {box.min().x(), box.min().y(), box.min().z()};  // aligned instances
  align["box_max"] = {box.max().x(), box.max().y(), box.max().z()};
  prior.alignment_json = align.dump();
  prior.training_json = OptionsJson(options).dump();
  SEMREC_LOG_INFO("object prior '{}': {} instances, grid {}x{}x{}, {} directions, {} trained voxels",
                  prior.object_label, instances.size(), g.dims.x(), g.dims.y(), g.dims.z(), nd,
                  next);
  return prior;
}

}  // namespace semrec
