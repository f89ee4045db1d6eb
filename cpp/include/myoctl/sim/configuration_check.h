// Would a joint configuration be safe, and where would the markers be? The
// check motor babbling makes before it sends a random action (body_scheme
// paper: actions are checked for (self-)collision and marker visibility).
//
// It works on its own copy of the robot's nominal model, loaded from the
// plant's MJCF file: the plant's state and its faults (a blocked joint, a
// bent link) are untouched and unknown to it, as a robot's CAD model knows
// nothing of its damage. In the copy every geom may collide (contype and
// conaffinity 1), except what MuJoCo itself filters (a body and its parent,
// geoms welded to the world) and the pairs already touching at the model's
// home posture, which are part of the design (a link resting in its mount).
// check() poses the copy at the given joint positions (kinematics and
// collision detection only, no dynamics) and reports every contact pair and
// the markers' world poses there.
//
// Thread safety: none (check() writes the scratch data); one per thread.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "myoctl/core/types.h"
#include "myoctl/sim/mujoco_handles.h"
#include "myoctl/sim/plant.h"

namespace myoctl::sim {

struct ConfigurationReport {
  // Geom name pairs in contact (the geom id for a geom without a name).
  std::vector<std::pair<std::string, std::string>> contacts;
  Matrix marker_positions;     // (n_markers × 3) world, m
  Matrix marker_orientations;  // (n_markers × 4) world, (w, x, y, z)
  bool collides() const { return !contacts.empty(); }
};

class ConfigurationCheck {
 public:
  // Loads the plant's model file again (std::runtime_error if it no longer loads).
  explicit ConfigurationCheck(const Plant& plant);

  // joint_positions: (n_joints), finite, each within its joint's range if
  // limited (else std::invalid_argument naming the entry and the joint).
  ConfigurationReport check(const VectorRef& joint_positions);

  Index n_joints() const { return static_cast<Index>(joint_qpos_.size()); }
  // The geom pairs touching at home, excluded from every report.
  const std::vector<std::pair<int, int>>& home_contacts() const { return home_contacts_; }

 private:
  std::vector<std::pair<int, int>> contacts_now() const;

  UniqueMjModel model_;
  UniqueMjData data_;
  std::vector<std::string> joint_names_;
  std::vector<int> joint_ids_, joint_qpos_;
  std::vector<mjtNum> home_qpos_;
  std::vector<int> marker_sites_;
  std::vector<std::pair<int, int>> home_contacts_;  // sorted (lower id first)
};

}  // namespace myoctl::sim
