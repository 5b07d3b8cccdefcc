// The one convention semrec uses to stand a z-up frame on a file's up axis a
// (meshes rendered by `synth --mesh`, object prior normalisation, object
// poses in y-up datasets): the cyclic permutation (x, y, z) ← (c_{a+1},
// c_{a+2}, c_a), a rotation (a y-up OBJ gets x = z, y = x, z = y).
//
//   Eigen::Vector3d p_zup = ZUpFromAxis(1) * p_file;    // y-up file → z-up
//   Eigen::Matrix3d world_from_zup = ZUpFromAxis(a).transpose();
#pragma once

#include <Eigen/Core>

#include "engine/core/errors.h"

namespace semrec {

inline Eigen::Matrix3d ZUpFromAxis(int a) {
  SEMREC_CHECK(a >= 0 && a < 3, "up axis {} must be 0, 1 or 2", a);
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  r(0, (a + 1) % 3) = 1;
  r(1, (a + 2) % 3) = 1;
  r(2, a) = 1;
  return r;
}

}  // namespace semrec
