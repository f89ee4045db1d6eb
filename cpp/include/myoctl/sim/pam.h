// McKibben pneumatic artificial muscles (PAMs): force and pressure dynamics.
//
// A PAM is a rubber bladder in a braided sleeve; inflated, it shortens and
// pulls. myoctl computes every PAM in C++ at each physics step and applies
// the result as a pulling tendon force (MuJoCo knows nothing of pressure).
//
// Static force. With gauge pressure P (Pa), rest length L0, contraction
// eps = (L0 - L) / L0, bladder radius r0 and braid angle theta0 at rest
// length (Chou & Hannaford, "Measurement and modeling of McKibben pneumatic
// artificial muscles", IEEE Trans. Robotics and Automation 12(1), 1996;
// with Tondu & Lopez's end-effect factor k, "Modeling and control of McKibben
// artificial muscle robot actuators", IEEE Control Systems Magazine 20(2),
// 2000):
//
//   F_static = pi r0^2 P [ a (1 - k eps)^2 - b ],  a = 3 / tan^2 theta0,
//                                                  b = 1 / sin^2 theta0,
//
// (k = 1 is Chou & Hannaford's ideal cylinder). It falls to zero at the
// maximal contraction eps_max = (1 - sqrt(b / a)) / k; beyond it the muscle is
// slack and transmits no force at all.
//
// The terms around it, each a separate, documented parameter:
//   - passive stretch: below rest length (eps < 0) the braid and bladder
//     resist elastically, F_passive = passive_stiffness * (-eps), also at
//     zero pressure;
//   - velocity damping F_damp = damping * dL/dt (resists stretching, helps
//     shortening: Tondu & Lopez's viscous term);
//   - hysteresis: Coulomb friction between braid and bladder, growing with
//     pressure (Chou & Hannaford measured a pressure-dependent hysteresis
//     loop), with a Dahl pre-sliding transition (Dahl, "A solid friction
//     model", Aerospace Corp. TOR-0158(3107-18)-1, 1968): the friction force z
//     follows dz/dL = (1 - z sgn(dL) / F_c) F_c / presliding, solved exactly
//     per step, so z -> +F_c while lengthening and -F_c while shortening and
//     the force-length curve at fixed pressure is a loop of width 2 F_c,
//     independent of speed;
//   - pull only: tension = max(0, F_static + F_passive + F_damp + z).
//
// Pressure dynamics. The valve's desired pressure passes a dead time
// (valve_dead_time, whole physics steps: valve switching and air travel in
// the tube) and a first-order lag with separate inflation and deflation time
// constants; the desired pressure and the pressure are clamped to [0, p_max].
//
// Units: lengths m, forces N, time s, pressures bar (gauge; 1 bar = 1e5 Pa).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "myoctl/core/types.h"
#include "myoctl/sim/command_delay.h"

namespace myoctl::sim {

// One muscle's parameters. The defaults are of the order of a Festo fluidic
// muscle of 10 mm inner diameter (the size the papers' arms use); every
// bundled PAM model sets its own in MJCF text "pam:defaults" and, per muscle,
// "pam:<actuator name>" (keys in parentheses, see pam_params_from_keys).
struct PamConfig {
  double radius = 0.005;              // (radius_m) r0, bladder radius at rest length, m, > 0
  double braid_angle = 0.4014;        // (braid_angle_deg) theta0 at rest length, rad, in (0, 54.7 deg)
  double rest_length = 0.25;          // (rest_length_m) L0, m, > 0
  double tondu_k = 1.25;              // (tondu_k) end-effect factor k of Tondu & Lopez, >= 1
  double home_contraction = 0.1;      // (home_contraction) eps at the home posture; fixes the cable
                                      // length between muscle and joint, in (-0.1, eps_max)
  double damping = 50.0;              // (damping_Ns_per_m) viscous term, N s / m, >= 0
  double friction = 1.0;              // (friction_N) Coulomb friction at zero pressure, N, >= 0
  double friction_per_bar = 3.0;      // (friction_N_per_bar) its growth with pressure, N / bar, >= 0
  double presliding = 5e-4;           // (presliding_m) Dahl pre-sliding displacement, m, > 0
  double passive_stiffness = 1.0e4;   // (passive_N_per_strain) stretch below rest length, N, >= 0
  double p_max = 6.0;                 // (p_max_bar) supply / valve limit, bar, > 0
  double lag_inflate = 0.05;          // (lag_inflate_s) time constant while filling, s, > 0
  double lag_deflate = 0.04;          // (lag_deflate_s) time constant while venting, s, > 0
  double valve_dead_time = 0.01;      // (valve_dead_time_s) valve + tube dead time, s, >= 0
};

// The text keys understood in "pam:..." fields, each with its unit.
const std::vector<std::string>& pam_param_keys();

// `base` with the keys of `keys` applied (braid angle in degrees in the text);
// an unknown key or a value out of its range raises std::invalid_argument
// naming `field` and listing the known keys.
PamConfig pam_params_from_keys(const std::map<std::string, double>& keys, const PamConfig& base,
                               const std::string& field);

// Checks every range above; throws std::invalid_argument naming `field`.
void validate_pam_params(const PamConfig& p, const std::string& field);

// eps_max = (1 - sqrt(b / a)) / k, where the static force reaches zero.
double pam_max_contraction(const PamConfig& p);

// F_static (N, >= 0) at gauge pressure `pressure_bar` (clamped to >= 0) and
// contraction `contraction`; 0 for contraction >= eps_max.
double pam_static_force(const PamConfig& p, double pressure_bar, double contraction);

// F_passive (N, >= 0): passive_stiffness * max(0, -contraction).
double pam_passive_force(const PamConfig& p, double contraction);

// The state and the force of a set of PAMs, stepped with the physics.
//
// Each muscle sits on one transmission (a MuJoCo tendon) of length s; the
// muscle itself is s - cable_offset long, the offset fixed at construction so
// that the muscle has its home_contraction at the home posture. All buffers
// are allocated at construction; reset() and step() never allocate.
class PamBank {
 public:
  // `params` one per muscle; `physics_dt` > 0 s; `home_lengths` (dim
  // params.size()) the transmission lengths at the home posture, m.
  PamBank(std::vector<PamConfig> params, double physics_dt, const VectorRef& home_lengths);

  Index size() const { return static_cast<Index>(params_.size()); }
  const PamConfig& params(Index i) const { return params_.at(static_cast<std::size_t>(i)); }
  double physics_dt() const { return dt_; }
  // The valve dead time of muscle i in physics steps.
  int valve_dead_time_steps(Index i) const { return valve_.delay(i); }

  // Vented muscles at rest: pressures 0, friction 0, the valve lines holding
  // `desired_bar` (dim size()), the Dahl reference at `lengths` (dim size(),
  // transmission lengths, m).
  void reset(const VectorRef& lengths, const VectorRef& desired_bar);

  // One physics step. `desired_bar` (dim size()) is the valve command now
  // (clamped to [0, p_max]); `lengths` (m) and `velocities` (m/s) are the
  // transmission lengths and rates at the start of the step. Computes the
  // tensions from the present pressures, then advances the pressures by
  // physics_dt. Never allocates.
  void step(const VectorRef& desired_bar, const VectorRef& lengths, const VectorRef& velocities);

  // After step(): tension of each muscle, N, >= 0 (apply as a pulling force).
  const Vector& tensions() const { return tension_; }
  // Present gauge pressures, bar, in [0, p_max].
  const Vector& pressures() const { return pressure_; }
  // Contraction eps of each muscle at the last step's lengths.
  const Vector& contractions() const { return contraction_; }
  // Dahl friction force of each muscle, N, |z| <= F_c.
  const Vector& friction_forces() const { return friction_; }
  // Cable offset of each muscle, m (transmission length - muscle length).
  const Vector& cable_offsets() const { return offset_; }

 private:
  std::vector<PamConfig> params_;
  double dt_;
  Vector offset_, eps_max_, alpha_in_, alpha_out_;  // per muscle constants
  CommandDelay valve_;
  Vector desired_, pressure_, friction_, last_length_, contraction_, tension_;
};

}  // namespace myoctl::sim
