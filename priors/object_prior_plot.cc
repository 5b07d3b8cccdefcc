#include "priors/object_prior_plot.h"

#include <algorithm>

#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"

namespace semrec {

bool ObjectPriorPlotOptions::Check(std::string* why) const {
  if (pixels_per_voxel < 1 || pixels_per_voxel > 64) {
    if (why) *why = fmt::format("object prior plot: pixels_per_voxel {} must be in 1..64", pixels_per_voxel);
    return false;
  }
  return true;
}

namespace {

// One slice: axes (u, v) of the image, w fixed at `at`. Image rows run
// against v so that the second axis points up.
cv::Mat DrawSlice(const ObjectPrior& prior, int u, int v, int w, int at, int px) {
  const GridSpec& g = prior.grid;
  const int nu = g.dims[u], nv = g.dims[v];
  cv::Mat img(nv * px, 2 * nu * px + px, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int a = 0; a < nu; ++a)
    for (int b = 0; b < nv; ++b) {
      Eigen::Vector3i ijk;
      ijk[u] = a, ijk[v] = b, ijk[w] = at;
      const float* d = prior.VoxelDistances(ijk);
      cv::Scalar left(60, 60, 60), right(60, 60, 60);
      if (d) {
        const int n = prior.MinCostDirection(ijk);
        const double t = std::clamp(1.0 - d[n] / prior.default_distance, 0.0, 1.0);
        const Eigen::Vector3d c = 0.5 * (prior.directions[n] + Eigen::Vector3d::Ones()) * 255.0 * (0.3 + 0.7 * t);
        left = cv::Scalar(c.z(), c.y(), c.x());  // BGR
        const double grey = 255.0 * (1.0 - t);
        right = cv::Scalar(grey, grey, grey);
      }
      const int row = (nv - 1 - b) * px;
      cv::rectangle(img, cv::Rect(a * px, row, px, px), left, cv::FILLED);
      cv::rectangle(img, cv::Rect((nu + 1) * px + a * px, row, px, px), right, cv::FILLED);
    }
  return img;
}

}  // namespace

std::vector<std::filesystem::path> DrawObjectPriorSlices(const ObjectPrior& prior,
                                                         const ObjectPriorPlotOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (!prior.Check(&why)) throw ValueError(why);
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) throw IoError(options.out_dir, fmt::format("cannot create folder: {}", ec.message()));
  struct Slice { const char* name; int u, v, w; };
  const Slice slices[] = {{"slice_xz", 0, 2, 1}, {"slice_xy", 0, 1, 2}, {"slice_yz", 1, 2, 0}};
  std::vector<std::filesystem::path> files;
  for (const auto& s : slices) {
    const cv::Mat img = DrawSlice(prior, s.u, s.v, s.w, prior.grid.dims[s.w] / 2, options.pixels_per_voxel);
    const auto path = options.out_dir / fmt::format("{}.png", s.name);
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".png", img, bytes)) throw IoError(path, "PNG encoding failed");
    WriteTextFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    files.push_back(path);
  }
  return files;
}

}  // namespace semrec
