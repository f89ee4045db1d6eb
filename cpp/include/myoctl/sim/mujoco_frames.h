// Frames read from MuJoCo's data, in myoctl's conventions.
#pragma once

#include <mujoco/mujoco.h>

namespace myoctl::sim {

// The site's world orientation as a unit quaternion (w, x, y, z) with w >= 0.
inline void site_quaternion(const mjData& d, int site, double q[4]) {
  mju_mat2Quat(q, d.site_xmat + 9 * site);
  if (q[0] < 0) {
    for (int k = 0; k < 4; ++k) q[k] = -q[k];
  }
}

}  // namespace myoctl::sim
