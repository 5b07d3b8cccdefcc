#include "engine/eval/reproj.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/load_dataset.h"
#include "engine/image/label_png_io.h"

namespace semrec {
namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// First non-zero label along origin + t * dir (t >= 0), in index coordinates
// where voxel i covers [i, i + 1) (grid traversal of Amanatides & Woo 1987).
int FirstLabel(std::span<const std::int32_t> dense, const GridSpec& spec,
               const Eigen::Vector3d& origin_idx, const Eigen::Vector3d& dir_idx) {
  double t0 = 0.0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (dir_idx[k] == 0.0) {
      if (origin_idx[k] < 0 || origin_idx[k] >= spec.dims[k]) return 0;
      continue;
    }
    const double ta = -origin_idx[k] / dir_idx[k];
    const double tb = (spec.dims[k] - origin_idx[k]) / dir_idx[k];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  if (!(t0 < t1)) return 0;
  const Eigen::Vector3d p = origin_idx + t0 * dir_idx;
  Eigen::Vector3i ijk;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int k = 0; k < 3; ++k) {
    ijk[k] = std::clamp(static_cast<int>(std::floor(p[k])), 0, spec.dims[k] - 1);
    if (dir_idx[k] > 0) {
      step[k] = 1;
      t_max[k] = (ijk[k] + 1 - origin_idx[k]) / dir_idx[k];
      t_delta[k] = 1.0 / dir_idx[k];
    } else if (dir_idx[k] < 0) {
      step[k] = -1;
      t_max[k] = (ijk[k] - origin_idx[k]) / dir_idx[k];
      t_delta[k] = -1.0 / dir_idx[k];
    } else {
      step[k] = 0;
      t_max[k] = kInf;
      t_delta[k] = kInf;
    }
  }
  while (true) {
    const int label = dense[static_cast<size_t>(spec.LinearIndex(ijk))];
    if (label != 0) return label;
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    if (t_max[axis] >= t1) return 0;
    ijk[axis] += step[axis];
    if (ijk[axis] < 0 || ijk[axis] >= spec.dims[axis]) return 0;
    t_max[axis] += t_delta[axis];
  }
}

// A view's PNG name relative to a folder of per-view pictures: its image name
// with the extension .png (sub-folders kept, so equal stems cannot collide).
fs::path ViewPngName(const View& v) { return fs::path(v.name).replace_extension(".png"); }

fs::path LabelImagePath(const ReprojOptions& o, const View& v) {
  const fs::path rel = ViewPngName(v);
  if (!o.labels_dir.empty()) return o.labels_dir / rel;
  if (!v.labels_path.empty()) return v.labels_path;
  const fs::path base = fs::is_directory(o.views) ? o.views : o.views.parent_path();
  for (const fs::path& dir : {base / "labels", base.parent_path() / "labels"})
    if (fs::exists(dir / rel)) return dir / rel;
  throw IoError(base / "labels" / rel,
                fmt::format("no label image for view '{}' (looked in {}/labels and {}/labels; "
                            "name the folder with --views-labels)",
                            v.name, base.string(), base.parent_path().string()));
}

}  // namespace

LabelImage RenderVolumeLabels(std::span<const std::int32_t> dense, const GridSpec& spec,
                              const Camera& camera, const Rigid3d& cam_from_world) {
  SEMREC_CHECK(static_cast<std::int64_t>(dense.size()) == spec.num_voxels(),
               "{} labels for a grid of {} voxels", dense.size(), spec.num_voxels());
  LabelImage out(camera.width, camera.height, 0);
  const Eigen::Matrix3d world_from_cam = cam_from_world.RotationMatrix().transpose();
  const Eigen::Vector3d origin_idx =
      spec.WorldToIndex(cam_from_world.Center()) + Eigen::Vector3d::Constant(0.5);
  tbb::parallel_for(tbb::blocked_range<int>(0, camera.height), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < camera.width; ++x) {
        const Eigen::Vector3d dir =
            world_from_cam * camera.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5));
        out.at(x, y) = static_cast<std::uint16_t>(
            FirstLabel(dense, spec, origin_idx, dir / spec.voxel_size_m));
      }
  });
  return out;
}

bool ReprojOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (views.empty()) return fail("views is empty: name the dataset to render into");
  if (view_stride < 1) return fail(fmt::format("view_stride = {} must be >= 1", view_stride));
  return true;
}

void FinishReprojReport(ReprojReport* r) {
  const size_t k = r->class_names.size();
  r->iou.assign(k, std::nullopt);
  std::int64_t total = 0, correct = 0;
  std::vector<std::int64_t> rendered(k, 0), shown(k, 0);
  for (size_t g = 0; g < k; ++g)
    for (size_t c = 0; c <= k; ++c) {
      const std::int64_t n = r->confusion[g][c];
      total += n;
      shown[g] += n;
      if (c < k) rendered[c] += n;
      if (c == g) correct += n;
    }
  double sum = 0;
  int classes = 0;
  for (size_t c = 0; c < k; ++c) {
    const std::int64_t uni = shown[c] + rendered[c] - r->confusion[c][c];
    if (uni == 0) continue;
    r->iou[c] = static_cast<double>(r->confusion[c][c]) / static_cast<double>(uni);
    sum += *r->iou[c];
    ++classes;
  }
  r->miou = classes ? sum / classes : 0.0;
  r->pixel_accuracy = total ? static_cast<double>(correct) / static_cast<double>(total) : 0.0;
  r->num_pixels = total;
}

nlohmann::json ReprojReport::ToJson() const {
  using json = nlohmann::json;
  json per = json::object();
  for (size_t c = 0; c < class_names.size(); ++c)
    per[class_names[c]] = iou[c] ? json(*iou[c]) : json(nullptr);
  std::vector<std::string> columns = class_names;
  columns.push_back("(other)");
  return {{"miou", miou},
          {"per_class_iou", per},
          {"pixel_accuracy", pixel_accuracy},
          {"num_views", num_views},
          {"num_pixels", num_pixels},
          {"num_ignored_pixels", num_ignored},
          {"confusion", {{"image_classes", class_names}, {"rendered_classes", columns},
                         {"counts", confusion}}}};
}

ReprojReport EvaluateReprojection(const LabeledVolume& result, const ReprojOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("reprojection options: " + why);
  Dataset dataset = LoadDataset(options.views);
  if (options.result_from_views) {
    // cam_from_result = cam_from_views * views_from_result.
    const Rigid3d views_from_result = options.result_from_views->Inverse();
    for (View& v : dataset.views) v.cam_from_world = v.cam_from_world * views_from_result;
  }
  if (dataset.views.empty())
    throw ValueError(fmt::format("dataset '{}' has no views to render into", options.views.string()));
  const LabelSet map = options.label_map.empty() ? dataset.labels : LabelSet::Load(options.label_map);
  const std::string map_source =
      options.label_map.empty() ? (options.views / "dataset.json").string() : options.label_map.string();

  ReprojReport r;
  r.class_names = {"free"};
  auto class_of_name = [&r](const std::string& name) {
    for (size_t c = 0; c < r.class_names.size(); ++c)
      if (r.class_names[c] == name) return static_cast<int>(c);
    return -1;
  };
  // Image id -> class (-1 ignored, -2 not in the mapping).
  std::vector<int> id_class(65536, -2);
  for (const ExternalClass& e : map.external()) {
    if (e.id < 0 || e.id > 65535) continue;
    int c = -1;
    if (e.target == ExternalTarget::kSky) c = 0;
    if (e.target == ExternalTarget::kLabel) {
      const std::string& name = map[e.label].name;
      c = e.label == 0 ? 0 : class_of_name(name);
      if (c < 0) {
        r.class_names.push_back(name);
        c = static_cast<int>(r.class_names.size()) - 1;
      }
    }
    id_class[static_cast<size_t>(e.id)] = c;
  }
  if (r.class_names.size() == 1 &&
      std::none_of(id_class.begin(), id_class.end(), [](int c) { return c == 0; }))
    throw FormatError(map_source, "the label set maps no label-image id (its \"external\" list "
                                  "is empty); give a label map with --views-label-map");
  const size_t k = r.class_names.size();
  // Result label -> class by name (k = outside the evaluated classes).
  std::vector<int> result_class(static_cast<size_t>(result.labels().size()), static_cast<int>(k));
  result_class[0] = 0;
  for (int l = 1; l < result.labels().size(); ++l) {
    const int c = class_of_name(result.labels()[l].name);
    if (c > 0) result_class[static_cast<size_t>(l)] = c;
  }
  r.confusion.assign(k, std::vector<std::int64_t>(k + 1, 0));

  const std::vector<std::int32_t> dense = result.ToDenseLabels();
  const std::vector<LabelColor> colours = LabelColorTable(result.labels());
  Progress progress("reproj", (dataset.views.size() + options.view_stride - 1) / options.view_stride);
  for (size_t i = 0; i < dataset.views.size(); i += static_cast<size_t>(options.view_stride)) {
    const View& v = dataset.views[i];
    const Camera& camera = dataset.CameraOf(v);
    const fs::path path = LabelImagePath(options, v);
    const LabelImage truth = ReadLabelPng(path);
    if (truth.width != camera.width || truth.height != camera.height)
      throw FormatError(path, fmt::format("label image is {}x{} but the camera of view '{}' is {}x{}",
                                          truth.width, truth.height, v.name, camera.width,
                                          camera.height));
    const LabelImage rendered = RenderVolumeLabels(dense, result.spec(), camera, v.cam_from_world);
    if (!options.renders_dir.empty())
      WriteLabelColorPng(options.renders_dir / ViewPngName(v), rendered, colours);
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) {
        const std::uint16_t id = truth.at(x, y);
        const int g = id_class[id];
        if (g == -2)
          throw FormatError(path, fmt::format("pixel ({}, {}) has id {}, which the label map {} "
                                              "does not list (map it or mark it \"ignore\")",
                                              x, y, id, map_source));
        if (g < 0) {
          ++r.num_ignored;
          continue;
        }
        const int l = rendered.at(x, y);
        const int c = l < result.labels().size() ? result_class[static_cast<size_t>(l)] : static_cast<int>(k);
        ++r.confusion[static_cast<size_t>(g)][static_cast<size_t>(c)];
      }
    ++r.num_views;
    progress.Advance();
  }
  progress.Finish();
  FinishReprojReport(&r);
  return r;
}

}  // namespace semrec
