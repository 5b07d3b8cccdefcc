// Object shape prior files (.vdb; docs/formats.md "Object shape priors"):
// one OpenVDB float grid per direction of S, `d_000` … `d_<|S|-1>`, whose
// active voxels are the trained ones and whose background is the default
// distance, with the direction set, grid spec, labels and alignment as file
// metadata. Reader and writer: priors/object_prior_io.cc.
//
//   SaveObjectPrior("car_prior.vdb", prior);
//   ObjectPrior p = LoadObjectPrior("car_prior.vdb");   // FormatError naming the file
#pragma once

#include <filesystem>

#include "priors/object_prior.h"

namespace semrec {

inline constexpr int kObjectPriorFormatVersion = 1;

// Atomic. ValueError when prior.Check() fails, IoError when it cannot write.
void SaveObjectPrior(const std::filesystem::path& path, const ObjectPrior& prior);

// IoError for a missing file; FormatError naming the file for a truncated or
// non-OpenVDB file, missing/bad metadata, a direction count that disagrees
// with the level or the grids, grids with other transforms or topologies, and
// distances that are NaN, negative or above the default.
ObjectPrior LoadObjectPrior(const std::filesystem::path& path);

}  // namespace semrec
