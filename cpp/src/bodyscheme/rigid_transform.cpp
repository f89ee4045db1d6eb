#include "myoctl/bodyscheme/rigid_transform.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "myoctl/core/errors.h"

namespace myoctl::bodyscheme {

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  // A reflection in the closest orthogonal matrix becomes a rotation by
  // flipping the axis of the smallest singular value.
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Matrix<double, 12, 1> to_components(const Pose& z) {
  Eigen::Matrix<double, 12, 1> c;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) c(3 * r + k) = z.rotation(r, k);
  }
  c.tail<3>() = z.position;
  return c;
}

Pose from_exact_components(const Eigen::Ref<const Eigen::Matrix<double, 12, 1>>& c) {
  Pose z;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) z.rotation(r, k) = c(3 * r + k);
  }
  z.position = c.tail<3>();
  return z;
}

Pose from_components(const Eigen::Ref<const Eigen::Matrix<double, 12, 1>>& c) {
  Pose z = from_exact_components(c);
  z.rotation = nearest_rotation(z.rotation);
  return z;
}

TransformError transform_error(const Pose& predicted, const Pose& observed) {
  return {(predicted.position - observed.position).norm(), vision::rotation_angle(predicted.rotation, observed.rotation)};
}

void check_pose(const char* name, const Pose& pose) {
  if (!pose.rotation.allFinite() || !pose.position.allFinite()) throw_argument_error(name, "not finite");
  const double off = (pose.rotation.transpose() * pose.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-6 || pose.rotation.determinant() <= 0) {
    throw_argument_error(name, "rotation is not a proper rotation (|RᵀR − I| = " + std::to_string(off) + ")");
  }
}

}  // namespace myoctl::bodyscheme
