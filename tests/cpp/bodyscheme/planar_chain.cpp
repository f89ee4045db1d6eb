#include "planar_chain.h"

#include <Eigen/Geometry>

namespace myoctl::bodyscheme::testing {

Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

BodySchemeConfig scheme_config(const PlanarChain& chain) {
  BodySchemeConfig c;
  c.n_parts = chain.n_parts();
  c.n_actions = chain.n_joints();
  c.local.sigma_translation = 0.005;
  c.local.sigma_rotation = 0.03;
  return c;
}

void PlanarChain::block(int joint, double angle) {
  blocked.resize(n_joints(), false);
  stuck_at.resize(n_joints(), 0.0);
  blocked[joint] = true;
  stuck_at[joint] = angle;
}

void PlanarChain::release(int joint) { blocked[joint] = false; }

std::vector<Pose> PlanarChain::poses(const Vector& q) const {
  // The base 1.5 m in front of the camera, tilted so the chain is not seen
  // face-on; every marker turned a little about its link so no relative
  // rotation is the identity.
  Pose y;
  y.rotation = rotation({1, 0, 0}, 2.3) * rotation({0, 0, 1}, 0.4);
  y.position = {0.1, -0.05, 1.5};
  const Eigen::Matrix3d tilt = rotation({1, 1, 0}, 0.2);
  std::vector<Pose> out{y};
  Pose link = y;
  for (int j = 0; j < n_joints(); ++j) {
    const double angle = (j < static_cast<int>(blocked.size()) && blocked[j]) ? stuck_at[j] : q(j);
    Pose joint;
    joint.rotation = rotation({0, 0, 1}, angle);
    if (j + 1 == n_joints() && bend != 0.0) joint.rotation = joint.rotation * rotation({0, 1, 0}, bend);
    Pose offset;
    offset.position = {lengths[j], 0, 0};
    link = link * joint * offset;
    Pose marker = link;
    marker.rotation = link.rotation * tilt;
    out.push_back(marker);
  }
  return out;
}

std::vector<std::optional<Pose>> PlanarChain::observe(const Vector& q, Rng& rng) const {
  std::vector<std::optional<Pose>> out;
  for (Pose p : poses(q)) {
    if (missing > 0 && rng.uniform() < missing) {
      out.emplace_back();
      continue;
    }
    if (rotation_noise > 0) {
      const Eigen::Vector3d w = rotation_noise * rng.normal_vector(3);
      if (w.norm() > 0) p.rotation = p.rotation * rotation(w, w.norm());
    }
    if (position_noise > 0) p.position += position_noise * rng.normal_vector(3);
    // The square-tag ambiguity: the pose flipped about an in-plane axis of
    // the tag by twice its viewing angle (here a fixed 50°).
    if (flipped > 0 && rng.uniform() < flipped) p.rotation = p.rotation * rotation({1, 0, 0}, 0.87);
    out.emplace_back(p);
  }
  return out;
}

}  // namespace myoctl::bodyscheme::testing
