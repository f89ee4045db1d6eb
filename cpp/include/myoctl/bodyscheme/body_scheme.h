// A learned body scheme (Sturm et al.): a Bayesian network of local models
// between the robot's body parts (markers), its structure the spanning tree
// of valid local models with the best quality (Eq. 4), used to predict the
// parts' poses from the action signals (Eq. 8) and to reach a target with the
// end effector (Eq. 10), and kept up to date for life when the body changes.
//
// Learning, one sample at a time (observe):
//   - the sample is the action vector a (the requested joint angles; no
//     proprioception) and the pose of each marker seen this frame (a missing
//     marker is missing); every local model whose two parts were both seen
//     learns Z_ij = Y_i⁻¹ Y_j (local_model.h: scored first, then trained or,
//     if established and invalid, frozen);
//   - the structure is searched over the valid models (spanning_tree.h,
//     layers of complexity, weight = cost + penalty × relative complexity).
//     Relative complexity (the paper's Eqs. 11–12, our reading): a model that
//     belongs to a remembered structure costs no complexity, any other its
//     number of action dependencies, so the search starts from the structures
//     that explained the body before and replaces only the models that no
//     longer hold;
//   - every spanning tree found is remembered (the `memory` most recent
//     distinct ones), with the models it uses: a body that returns to a state
//     seen before is explained at once by a frozen model of that state;
//   - rival recall (rival_recall = true; our addition, the paper does not
//     say how fast a remembered model returns): when a model of the
//     structure mispredicts a sample (beyond its thresholds) that a
//     remembered frozen model of the same two parts predicts within them,
//     that one sample tells the two body states apart: the structure model
//     is superseded (frozen before it learns the sample) and the rival
//     recalled at once (LocalModel::supersede, recall), where otherwise
//     each needs change_samples samples in a row. A flipped tag is beyond
//     the thresholds of both and switches nothing;
//   - once a structure has been found, after `patience` samples in a row
//     without a valid spanning tree (the paper's |D_test| = 15; with
//     patience_from_first_failure, our reading, the samples count from the
//     first of the failing run of a structure model that made the structure
//     invalid: samples beyond a threshold, a few within among them, ended by
//     change_samples within in a row, or by one within while the model is
//     still valid (the failures before it were isolated: a flipped tag). A change is noticed change_samples
//     samples after it happened, more if markers are unseen meanwhile, and
//     the body was without a valid structure from its first sample), new local
//     models are sampled (before the first structure the initial pool just
//     keeps learning): for every pair of parts across the components the
//     valid models leave apart, and without a young model (never valid,
//     scored on fewer than trial_samples samples) still learning, one per
//     subset of at most max_complexity actions, trained on the samples of
//     those `patience` steps (LocalModel::seed), scored leave-one-out on
//     them (score_seed_window; the paper evaluates on the last |D_test|
//     samples) and tested on the samples that follow. Models scored on
//     trial_samples samples without ever being valid and belonging to no
//     remembered structure are dropped first: a
//     link that needs more data than the seed window keeps learning for
//     trial_samples samples instead of being replaced every `patience`.
// Learning from scratch samples every pair of parts at every complexity up to
// max_complexity at construction; start_empty = true leaves the pool empty
// for an engineered start (add_model, then train with observe).
//
// Prediction: the poses of all parts relative to the root part, composing
// the predicted transforms along the tree's path from the root (a model of
// (i, j) is used as Z_ij from i and as Z_ij⁻¹ from j).
//
// Archive (save/load, core/archive.h, type "BodyScheme"): the settings,
// every local model (LocalModel's archive, with one copy of their shared
// settings), the structure in use, the remembered structures, the patience
// count and the recent samples new models are seeded from: a loaded body
// scheme observes, samples and predicts bit for bit as the saved one would
// have. Load checks every entry (ids in the pool, structures that are
// spanning trees of the pool's models, parts and actions in range, counts
// within the settings) and raises FormatError naming the file and the entry.
//
// Threading: none (observe and add_model change the model); the const
// methods may run concurrently with each other. The Python binding holds a
// per-object lock.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "myoctl/bodyscheme/local_model.h"
#include "myoctl/bodyscheme/spanning_tree.h"

namespace myoctl::bodyscheme {

struct BodySchemeConfig {
  static constexpr int kMaxParts = 1024;
  static constexpr int kMaxActions = LocalModel::kMaxActions;
  int n_parts = 2;                   // body parts = markers, 2..kMaxParts
  int n_actions = 1;                 // action signals, 1..kMaxActions
  int root = 0;                      // the part predictions are relative to
  int max_complexity = 1;            // most actions one local model depends on, 0..n_actions
  double complexity_penalty = 2.5;   // per action dependency, in cost units (>= 0); above 2 (a
                                     // valid model's largest cost) the layered search is optimal
  int patience = 15;                 // samples without a spanning tree before new models are sampled (>= 1)
  int trial_samples = 60;            // samples a new model may learn without being valid before it is dropped (>= 1)
  int memory = 8;                    // remembered structures (>= 1)
  bool score_seed_window = true;     // new models are scored leave-one-out on the samples they are
                                     // seeded from (LocalModel::seed), so a right one is valid at once;
                                     // false: only on the samples that follow
  bool patience_from_first_failure = true;  // patience counts from the first sample of the failing
                                            // run that made the structure invalid; false: from the
                                            // sample in which it turned invalid
  bool rival_recall = true;          // a remembered model that predicts a sample the structure's model
                                     // of the same parts mispredicts replaces it at once (above)
  int max_models = 4096;             // the pool never holds more (>= 1)
  bool start_empty = false;          // false: sample every pair and subset at construction
  LocalModelConfig local;

  // Throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

// What one observe() did.
struct ObserveReport {
  int models_updated = 0;      // local models that saw both their parts
  int outliers = 0;            // of those, samples flagged as outliers
  bool tree_found = false;     // a valid spanning tree exists after the sample
  int layer = -1;              // its highest complexity (-1 without a tree)
  int models_sampled = 0;      // new local models sampled after this sample
  int models_recalled = 0;     // remembered models that replaced a structure model (rival recall)
  int models_dropped = 0;
};

// A tree edge as the user sees it.
struct StructureEdge {
  int from = 0, to = 0;
  std::vector<int> actions;
  int model = -1;  // id of the local model (stable for the model's life)
};

class BodyScheme {
 public:
  explicit BodyScheme(const BodySchemeConfig& config);

  const BodySchemeConfig& config() const { return config_; }

  // a: dim n_actions, finite. observed: n_parts entries, nullopt for a part
  // not seen; each seen pose a proper rigid transform (check_pose).
  ObserveReport observe(const VectorRef& a, const std::vector<std::optional<Pose>>& observed);

  // Adds a local model of parts (from, to) on the given actions (engineered
  // structures, tests); returns its id. Same checks as LocalModel.
  int add_model(int from, int to, std::vector<int> actions);

  // An engineered structure: the models `ids` (in the pool, spanning every
  // part as a tree) become the structure in use and are remembered, whether
  // or not they are valid yet. Throws std::invalid_argument naming the
  // first bad id, or if they are not a spanning tree.
  void set_structure(const std::vector<int>& ids);

  int n_models() const { return static_cast<int>(pool_.size()); }
  // The ids of the pool's models, oldest first (ids are never reused, so a
  // dropped model leaves a gap).
  std::vector<int> model_ids() const;
  const LocalModel& model(int id) const;
  // The tree in use: the last valid spanning tree found (empty before any).
  std::vector<StructureEdge> structure() const;
  bool has_structure() const { return !tree_.empty() || config_.n_parts == 1; }
  // Whether the structure in use was valid at the last sample.
  bool structure_valid() const { return structure_valid_; }
  // Samples counted toward patience (with patience_from_first_failure,
  // including the failing ones before the structure turned invalid).
  int samples_without_tree() const { return without_tree_; }
  int n_remembered() const { return static_cast<int>(memory_.size()); }

  // Poses of every part relative to the root at actions a (dim n_actions),
  // through the structure in use. StateError without a structure.
  std::vector<Pose> predict(const VectorRef& a) const;

  // Eq. 10: actions that bring part `part`'s origin to `target` (in the root
  // frame) through the learned forward model f: descent on ½‖f(a) − target‖²
  // from a0 along the damped Gauss–Newton direction (JᵀJ + λ²I)⁻¹ Jᵀ r, with
  // J = ∂f/∂a by central differences (h = 1e-4 rad), λ = 1e-3 m/rad, a
  // backtracking line search, and a kept within [lower, upper]. Stops at
  // ‖f(a) − target‖ <= tolerance (m), when no step improves, or after
  // max_iterations.
  struct ReachResult {
    Vector actions;
    double predicted_error = 0.0;  // ‖f(a) − target‖, m
    int iterations = 0;
  };
  ReachResult reach(int part, const Eigen::Vector3d& target, const VectorRef& a0, const VectorRef& lower,
                    const VectorRef& upper, int max_iterations = 200, double tolerance = 1e-5) const;
  // The same from each row of `starts` (k×n_actions, k >= 1): the result of
  // the lowest predicted error (the descent is local; an arm's targets can
  // need another elbow or wrist configuration than the first start's).
  // iterations is the sum over the starts.
  ReachResult reach_from(int part, const Eigen::Vector3d& target, const MatrixRef& starts, const VectorRef& lower,
                         const VectorRef& upper, int max_iterations = 200, double tolerance = 1e-5) const;

  void save(const std::string& path) const;
  static std::unique_ptr<BodyScheme> load(const std::string& path);

 private:
  struct Entry {
    int id;
    std::unique_ptr<LocalModel> model;
    // The sample index (samples_) that began the model's current failing
    // run: scored samples beyond a threshold, ended by change_samples
    // scored samples in a row within them (within_run counts those); -1
    // when there is none.
    long long failing_since = -1;
    int within_run = 0;
  };
  void sample_all();
  // Rival recall, before the models learn the sample: the structure models
  // to supersede, each with the pool index of the rival to recall.
  std::vector<std::pair<std::size_t, std::size_t>> find_rivals(const VectorRef& a,
                                                               const std::vector<std::optional<Pose>>& observed) const;
  int sample_across_components();
  bool remembered(int id) const;
  // Puts `tree` (sorted model ids) first in the memory, dropping the oldest beyond `memory`.
  void remember(const std::vector<int>& tree);
  const LocalModel* find(int id) const;
  // Why the models `ids` are not a structure (an id not in the pool, or not
  // a spanning tree of the parts), or nullopt if they are one.
  std::optional<std::string> tree_problem(const std::vector<int>& ids) const;

  BodySchemeConfig config_;
  std::vector<Entry> pool_;
  int next_id_ = 0;
  std::vector<int> tree_;  // model ids of the structure in use
  bool structure_valid_ = false;
  std::deque<std::vector<int>> memory_;  // remembered trees (model ids), newest first
  int without_tree_ = 0;
  long long samples_ = 0;  // samples observed
  // The last `patience` samples: the training data of newly sampled models
  // (sampled when without_tree_ >= patience, so all of them are samples
  // without a valid structure).
  struct Sample {
    Vector a;
    std::vector<std::optional<Pose>> observed;
  };
  std::deque<Sample> recent_;
};

}  // namespace myoctl::bodyscheme
