// The robot's kinematic model of one site: where it is and its translational
// Jacobian at any joint configuration, without touching the plant.
//
// The ds_reaching controller needs the end effector's Jacobian J = dx/dtheta
// (Hersch et al. Eqs. 9-12) and the demonstrations map recorded joint angles
// to end-effector positions by forward kinematics. Both come from MuJoCo on
// a copy of the plant's nominal model (loaded again from its MJCF file, like
// ConfigurationCheck): the plant's state, its faults and its moved bodies are
// unknown to it, as a robot's kinematic model knows only its own design.
// Joints other than the plant's hinge/slide joints (free bodies) stay at the
// model's home posture; they do not move the site of an arm.
//
// Cost: one mj_kinematics + mj_comPos pass (and mj_jacSite for the Jacobian)
// per call; no allocation once constructed.
//
// Threading: not thread-safe (each call writes the scratch data): one thread
// per object.
#pragma once

#include <string>
#include <vector>

#include "myoctl/core/types.h"
#include "myoctl/sim/mujoco_handles.h"
#include "myoctl/sim/plant.h"

namespace myoctl::sim {

class SiteKinematics {
 public:
  // site: a site of the plant's model (std::invalid_argument listing the
  // model's sites otherwise). Loads the model file again (std::runtime_error
  // if it no longer loads).
  SiteKinematics(const Plant& plant, const std::string& site);

  Index n_joints() const { return static_cast<Index>(joint_qpos_.size()); }
  const std::string& site() const { return site_name_; }

  // The site's world position (3, m) at joint_positions (n_joints, finite;
  // else std::invalid_argument naming the argument).
  void position(const VectorRef& joint_positions, Eigen::Ref<Vector> out);
  // d position / d joint_positions (3 x n_joints, m per rad or m per m) into
  // out, and the position into position_out (3).
  void jacobian(const VectorRef& joint_positions, Eigen::Ref<Vector> position_out, Eigen::Ref<Matrix> out);

 private:
  void pose_at(const VectorRef& joint_positions, const char* where);

  UniqueMjModel model_;
  UniqueMjData data_;
  std::string site_name_;
  int site_ = -1;
  std::vector<int> joint_qpos_, joint_dof_;
  std::vector<mjtNum> home_qpos_, jacp_;  // jacp_: 3 x nv, row-major (MuJoCo's layout)
};

}  // namespace myoctl::sim
