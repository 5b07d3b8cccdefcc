// Pictures of an object prior for people (`semrec show-prior car_prior.vdb`):
// the three central slices of the prior volume (x–z at the middle y, x–y at
// the middle z, y–z at the middle x), each as two panels: left, per voxel the
// minimal-cost direction argmin_n d_n as a colour (RGB = (n + 1)/2, darker
// where min d_n is closer to the default), right, min d_n in grey (black = 0,
// white = default distance). Voxels without training surface are dark grey.
//
//   ObjectPriorPlotOptions o;  o.out_dir = "car_plots";
//   std::vector<std::filesystem::path> files = DrawObjectPriorSlices(prior, o);
#pragma once

#include <filesystem>
#include <vector>

#include "priors/object_prior.h"

namespace semrec {

struct ObjectPriorPlotOptions {
  // Folder of the PNGs (created when missing).
  std::filesystem::path out_dir;
  // Pixels per voxel edge (1..64).
  int pixels_per_voxel = 8;
  bool Check(std::string* why) const;
};

// Writes slice_xz.png, slice_xy.png, slice_yz.png (atomic) and returns their
// paths. ValueError for bad options or a prior that fails Check(); IoError
// when a file cannot be written.
std::vector<std::filesystem::path> DrawObjectPriorSlices(const ObjectPrior& prior,
                                                         const ObjectPriorPlotOptions& options);

}  // namespace semrec
