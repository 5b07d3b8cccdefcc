// The pose of one object instance for `reconstruct --object-prior` when
// --object-pose is not given, from the data term alone (docs/priors.md,
// "In a reconstruction"):
// - the voxels whose cheapest data cost is the object's label give its
//   horizontal position (per-axis lower median) and its heading (principal axis of
//   their horizontal spread; the prior's length runs along its reference x,
//   and front and back are not told apart: yaw in (−90°, 90°]);
// - the ground voxels (cheapest label "ground") in a ring around it give the
//   height of its support, and the prior's learned bottom (the voxel layer
//   where a downward-facing surface is cheapest) is put there.
// Scale 1 (the prior's reference metres). One instance per scene.
//
//   ObjectPose pose = EstimateObjectPose(costs, car, ground, prior, &why);
#pragma once

#include <string>

#include "dataterms/unary_volume.h"
#include "pipeline/object_placement.h"
#include "priors/object_prior.h"

namespace semrec {

// `ground_label` < 0: no ground label (the support is then the lowest object
// voxel). ValueError naming the label when no voxel prefers it. *how (when
// given) says what the estimate used.
ObjectPose EstimateObjectPose(const UnaryVolume& costs, int object_label, int ground_label,
                              const ObjectPrior& prior, std::string* how = nullptr);

}  // namespace semrec
