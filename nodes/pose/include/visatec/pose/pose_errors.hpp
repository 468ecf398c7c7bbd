#pragma once
// The seed's error measures (6.4) between an estimated and a true pose, and
// the hypotheses' object pose in the world.
#include "visatec/engine/formats/pose.hpp"

namespace visatec::pose {

// wMo = wMc * cMo: an estimate made in the camera, placed in the world.
Pose object_in_world(const Pose& wMc, const Pose& cMo);

// Euclidean distance of the translations, metres.
double position_error(const Pose& estimate, const Pose& truth);

// Twice the angle between the unit quaternions of the two rotations (seed
// 4.5.1, 6.4): the smallest rotation taking one onto the other, in [0, pi].
double angular_error(const Pose& estimate, const Pose& truth);

// The error of the roll, the object's orientation in the image plane: the
// twist about the camera's optical axis (z) of the rotation taking the true
// cMo onto the estimated one (swing-twist decomposition), in [0, pi]. Both
// poses are cMo, object in camera.
double roll_error(const Pose& estimate_cMo, const Pose& truth_cMo);

}  // namespace visatec::pose
