#include "engine/dataset/describe.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <tuple>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace semrec {
namespace {

bool Exists(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_regular_file(p, ec);
}

std::string BoxText(const std::optional<Eigen::AlignedBox3d>& b) {
  if (!b) return "none";
  return fmt::format("[{:.6g}, {:.6g}, {:.6g}] .. [{:.6g}, {:.6g}, {:.6g}]", b->min().x(), b->min().y(),
                     b->min().z(), b->max().x(), b->max().y(), b->max().z());
}

json BoxJson(const std::optional<Eigen::AlignedBox3d>& b) {
  if (!b) return nullptr;
  return {{"min", {b->min().x(), b->min().y(), b->min().z()}},
          {"max", {b->max().x(), b->max().y(), b->max().z()}}};
}

}  // namespace

std::optional<Eigen::AlignedBox3d> QuantileBox(const std::vector<Eigen::Vector3d>& points, double lo,
                                               double hi) {
  if (points.empty()) return std::nullopt;
  Eigen::Vector3d mn, mx;
  std::vector<double> c(points.size());
  const size_t n = points.size();
  const auto i_lo = static_cast<size_t>(std::clamp(lo, 0.0, 1.0) * static_cast<double>(n - 1));
  const auto i_hi = static_cast<size_t>(std::clamp(hi, 0.0, 1.0) * static_cast<double>(n - 1));
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t i = 0; i < n; ++i) c[i] = points[i][axis];
    std::sort(c.begin(), c.end());
    mn[axis] = c[i_lo];
    mx[axis] = c[i_hi];
  }
  return Eigen::AlignedBox3d(mn, mx);
}

DatasetSummary DescribeDataset(const Dataset& d) {
  DatasetSummary s;
  s.source = d.source.string();
  s.source_format = d.source_format;
  s.num_views = d.views.size();
  s.num_cameras = d.cameras.size();
  std::map<std::tuple<int, int, int>, CameraGroup> groups;
  for (const auto& [id, cam] : d.cameras) {
    CameraGroup& g = groups[{CameraModelId(cam.model), cam.width, cam.height}];
    g.model = cam.model;
    g.width = cam.width;
    g.height = cam.height;
    ++g.num_cameras;
  }
  std::vector<Eigen::Vector3d> centres;
  for (const View& v : d.views) {
    auto it = d.cameras.find(v.camera_id);
    if (it != d.cameras.end()) ++groups[{CameraModelId(it->second.model), it->second.width, it->second.height}].num_views;
    s.num_images += Exists(v.image_path);
    s.num_depth_maps += Exists(v.depth_path);
    s.num_confidence_maps += Exists(v.confidence_path);
    s.num_score_maps += Exists(v.scores_path);
    s.num_label_maps += Exists(v.labels_path);
    centres.push_back(v.cam_from_world.Center());
  }
  for (const auto& [key, g] : groups) s.camera_groups.push_back(g);
  s.num_points = d.points.size();
  std::vector<Eigen::Vector3d> xyz;
  xyz.reserve(d.points.size());
  for (const SparsePoint& p : d.points) xyz.push_back(p.xyz);
  s.points_box = QuantileBox(xyz, 0.0, 1.0);
  s.points_box_robust = QuantileBox(xyz, 0.01, 0.99);
  s.camera_centres_box = QuantileBox(centres, 0.0, 1.0);
  for (const Label& l : d.labels.labels()) s.label_names.push_back(l.name);
  if (!d.roi.isEmpty()) s.roi = d.roi;
  s.up = d.up;
  s.scale_m_per_unit = d.scale_m_per_unit;
  s.scale_known = d.scale_known;
  return s;
}

std::string DatasetSummary::ToText() const {
  std::string out;
  out += fmt::format("dataset: {} ({})\n", source, source_format);
  out += fmt::format("views: {}\n", num_views);
  out += fmt::format("cameras: {}\n", num_cameras);
  for (const CameraGroup& g : camera_groups)
    out += fmt::format("  {} camera(s) {} {}x{}, used by {} view(s)\n", g.num_cameras, CameraModelName(g.model),
                       g.width, g.height, g.num_views);
  out += fmt::format("images found: {} of {}\n", num_images, num_views);
  out += fmt::format("maps: depth {}, confidence {}, scores {}, labels {}\n", num_depth_maps,
                     num_confidence_maps, num_score_maps, num_label_maps);
  out += fmt::format("sparse points: {}\n", num_points);
  out += fmt::format("  box: {}\n", BoxText(points_box));
  out += fmt::format("  box 1-99%: {}\n", BoxText(points_box_robust));
  out += fmt::format("camera centres box: {}\n", BoxText(camera_centres_box));
  out += fmt::format("region of interest: {}\n", BoxText(roi));
  out += up ? fmt::format("up: [{:.6g}, {:.6g}, {:.6g}]\n", up->x(), up->y(), up->z()) : "up: unknown\n";
  out += scale_known ? fmt::format("scale: {:.6g} m per unit\n", scale_m_per_unit) : "scale: unknown\n";
  out += "labels:";
  for (const std::string& n : label_names) out += " " + n;
  out += "\n";
  return out;
}

json DatasetSummary::ToJson() const {
  json j;
  j["source"] = source;
  j["source_format"] = source_format;
  j["num_views"] = num_views;
  j["num_cameras"] = num_cameras;
  j["camera_groups"] = json::array();
  for (const CameraGroup& g : camera_groups)
    j["camera_groups"].push_back({{"model", std::string(CameraModelName(g.model))},
                                  {"width", g.width},
                                  {"height", g.height},
                                  {"num_cameras", g.num_cameras},
                                  {"num_views", g.num_views}});
  j["num_images"] = num_images;
  j["maps"] = {{"depth", num_depth_maps},
               {"confidence", num_confidence_maps},
               {"scores", num_score_maps},
               {"labels", num_label_maps}};
  j["num_points"] = num_points;
  j["points_box"] = BoxJson(points_box);
  j["points_box_robust"] = BoxJson(points_box_robust);
  j["camera_centres_box"] = BoxJson(camera_centres_box);
  j["roi"] = BoxJson(roi);
  j["up"] = up ? json{up->x(), up->y(), up->z()} : json(nullptr);
  j["scale_m_per_unit"] = scale_m_per_unit;
  j["scale_known"] = scale_known;
  j["labels"] = label_names;
  return j;
}

}  // namespace semrec
