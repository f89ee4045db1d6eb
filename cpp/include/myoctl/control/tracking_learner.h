// The tracking paper's learner (Hartmann et al.): an echo state network holds
// the arm's state, online local GPs learn the inverse dynamics
//   (state, wanted displacement of the hand) -> muscle command
// from the hand position and the muscle lengths alone.
//
// Every control step the caller hands over the sensor readings taken at the
// reservoir rate (esn_substeps readings per control step: esn_dt is a
// fraction of the control step) and the hand position (task space, e.g. x, y
// in metres). The learner keeps a history of `delay` steps and
//   Algorithm 1 (predict): x_pred = [r_t, goal_t - pos_t] -> u_t = GP(x_pred)
//   Algorithm 2 (learn):   x_learn = [r_{t-delay}, pos_t - pos_{t-delay}]
//                          paired with u_{t-delay} trains the local GP set
// where r is the reservoir state (dim n_units). The wanted displacement
// goal - pos is clipped to `max_displacement` so the model is asked for what
// a command can do in `delay` steps, not for the whole way to a far goal.
//
// The reservoir's input u_t is the normalised muscle lengths and, with
// feed_command, the command being executed normalised to [-1, 1] by its range
// (the paper's §V-B: the command fed back into the reservoir).
//
// Ablations (the paper's Fig. 4): use_esn = false replaces the reservoir by
// its own input (r_t = u_t of the last reading: the instantaneous sensors);
// kernel = kLinear makes each local model Bayesian linear (ridge) regression.
//
// The muscle-length inputs of the reservoir are normalised by a mean and
// scale fixed with set_sensor_normalisation() (the experiment takes them from
// its random warm-up); positions and commands are in the caller's units.
//
// Cost per control step: esn_substeps reservoir steps (O(connections)) plus
// one LocalGPSet prediction and at most one update (O(N²), N =
// max_points_per_model); no allocation after configure_gp(), except in a
// step where a local GP refactors (IncrementalGP's drift control: O(N³),
// O(N²) temporaries; tests/cpp/control/test_no_allocation.cpp). Not
// thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "myoctl/core/types.h"
#include "myoctl/gp/kernel.h"
#include "myoctl/gp/local_gp_set.h"
#include "myoctl/reservoir/echo_state_network.h"

namespace myoctl::control {

enum class InverseKernel { kSE, kLinear };

// The tracking paper's local-GP sizes (its Table I ranges), not LocalGPSet's
// generic defaults, with model.refactor_lag = 16 (rebuilds off the control
// step); model.n_inputs and model.n_outputs are set by the learner.
gp::LocalGPSetConfig tracking_gp_defaults();

struct TrackingLearnerConfig {
  bool use_esn = true;        // false: the "no ESN" ablation (the reservoir's input instead of its state)
  bool feed_command = false;  // the executed command is part of the reservoir input (paper §V-B)
  // The reservoir (tracking paper Eq. 1): n_units, spectral_radius, input
  // scale, sparsity, leak, activation, seed (of the weights). n_inputs is set
  // by the learner (n_sensors, + n_commands with feed_command).
  reservoir::EsnConfig esn;
  int esn_substeps = 2;       // reservoir updates per control step (esn_dt = control_dt / substeps), >= 1
  InverseKernel kernel = InverseKernel::kSE;  // kLinear: the "no GP" ablation (local ridge with a bias, SE locality)
  // The local GPs (Nguyen-Tuong): max_models, max_points_per_model (then
  // Sherman–Morrison replacement), min_closeness, n_pred, update mode.
  gp::LocalGPSetConfig gps = tracking_gp_defaults();
  int delay = 1;              // control steps between a command and the displacement it is paired with, >= 1
  // Largest wanted displacement asked of the model, in task units (m), >= 0;
  // 0: set by the schedule from the displacements seen while collecting the
  // hyperparameter data (GoalBabbling uses their 90th percentile).
  double max_displacement = 0.0;
};

// Throws std::invalid_argument naming the first field out of range.
void validate(const TrackingLearnerConfig& config);

class TrackingLearner {
 public:
  // n_sensors: muscle lengths per reading; n_task: task-space dimension;
  // command_min/max (dim n_commands): the commands' range, min < max.
  TrackingLearner(Index n_sensors, Index n_task, const VectorRef& command_min, const VectorRef& command_max,
                  const TrackingLearnerConfig& config);

  Index n_sensors() const { return n_sensors_; }
  Index n_task() const { return n_task_; }
  Index n_commands() const { return cmd_min_.size(); }
  // Dimension of the reservoir input: n_sensors (+ n_commands with feed_command).
  Index n_reservoir_inputs() const { return u_in_.size(); }
  // Dimension of the GP inputs: the state (n_units with the reservoir, else
  // n_reservoir_inputs()) + n_task.
  Index n_gp_inputs() const { return n_state_ + n_task_; }
  const TrackingLearnerConfig& config() const { return config_; }

  // Fixes the reservoir input normalisation: u = (lengths - mean) / scale
  // (dims n_sensors; scale > 0).
  void set_sensor_normalisation(const VectorRef& mean, const VectorRef& scale);

  // Feeds one control step of readings: sensors (esn_substeps × n_sensors,
  // one row per reservoir step, finite; else std::invalid_argument and no
  // change) and the hand position (dim n_task). A position with NaN entries
  // means "not seen this step" (a missing marker): the step is recorded as
  // invalid and no learning pair that spans it is formed.
  void observe(const MatrixRef& sensors, const VectorRef& position);

  // Algorithm 2: if the history holds a valid pair (t - delay, t) and the GP
  // is configured, trains it on x_learn -> u_{t-delay}. Returns whether it
  // learned.
  bool learn();
  // Trains the GP set on one given pair (x dim n_gp_inputs, u dim
  // n_commands); requires configure_gp().
  void learn_pair(const VectorRef& x, const VectorRef& u);

  // The learning pair of the current step, if valid: writes x_learn (dim
  // n_gp_inputs) and the command it is paired with (dim n_commands).
  bool learning_pair(Eigen::Ref<Vector> x, Eigen::Ref<Vector> u) const;

  // Algorithm 1: the command toward `goal` (dim n_task) from the current
  // state, plus `noise` (dim n_commands), clamped to the command range; it is
  // recorded as this step's command (to be paired with the displacement
  // `delay` steps later). Before configure_gp(), or when this step's position
  // is missing, the GP term is the previous command. Returns the command.
  const Vector& command(const VectorRef& goal, const VectorRef& noise);
  // Records an externally chosen command (random babbling, relaxing to the
  // home posture), clamped to the range. Returns the clamped command.
  const Vector& record_command(const VectorRef& u);

  // Builds the local GP set with `kernel` (n_gp_inputs inputs). The GPs
  // model u - command_offset (dim n_commands: the prior mean of the
  // commands, e.g. the mean command of the fitting data), so far from any
  // data the learner commands the offset, not zero. Until it is called,
  // learn() does nothing. Calling it again starts an empty set.
  void configure_gp(const gp::Kernel& kernel, const VectorRef& command_offset);
  // configure_gp() in two halves, so the slow one can run off the control
  // thread: make_gp_set() builds the (empty, preallocated: max_models ×
  // max_points² doubles, tens of ms) local GP set for a learner of this
  // config and these dimensions, touching no learner; install_gp_set() moves
  // it in (n_inputs == n_gp_inputs(), n_outputs == n_commands()).
  static std::unique_ptr<gp::LocalGPSet> make_gp_set(const TrackingLearnerConfig& config, Index n_inputs,
                                                     Index n_outputs, const gp::Kernel& kernel);
  void install_gp_set(std::unique_ptr<gp::LocalGPSet> gps, const VectorRef& command_offset);
  const Vector& command_offset() const { return offset_; }
  // Sets max_displacement (task units, > 0).
  void set_max_displacement(double value);
  bool gp_configured() const { return gps_ != nullptr; }
  // The SE kernel the fit starts from: lengthscales 0.5 sqrt(n_state) for the
  // state, `displacement_scale` for the displacement inputs (task units, > 0).
  // For kLinear it is the start of the locality fit (below).
  std::unique_ptr<gp::Kernel> initial_kernel(double displacement_scale) const;
  // kLinear: the ridge kernel (bias included) whose locality is `locality`'s
  // lengthscales (a fitted SE kernel on the GP inputs), so its local models
  // are allocated and blended as the full model's are; start values of the
  // scale and bias from `command_range` (the largest command span, > 0) and
  // the input dimension. Touches no learner: safe off the control thread.
  static std::unique_ptr<gp::Kernel> ridge_kernel(const gp::Kernel& locality, double command_range);
  // The largest span command_max - command_min.
  double command_range() const { return (cmd_max_ - cmd_min_).maxCoeff(); }
  const gp::LocalGPSet& gps() const;

  // The state after the last observe(): the reservoir's (dim n_units) or,
  // without it, its input (dim n_reservoir_inputs()).
  const Vector& state() const { return at(0).state; }

  // Clears the reservoir state and the history (not the GPs).
  void reset_state();

 private:
  struct Step {
    Vector state;     // r_t (dim n_state)
    Vector position;  // pos_t (dim n_task)
    Vector command;   // u_t (dim n_commands)
    bool valid = false;
    bool has_command = false;
  };
  Step& at(int ago) { return history_[static_cast<std::size_t>((head_ + ring_ - ago) % ring_)]; }
  const Step& at(int ago) const { return history_[static_cast<std::size_t>((head_ + ring_ - ago) % ring_)]; }

  TrackingLearnerConfig config_;
  Index n_sensors_, n_task_, n_state_;
  Vector cmd_min_, cmd_max_;
  Vector sensor_mean_, sensor_scale_;
  std::unique_ptr<reservoir::EchoStateNetwork> esn_;
  std::unique_ptr<gp::LocalGPSet> gps_;
  std::vector<Step> history_;  // ring of delay + 1 steps
  int ring_, head_ = 0, filled_ = 0;
  Vector u_in_, x_buf_, u_buf_, mean_buf_, last_command_, offset_;
};

}  // namespace myoctl::control
