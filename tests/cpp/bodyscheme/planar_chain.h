// A synthetic body for the body-scheme tests: a chain of revolute joints
// about parallel z axes, seen by a camera, with a marker on the base and one
// at the end of every link. Marker poses in the camera frame, with optional
// observation noise, missing markers, flipped tags, blocked joints and a
// deformed (bent) link, so the tests know the true structure exactly.
#pragma once

#include <optional>
#include <vector>

#include "myoctl/bodyscheme/body_scheme.h"
#include "myoctl/bodyscheme/rigid_transform.h"
#include "myoctl/core/rng.h"

namespace myoctl::bodyscheme::testing {

struct PlanarChain {
  std::vector<double> lengths{0.3, 0.25};  // m, one per link (= per joint)
  double position_noise = 0.0;             // m, per axis, per marker
  double rotation_noise = 0.0;             // rad, per axis, per marker
  double missing = 0.0;                    // probability a marker is not seen
  double flipped = 0.0;                    // probability a seen tag's pose is flipped
  std::vector<bool> blocked;               // per joint: stuck where it was
  std::vector<double> stuck_at;            // per joint: its angle when blocked
  double bend = 0.0;                       // rad, extra fixed rotation of the last link

  int n_joints() const { return static_cast<int>(lengths.size()); }
  int n_parts() const { return n_joints() + 1; }
  void block(int joint, double angle);
  void release(int joint);

  // Exact marker poses in the camera frame at joint angles q.
  std::vector<Pose> poses(const Vector& q) const;
  // What a camera reports: noise, missing markers, flips (uses rng).
  std::vector<std::optional<Pose>> observe(const Vector& q, Rng& rng) const;
};

// A body scheme of the chain's parts and joints, its thresholds set for the
// noise the tests' chains have (2 mm and 0.01 rad per marker and axis).
BodySchemeConfig scheme_config(const PlanarChain& chain);

// Rotation by angle about a unit axis.
Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle);

}  // namespace myoctl::bodyscheme::testing
