// Frames read from MuJoCo's data, in myoctl's conventions.
#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace myoctl::sim {

// The site's world orientation as a unit quaternion (w, x, y, z) with w >= 0.
inline void site_quaternion(const mjData& d, int site, double q[4]) {
  mju_mat2Quat(q, d.site_xmat + 9 * site);
  if (q[0] < 0) {
    for (int k = 0; k < 4; ++k) q[k] = -q[k];
  }
}

// A geom's name, or "geom <id>" for a geom without one.
inline std::string geom_label(const mjModel& m, int geom) {
  const char* n = mj_id2name(&m, mjOBJ_GEOM, geom);
  return n != nullptr && n[0] != '\0' ? std::string(n) : "geom " + std::to_string(geom);
}

// The geom id pairs in contact in d (lower id first), sorted, each once.
inline std::vector<std::pair<int, int>> contact_geom_pairs(const mjData& d) {
  std::vector<std::pair<int, int>> out;
  for (int c = 0; c < d.ncon; ++c) {
    const int a = d.contact[c].geom1, b = d.contact[c].geom2;
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace myoctl::sim
