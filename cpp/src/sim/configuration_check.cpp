#include "myoctl/sim/configuration_check.h"

#include <algorithm>
#include <string>

#include "myoctl/core/errors.h"
#include "myoctl/sim/mujoco_frames.h"

namespace myoctl::sim {

ConfigurationCheck::ConfigurationCheck(const Plant& plant)
    : model_(load_mjcf(plant.model_path())),
      joint_names_(plant.joint_names()),
      joint_ids_(plant.description().joint_ids()),
      joint_qpos_(plant.description().joint_qpos()),
      home_qpos_(plant.description().home_qpos()) {
  mjModel& m = *model_;
  for (int g = 0; g < m.ngeom; ++g) {
    m.geom_contype[g] = 1;
    m.geom_conaffinity[g] = 1;
  }
  data_ = make_data(m);
  for (const Marker& marker : plant.markers()) marker_sites_.push_back(marker.site);
  mjData* d = data_.get();
  std::copy(home_qpos_.begin(), home_qpos_.end(), d->qpos);
  mujoco_call("ConfigurationCheck", [&] { mj_fwdPosition(model_.get(), d); });
  home_contacts_ = contacts_now();
}

std::vector<std::pair<int, int>> ConfigurationCheck::contacts_now() const { return contact_geom_pairs(*data_); }

ConfigurationReport ConfigurationCheck::check(const VectorRef& joint_positions) {
  check_size("joint_positions", joint_positions.size(), n_joints());
  check_finite("joint_positions", joint_positions);
  const mjModel& m = *model_;
  for (Index k = 0; k < n_joints(); ++k) {
    const int j = joint_ids_[static_cast<std::size_t>(k)];
    if (m.jnt_limited[j]) {
      check_in_range("joint_positions[" + std::to_string(k) + "] (" + joint_names_[static_cast<std::size_t>(k)] + ")",
                     joint_positions[k], m.jnt_range[2 * j], m.jnt_range[2 * j + 1]);
    }
  }
  mjData* d = data_.get();
  std::copy(home_qpos_.begin(), home_qpos_.end(), d->qpos);
  for (Index k = 0; k < n_joints(); ++k) d->qpos[joint_qpos_[static_cast<std::size_t>(k)]] = joint_positions[k];
  mujoco_call("ConfigurationCheck::check", [&] { mj_fwdPosition(model_.get(), d); });

  ConfigurationReport report;
  for (const auto& pair : contacts_now()) {
    if (std::binary_search(home_contacts_.begin(), home_contacts_.end(), pair)) continue;
    report.contacts.emplace_back(geom_label(m, pair.first), geom_label(m, pair.second));
  }
  const Index nm = static_cast<Index>(marker_sites_.size());
  report.marker_positions.resize(nm, 3);
  report.marker_orientations.resize(nm, 4);
  for (Index i = 0; i < nm; ++i) {
    const int s = marker_sites_[static_cast<std::size_t>(i)];
    for (int c = 0; c < 3; ++c) report.marker_positions(i, c) = d->site_xpos[3 * s + c];
    double q[4];
    site_quaternion(*d, s, q);
    for (int c = 0; c < 4; ++c) report.marker_orientations(i, c) = q[c];
  }
  return report;
}

}  // namespace myoctl::sim
