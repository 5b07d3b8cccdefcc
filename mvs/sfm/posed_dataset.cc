#include "mvs/sfm/posed_dataset.h"

#include <cmath>
#include <map>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/camera/camera_model.h"
#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/semrec_dataset.h"

namespace semrec {
namespace fs = std::filesystem;

namespace {

// Hard link, else copy (another file system); an existing target of the same
// size is kept, so a rerun links nothing twice.
void LinkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::exists(to, ec) && fs::file_size(to, ec) == fs::file_size(from, ec)) return;
  fs::create_directories(to.parent_path(), ec);
  fs::remove(to, ec);
  fs::create_hard_link(from, to, ec);
  if (!ec) return;
  WriteFileAtomically(to, [&](const fs::path& tmp) {
    std::error_code copy_ec;
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, copy_ec);
    if (copy_ec) throw IoError(from, "cannot copy into the dataset: " + copy_ec.message());
  });
}

// Writes `from` shrunk to width x height at `to` (same format, by extension).
void WriteDownscaled(const fs::path& from, const fs::path& to, int width, int height, int camera_w, int camera_h) {
  const cv::Mat image = cv::imread(from.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw IoError(from, "cannot be decoded as an image");
  if (image.cols != camera_w || image.rows != camera_h)
    throw ValueError(fmt::format("image {} is {}x{}, its camera {}x{}", from.string(), image.cols, image.rows,
                                 camera_w, camera_h));
  cv::Mat small;
  cv::resize(image, small, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  std::vector<unsigned char> bytes;
  std::vector<int> params;
  std::string ext = from.extension().string();
  if (ext == ".jpg" || ext == ".jpeg" || ext == ".JPG" || ext == ".JPEG") params = {cv::IMWRITE_JPEG_QUALITY, 95};
  if (!cv::imencode(ext, small, bytes, params)) throw IoError(to, "cannot encode the downscaled image");
  WriteTextFileAtomically(to, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

bool HasOnlyPinholeCameras(const Dataset& dataset) {
  for (const auto& [id, cam] : dataset.cameras)
    if (cam.HasDistortion()) return false;
  return true;
}

Dataset WritePosedDataset(Dataset posed, const fs::path& out, const SceneFrameOptions& scene,
                          int max_image_size_px) {
  struct Resize {
    int from_w, from_h, to_w, to_h;
  };
  std::map<std::uint32_t, Resize> resize;  // cameras whose images shrink
  for (auto& [id, cam] : posed.cameras) {
    if (cam.HasDistortion())
      throw ValueError(fmt::format("camera {} of {} ({}) has lens distortion; undistort the images first", id,
                                   posed.source.string(), CameraModelName(cam.model)));
    cam = cam.PinholeCamera();
    const int longer = std::max(cam.width, cam.height);
    if (max_image_size_px > 0 && longer > max_image_size_px) {
      const double s = static_cast<double>(max_image_size_px) / longer;
      const Resize r{cam.width, cam.height, std::max(1, static_cast<int>(std::lround(cam.width * s))),
                     std::max(1, static_cast<int>(std::lround(cam.height * s)))};
      // Pixel corners at 0 and the width (COLMAP convention): x' = x * w'/w exactly.
      const double sx = static_cast<double>(r.to_w) / r.from_w, sy = static_cast<double>(r.to_h) / r.from_h;
      cam = Camera::Create(CameraModel::kPinhole, r.to_w, r.to_h,
                           {cam.params[0] * sx, cam.params[1] * sy, cam.params[2] * sx, cam.params[3] * sy});
      resize[id] = r;
    }
  }
  const fs::path images = out / "images";
  for (View& v : posed.views) {
    if (v.image_path.empty() || !fs::is_regular_file(v.image_path))
      throw IoError(v.image_path.empty() ? fs::path(v.name) : v.image_path,
                    fmt::format("image of view '{}' of {} is missing", v.name, posed.source.string()));
    if (auto r = resize.find(v.camera_id); r != resize.end()) {
      const Eigen::Vector2d scale(static_cast<double>(r->second.to_w) / r->second.from_w,
                                  static_cast<double>(r->second.to_h) / r->second.from_h);
      for (Point2D& p : v.points2d) p.xy = p.xy.cwiseProduct(scale);
      WriteDownscaled(v.image_path, images / v.name, r->second.to_w, r->second.to_h, r->second.from_w,
                      r->second.from_h);
    } else {
      LinkOrCopy(v.image_path, images / v.name);
    }
    v.image_path = images / v.name;
    v.depth_path.clear();
    v.confidence_path.clear();
    v.scores_path.clear();
    v.labels_path.clear();
  }
  posed.image_dir = images;
  const SceneFrame frame = EstimateSceneFrame(posed, scene);
  ApplySceneFrame(frame, &posed);
  std::error_code ec;
  fs::remove(out / kSemrecDatasetFile, ec);  // incomplete until written again below
  WriteSceneFrame(frame, out / "scene_frame.json");
  WriteSemrecDataset(posed, out);
  SEMREC_LOG_INFO("wrote dataset {} ({} views, {} points)", out.string(), posed.views.size(), posed.points.size());
  return ReadSemrecDataset(out);
}

}  // namespace semrec
