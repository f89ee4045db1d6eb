#include "myoctl/sim/site_kinematics.h"

#include <algorithm>

#include "myoctl/core/errors.h"

namespace myoctl::sim {

SiteKinematics::SiteKinematics(const Plant& plant, const std::string& site)
    : model_(load_mjcf(plant.model_path())),
      site_name_(site),
      joint_qpos_(plant.description().joint_qpos()),
      joint_dof_(plant.description().joint_dofs()),
      home_qpos_(plant.description().home_qpos()) {
  const mjModel& m = *model_;
  site_ = mj_name2id(&m, mjOBJ_SITE, site.c_str());
  if (site_ < 0) {
    std::string known;
    for (int i = 0; i < m.nsite; ++i) {
      const char* n = mj_id2name(&m, mjOBJ_SITE, i);
      if (n != nullptr) known += (known.empty() ? "" : ", ") + std::string(n);
    }
    throw_argument_error("site", "no site '" + site + "' in '" + plant.model_path() + "'; known: " +
                                     (known.empty() ? "none" : known));
  }
  data_ = make_data(m);
  jacp_.assign(static_cast<std::size_t>(3 * m.nv), 0.0);
}

void SiteKinematics::pose_at(const VectorRef& joint_positions, const char* where) {
  check_size("joint_positions", joint_positions.size(), n_joints());
  check_finite("joint_positions", joint_positions);
  mjData* d = data_.get();
  std::copy(home_qpos_.begin(), home_qpos_.end(), d->qpos);
  for (Index k = 0; k < n_joints(); ++k) d->qpos[joint_qpos_[static_cast<std::size_t>(k)]] = joint_positions[k];
  mujoco_call(where, [&] {
    mj_kinematics(model_.get(), d);
    mj_comPos(model_.get(), d);
  });
}

void SiteKinematics::position(const VectorRef& joint_positions, Eigen::Ref<Vector> out) {
  check_size("out", out.size(), 3);
  pose_at(joint_positions, "SiteKinematics::position");
  for (int c = 0; c < 3; ++c) out[c] = data_->site_xpos[3 * site_ + c];
}

void SiteKinematics::jacobian(const VectorRef& joint_positions, Eigen::Ref<Vector> position_out,
                              Eigen::Ref<Matrix> out) {
  check_size("position_out", position_out.size(), 3);
  if (out.rows() != 3 || out.cols() != n_joints()) {
    throw_argument_error("out", "must be 3 x " + std::to_string(n_joints()) + ", got " + std::to_string(out.rows()) +
                                    " x " + std::to_string(out.cols()));
  }
  pose_at(joint_positions, "SiteKinematics::jacobian");
  mjtNum* jacp = jacp_.data();
  mujoco_call("SiteKinematics::jacobian", [&] { mj_jacSite(model_.get(), data_.get(), jacp, nullptr, site_); });
  const int nv = model_->nv;
  for (int c = 0; c < 3; ++c) {
    position_out[c] = data_->site_xpos[3 * site_ + c];
    for (Index k = 0; k < n_joints(); ++k) out(c, k) = jacp[c * nv + joint_dof_[static_cast<std::size_t>(k)]];
  }
}

}  // namespace myoctl::sim
