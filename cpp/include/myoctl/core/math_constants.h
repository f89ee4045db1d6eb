// Mathematical constants shared by the libraries (C++17 has no <numbers>).
#pragma once

namespace myoctl {

// log(2π): the normalising constant of a Gaussian log-density is
// -0.5 · d · kLog2Pi per d-dimensional sample.
inline constexpr double kLog2Pi = 1.8378770664093454836;

}  // namespace myoctl
