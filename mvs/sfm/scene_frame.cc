#include "mvs/sfm/scene_frame.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"
#include "engine/core/log.h"

namespace semrec {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const double pos = std::clamp(p / 100.0, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::floor(pos));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  const double lo = values[k];
  if (k + 1 >= values.size()) return lo;
  const double hi = *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(k) + 1, values.end());
  return lo + (pos - static_cast<double>(k)) * (hi - lo);
}

std::vector<double> Axis(const std::vector<Eigen::Vector3d>& pts, int axis) {
  std::vector<double> v;
  v.reserve(pts.size());
  for (const auto& p : pts) v.push_back(p[axis]);
  return v;
}

// Least-squares plane through points: (unit normal, d) with n·x + d = 0.
Eigen::Vector4d FitPlane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  Eigen::Vector4d plane;
  plane << n, -n.dot(mean);
  return plane;
}

struct GroundFit {
  Eigen::Vector4d plane;
  double support = 0.0;
};

// The plane with most inliers among those near-perpendicular to `camera_up`
// with the cameras above it; nullopt when none holds enough points.
std::optional<GroundFit> FindGround(const std::vector<Eigen::Vector3d>& pts,
                                    const std::vector<Eigen::Vector3d>& centres, const Eigen::Vector3d& camera_up,
                                    const SceneFrameOptions& o) {
  if (pts.size() < 10) return std::nullopt;
  double extent2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double r = Percentile(Axis(pts, a), 95.0) - Percentile(Axis(pts, a), 5.0);
    extent2 += r * r;
  }
  const double threshold = o.ground_inlier_share * std::sqrt(extent2);
  if (!(threshold > 0)) return std::nullopt;
  const double cos_tilt = std::cos(o.ground_max_tilt_deg * kPi / 180.0);
  std::mt19937_64 rng(20261213);
  auto count = [&](const Eigen::Vector4d& pl) {
    std::size_t n = 0;
    for (const auto& p : pts)
      if (std::abs(pl.head<3>().dot(p) + pl[3]) < threshold) ++n;
    return n;
  };
  std::size_t best_count = 0;
  Eigen::Vector4d best = Eigen::Vector4d::Zero();
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const Eigen::Vector3d& a = pts[rng() % pts.size()];
    const Eigen::Vector3d& b = pts[rng() % pts.size()];
    const Eigen::Vector3d& c = pts[rng() % pts.size()];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    n.normalize();
    if (n.dot(camera_up) < 0) n = -n;
    if (n.dot(camera_up) < cos_tilt) continue;
    Eigen::Vector4d pl;
    pl << n, -n.dot(a);
    const std::size_t c_in = count(pl);
    if (c_in > best_count) best_count = c_in, best = pl;
  }
  if (best_count < 3) return std::nullopt;
  // Least-squares refits with a shrinking band: points just off the ground
  // (kerbs, clutter) that the wide RANSAC band admits no longer tilt the plane.
  Eigen::Vector4d plane = best;
  for (double band : {1.0, 0.5, 0.25}) {
    std::vector<Eigen::Vector3d> inliers;
    for (const auto& p : pts)
      if (std::abs(plane.head<3>().dot(p) + plane[3]) < band * threshold) inliers.push_back(p);
    if (inliers.size() < 3) break;
    plane = FitPlane(inliers);
    if (plane.head<3>().dot(camera_up) < 0) plane = -plane;
  }
  if (plane.head<3>().dot(camera_up) < 0) plane = -plane;
  if (plane.head<3>().dot(camera_up) < cos_tilt) return std::nullopt;
  std::vector<double> heights;
  for (const auto& c : centres) heights.push_back(plane.head<3>().dot(c) + plane[3]);
  if (Percentile(heights, 50.0) <= 0) return std::nullopt;  // cameras below it: a ceiling, not ground
  const double support = static_cast<double>(count(plane)) / static_cast<double>(pts.size());
  if (support < o.min_ground_support) return std::nullopt;
  return GroundFit{plane, support};
}

}  // namespace

bool SceneFrameOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (up && !(up->allFinite() && up->norm() > 1e-12))
    return fail(fmt::format("scene.up = ({}, {}, {}) must be a finite non-zero vector", up->x(), up->y(), up->z()));
  if (!(ground_max_tilt_deg > 0 && ground_max_tilt_deg < 90))
    return fail(fmt::format("scene.ground_max_tilt_deg = {} must be in (0, 90)", ground_max_tilt_deg));
  if (!(ground_inlier_share > 0))
    return fail(fmt::format("scene.ground_inlier_share = {} must be > 0", ground_inlier_share));
  if (!(min_ground_support > 0 && min_ground_support <= 1))
    return fail(fmt::format("scene.min_ground_support = {} must be in (0, 1]", min_ground_support));
  if (ransac_iterations < 1) return fail(fmt::format("scene.ransac_iterations = {} must be >= 1", ransac_iterations));
  if (roi_min_views < 0) return fail(fmt::format("scene.roi_min_views = {} must be >= 0", roi_min_views));
  if (!(roi_max_reach > 0 && std::isfinite(roi_max_reach)))
    return fail(fmt::format("scene.roi_max_reach = {} must be > 0", roi_max_reach));
  if (!(roi_percentile >= 0 && roi_percentile < 50))
    return fail(fmt::format("scene.roi_percentile = {} must be in [0, 50)", roi_percentile));
  if (!(roi_margin >= 0)) return fail(fmt::format("scene.roi_margin = {} must be >= 0", roi_margin));
  if (!(scale_m_per_unit >= 0 && std::isfinite(scale_m_per_unit)))
    return fail(fmt::format("scene.scale_m_per_unit = {} must be >= 0 (0 = unknown)", scale_m_per_unit));
  if (!(camera_height_m >= 0 && std::isfinite(camera_height_m)))
    return fail(fmt::format("scene.camera_height_m = {} must be >= 0 (0 = unused)", camera_height_m));
  return true;
}

nlohmann::json SceneFrame::ToJson() const {
  auto v3 = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json j;
  j["up_input"] = v3(up_input);
  j["camera_up_input"] = v3(camera_up_input);
  j["up_method"] = up_method;
  j["ground_input"] = ground_input ? nlohmann::json{(*ground_input)[0], (*ground_input)[1], (*ground_input)[2],
                                                    (*ground_input)[3]}
                                   : nlohmann::json(nullptr);
  j["ground_support"] = ground_support;
  const Eigen::Quaterniond& q = aligned_from_input.rotation;
  j["aligned_from_input"] = {{"qvec", {q.w(), q.x(), q.y(), q.z()}}, {"tvec", v3(aligned_from_input.translation)}};
  j["roi"] = roi.isEmpty() ? nlohmann::json(nullptr)
                           : nlohmann::json{{"min", v3(roi.min())}, {"max", v3(roi.max())}};
  j["scale_m_per_unit"] = scale_m_per_unit;
  j["scale_known"] = scale_known;
  return j;
}

namespace {

// The box [lo, hi] grown by the margin, and down to z = −margin when the
// ground is at the origin.
Eigen::AlignedBox3d Grow(Eigen::Vector3d lo, Eigen::Vector3d hi, const SceneFrameOptions& o, bool ground_at_origin) {
  const Eigen::Vector3d margin = o.roi_margin * (hi - lo);
  lo -= margin;
  hi += margin;
  if (ground_at_origin) lo.z() = std::min(lo.z(), -margin.z());
  return Eigen::AlignedBox3d(lo, hi);
}

}  // namespace

Eigen::AlignedBox3d RegionOfInterest(const std::vector<Eigen::Vector3d>& aligned, const SceneFrameOptions& o,
                                     bool ground_at_origin) {
  if (!o.roi.isEmpty()) return o.roi;
  if (aligned.empty()) return Eigen::AlignedBox3d();
  Eigen::Vector3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = Percentile(Axis(aligned, a), o.roi_percentile);
    hi[a] = Percentile(Axis(aligned, a), 100.0 - o.roi_percentile);
  }
  return Grow(lo, hi, o, ground_at_origin);
}

Eigen::AlignedBox3d RegionOfInterest(const Dataset& dataset, const Rigid3d& aligned_from_input,
                                     const SceneFrameOptions& o, bool ground_at_origin) {
  if (!o.roi.isEmpty()) return o.roi;
  std::vector<Eigen::Vector3d> all;
  for (const SparsePoint& p : dataset.points)
    if (p.xyz.allFinite()) all.push_back(aligned_from_input * p.xyz);
  if (o.roi_min_views == 0 || all.empty()) return RegionOfInterest(all, o, ground_at_origin);
  // The cameras' box and the median distance from a camera to a point it sees.
  std::map<std::uint32_t, Eigen::Vector3d> centre;
  Eigen::AlignedBox3d cameras;
  for (const View& v : dataset.views) {
    centre[v.image_id] = v.cam_from_world.Center();
    cameras.extend(aligned_from_input * v.cam_from_world.Center());
  }
  std::vector<double> distances;
  for (const SparsePoint& p : dataset.points)
    for (const TrackElement& t : p.track)
      if (auto it = centre.find(t.image_id); it != centre.end() && p.xyz.allFinite())
        distances.push_back((p.xyz - it->second).norm());
  std::vector<Eigen::Vector3d> seen;
  if (!distances.empty()) {
    const double reach = o.roi_max_reach * Percentile(distances, 50.0);
    const Eigen::AlignedBox3d bound(cameras.min() - Eigen::Vector3d::Constant(reach),
                                    cameras.max() + Eigen::Vector3d::Constant(reach));
    std::vector<std::uint32_t> ids;
    for (const SparsePoint& p : dataset.points) {
      if (!p.xyz.allFinite() || static_cast<int>(p.track.size()) < o.roi_min_views) continue;
      // Views, not observations: distinct images that are views of the dataset.
      ids.clear();
      for (const TrackElement& e : p.track)
        if (centre.count(e.image_id)) ids.push_back(e.image_id);
      std::sort(ids.begin(), ids.end());
      if (std::unique(ids.begin(), ids.end()) - ids.begin() < o.roi_min_views) continue;
      const Eigen::Vector3d x = aligned_from_input * p.xyz;
      if (bound.contains(x)) seen.push_back(x);
    }
  }
  constexpr std::size_t kMinRegionPoints = 20;
  if (seen.size() < kMinRegionPoints) return RegionOfInterest(all, o, ground_at_origin);
  Eigen::AlignedBox3d extent;
  for (const Eigen::Vector3d& x : seen) extent.extend(x);
  Eigen::Vector3d lo = extent.min();
  // Below a ground plane nothing is seen: the points there are reflections
  // and mismatches, so the floor keeps the percentile rule (terrain that
  // falls away below the plane still counts when that many points show it).
  if (ground_at_origin) lo.z() = Percentile(Axis(seen, 2), o.roi_percentile);
  return Grow(lo, extent.max(), o, ground_at_origin);
}

SceneFrame EstimateSceneFrame(const Dataset& dataset, const SceneFrameOptions& o) {
  std::string why;
  if (!o.Check(&why)) throw ValueError(why);
  if (dataset.views.empty()) throw ValueError(fmt::format("dataset {} has no view", dataset.source.string()));
  SceneFrame f;
  std::vector<Eigen::Vector3d> centres;
  Eigen::Vector3d mean_up = Eigen::Vector3d::Zero();
  for (const View& v : dataset.views) {
    centres.push_back(v.cam_from_world.Center());
    mean_up += -(v.cam_from_world.rotation.inverse() * Eigen::Vector3d::UnitY());
  }
  f.camera_up_input = mean_up.norm() > 1e-9 ? mean_up.normalized() : Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(dataset.points.size());
  for (const SparsePoint& p : dataset.points)
    if (p.xyz.allFinite()) pts.push_back(p.xyz);

  if (o.up) {
    f.up_input = o.up->normalized();
    f.up_method = "given";
  } else if (auto ground = FindGround(pts, centres, f.camera_up_input, o)) {
    f.up_input = ground->plane.head<3>();
    f.ground_input = ground->plane;
    f.ground_support = ground->support;
    f.up_method = "ground-plane";
  } else {
    f.up_input = f.camera_up_input;
    f.up_method = "camera-axes";
  }
  SEMREC_LOG_INFO("up direction ({:.3f}, {:.3f}, {:.3f}) from {} ({:.1f} deg from the cameras' mean up{})",
                  f.up_input.x(), f.up_input.y(), f.up_input.z(), f.up_method,
                  std::acos(std::clamp(f.up_input.dot(f.camera_up_input), -1.0, 1.0)) * 180.0 / kPi,
                  f.ground_input ? fmt::format(", ground holds {:.0f}% of the points", 100 * f.ground_support) : "");

  if (o.align_up) {
    const Eigen::Quaterniond r = Eigen::Quaterniond::FromTwoVectors(f.up_input, Eigen::Vector3d::UnitZ());
    const std::vector<Eigen::Vector3d>& anchor_pts = pts.empty() ? centres : pts;
    std::vector<Eigen::Vector3d> rotated;
    for (const auto& p : anchor_pts) rotated.push_back(r * p);
    Eigen::Vector3d origin(Percentile(Axis(rotated, 0), 50), Percentile(Axis(rotated, 1), 50),
                           Percentile(Axis(rotated, 2), 50));
    if (f.ground_input) origin.z() = -(*f.ground_input)[3];  // n = up: rotated ground is z = -d
    f.aligned_from_input = Rigid3d(r, -origin);
  }
  f.roi = RegionOfInterest(dataset, f.aligned_from_input, o, f.ground_input && o.align_up);
  if (o.scale_m_per_unit > 0) {
    f.scale_m_per_unit = o.scale_m_per_unit;
    f.scale_known = true;
  } else if (o.camera_height_m > 0 && f.ground_input) {
    std::vector<double> heights;
    for (const auto& c : centres) heights.push_back(f.ground_input->head<3>().dot(c) + (*f.ground_input)[3]);
    f.scale_m_per_unit = o.camera_height_m / Percentile(heights, 50.0);
    f.scale_known = true;
  } else {
    f.scale_m_per_unit = dataset.scale_m_per_unit;
    f.scale_known = dataset.scale_known;
  }
  return f;
}

void ApplySceneFrame(const SceneFrame& frame, Dataset* dataset) {
  const Rigid3d input_from_aligned = frame.aligned_from_input.Inverse();
  for (View& v : dataset->views) v.cam_from_world = v.cam_from_world * input_from_aligned;
  for (SparsePoint& p : dataset->points) p.xyz = frame.aligned_from_input * p.xyz;
  dataset->up = frame.aligned_from_input.rotation * frame.up_input;
  dataset->roi = frame.roi;
  dataset->scale_m_per_unit = frame.scale_m_per_unit;
  dataset->scale_known = frame.scale_known;
}

namespace {

// Reads scene_frame.json's keys with messages that name the file and the key.
class FrameJson {
 public:
  explicit FrameJson(const std::filesystem::path& path) : path_(path) {
    const std::string text = ReadFileToString(path);
    CheckJsonDepth(text, path);
    j_ = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j_.is_discarded()) throw FormatError(path, "not valid JSON");
  }

  // j[key] (or j[key][sub]); nullptr when absent.
  const nlohmann::json* Find(const char* key, const char* sub = nullptr) const {
    if (!j_.is_object() || !j_.contains(key)) return nullptr;
    const nlohmann::json& v = j_[key];
    if (!sub) return &v;
    return v.is_object() && v.contains(sub) ? &v[sub] : nullptr;
  }
  static std::string Name(const char* key, const char* sub) {
    return sub ? fmt::format("{}.{}", key, sub) : std::string(key);
  }
  std::vector<double> Numbers(const char* key, const char* sub, size_t n) const {
    const nlohmann::json* v = Find(key, sub);
    if (!v || !v->is_array() || v->size() != n)
      throw FormatError(path_, fmt::format("{} must be an array of {} numbers", Name(key, sub), n));
    std::vector<double> out;
    for (const auto& x : *v) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw FormatError(path_, fmt::format("{} holds {}, not a finite number", Name(key, sub), x.dump()));
      out.push_back(x.get<double>());
    }
    return out;
  }
  Eigen::Vector3d Vec3(const char* key, const char* sub = nullptr) const {
    const std::vector<double> v = Numbers(key, sub, 3);
    return {v[0], v[1], v[2]};
  }
  bool IsNull(const char* key) const {
    const nlohmann::json* v = Find(key);
    if (!v) throw FormatError(path_, fmt::format("{} is missing", key));
    return v->is_null();
  }
  double Number(const char* key) const {
    const nlohmann::json* v = Find(key);
    if (!v || !v->is_number() || !std::isfinite(v->get<double>()))
      throw FormatError(path_, fmt::format("{} must be a finite number", key));
    return v->get<double>();
  }
  const nlohmann::json& Get(const char* key, bool (nlohmann::json::*is)() const noexcept,
                            const char* what) const {
    const nlohmann::json* v = Find(key);
    if (!v || !((*v).*is)()) throw FormatError(path_, fmt::format("{} must be {}", key, what));
    return *v;
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  nlohmann::json j_;
};

Rigid3d AlignedFromInput(const FrameJson& j) {
  const std::vector<double> q = j.Numbers("aligned_from_input", "qvec", 4);
  const std::vector<double> t = j.Numbers("aligned_from_input", "tvec", 3);
  Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
  const double norm = rotation.norm();
  if (std::abs(norm - 1.0) > 1e-6)
    throw FormatError(j.path(), fmt::format("aligned_from_input.qvec has norm {}, not 1", norm));
  rotation.normalize();
  return Rigid3d(rotation, Eigen::Vector3d(t[0], t[1], t[2]));
}

}  // namespace

Rigid3d ReadAlignedFromInput(const std::filesystem::path& path) { return AlignedFromInput(FrameJson(path)); }

SceneFrame ReadSceneFrame(const std::filesystem::path& path) {
  const FrameJson j(path);
  SceneFrame f;
  f.up_input = j.Vec3("up_input");
  f.camera_up_input = j.Vec3("camera_up_input");
  f.up_method = j.Get("up_method", &nlohmann::json::is_string, "a string").get<std::string>();
  if (!j.IsNull("ground_input")) {
    const std::vector<double> g = j.Numbers("ground_input", nullptr, 4);
    f.ground_input = Eigen::Vector4d(g[0], g[1], g[2], g[3]);
  }
  f.ground_support = j.Number("ground_support");
  f.aligned_from_input = AlignedFromInput(j);
  if (!j.IsNull("roi")) {
    const Eigen::Vector3d lo = j.Vec3("roi", "min"), hi = j.Vec3("roi", "max");
    if (!(lo.array() <= hi.array()).all())
      throw FormatError(path, fmt::format("roi.min ({}, {}, {}) is not below roi.max ({}, {}, {})", lo.x(), lo.y(),
                                          lo.z(), hi.x(), hi.y(), hi.z()));
    f.roi = Eigen::AlignedBox3d(lo, hi);
  }
  f.scale_m_per_unit = j.Number("scale_m_per_unit");
  if (!(f.scale_m_per_unit > 0))
    throw FormatError(path, fmt::format("scale_m_per_unit = {} must be > 0", f.scale_m_per_unit));
  // Files written before scale_known existed (21 Dec 2026): the rule
  // semrec datasets of that time follow too (a scale other than 1 is known).
  f.scale_known = j.Find("scale_known")
                      ? j.Get("scale_known", &nlohmann::json::is_boolean, "true or false").get<bool>()
                      : f.scale_m_per_unit != 1.0;
  return f;
}

void WriteSceneFrame(const SceneFrame& frame, const std::filesystem::path& path) {
  WriteTextFileAtomically(path, frame.ToJson().dump(2) + "\n");
}

}  // namespace semrec
