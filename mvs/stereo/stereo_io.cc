#include "mvs/stereo/stereo_io.h"

#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/errors.h"

namespace semrec {

StereoView LoadStereoView(const Dataset& dataset, int index) {
  if (index < 0 || index >= static_cast<int>(dataset.views.size()))
    throw ValueError(fmt::format("view index {} out of range [0, {})", index, dataset.views.size()));
  const View& view = dataset.views[index];
  const Camera& camera = dataset.CameraOf(view);
  if (view.image_path.empty())
    throw IoError(view.name, "the dataset does not say where this view's image is");
  cv::Mat raw = cv::imread(view.image_path.string(), cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH);
  if (raw.empty()) throw IoError(view.image_path, "cannot read the image");
  if (raw.cols != camera.width || raw.rows != camera.height)
    throw ValueError(fmt::format("{}: image is {}x{} but its camera {} is {}x{}",
                                 view.image_path.string(), raw.cols, raw.rows, view.camera_id,
                                 camera.width, camera.height));
  cv::Mat grey;
  const double scale = raw.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
  raw.convertTo(grey, CV_32F, scale);
  if (camera.HasDistortion()) {
    // Pinhole pixel centre (x + 0.5, y + 0.5) -> distorted pixel, OpenCV coordinates.
    cv::Mat map_x(grey.size(), CV_32F), map_y(grey.size(), CV_32F);
    for (int y = 0; y < grey.rows; ++y)
      for (int x = 0; x < grey.cols; ++x) {
        const Eigen::Vector2d d = camera.DistortPixel({x + 0.5, y + 0.5});
        map_x.at<float>(y, x) = static_cast<float>(d.x() - 0.5);
        map_y.at<float>(y, x) = static_cast<float>(d.y() - 0.5);
      }
    cv::Mat undistorted;
    cv::remap(grey, undistorted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    grey = undistorted;
  }
  StereoView out;
  out.camera = camera.PinholeCamera();
  out.cam_from_world = view.cam_from_world;
  out.grey = FloatImage(grey.cols, grey.rows, {"Y"});
  for (int y = 0; y < grey.rows; ++y) {
    const float* row = grey.ptr<float>(y);
    std::copy(row, row + grey.cols, out.grey.data.begin() + static_cast<std::ptrdiff_t>(y) * grey.cols);
  }
  return out;
}

FloatImage ResampleToCamera(const FloatImage& pinhole_map, const Camera& camera) {
  if (!camera.HasDistortion()) return pinhole_map;
  FloatImage out(camera.width, camera.height, pinhole_map.channel_names);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector2d u = camera.UndistortPixel({x + 0.5, y + 0.5});
      const int ux = static_cast<int>(std::floor(u.x()));
      const int uy = static_cast<int>(std::floor(u.y()));
      if (ux < 0 || uy < 0 || ux >= pinhole_map.width || uy >= pinhole_map.height) continue;
      for (int c = 0; c < out.channels(); ++c) out.at(x, y, c) = pinhole_map.at(ux, uy, c);
    }
  return out;
}

}  // namespace semrec
