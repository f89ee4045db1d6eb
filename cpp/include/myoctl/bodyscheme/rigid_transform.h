// Rigid transforms between body parts as the body-scheme models see them
// (Sturm et al., §IV-A): the pose Y_i of a marker in the camera (or world)
// frame, and the relative transform Z_ij = Y_i⁻¹ Y_j of marker j in the
// frame of marker i.
//
// A local model regresses the 12 free components of Z (the 3×3 rotation and
// the translation) independently, so its prediction is a 3×3 matrix that is
// only close to a rotation: nearest_rotation() re-normalises it.
//
// Errors between a predicted and an observed transform (Eqs. 5–7):
//   translational  ‖t̂ − t‖ (m)
//   rotational     angle of R̂ᵀR (rad, in [0, π])
#pragma once

#include "myoctl/core/types.h"
#include "myoctl/vision/pose.h"

namespace myoctl::bodyscheme {

using vision::Pose;

// Z_ij = Y_i⁻¹ Y_j.
inline Pose relative_transform(const Pose& y_i, const Pose& y_j) { return y_i.inverse() * y_j; }

// The rotation closest to m in the Frobenius norm (polar decomposition by
// SVD, det +1). m must be finite.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m);

// The 12 free components, in the order R (row-major, 9) then t (3).
Eigen::Matrix<double, 12, 1> to_components(const Pose& z);
// The inverse, re-normalising the rotation with nearest_rotation().
Pose from_components(const Eigen::Ref<const Eigen::Matrix<double, 12, 1>>& c);
// The inverse as it is, without re-normalising: the pose whose components
// are c, bit for bit (an archived pose).
Pose from_exact_components(const Eigen::Ref<const Eigen::Matrix<double, 12, 1>>& c);

struct TransformError {
  double translation = 0.0;  // m
  double rotation = 0.0;     // rad
};
TransformError transform_error(const Pose& predicted, const Pose& observed);

// A pose whose rotation is a proper rotation (orthonormal to 1e-6, det > 0)
// and whose entries are finite; else std::invalid_argument naming `name`.
void check_pose(const char* name, const Pose& pose);

}  // namespace myoctl::bodyscheme
