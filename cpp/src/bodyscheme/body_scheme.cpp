#include "myoctl/bodyscheme/body_scheme.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "myoctl/core/errors.h"
#include "union_find.h"

namespace myoctl::bodyscheme {
namespace {

constexpr const char* kArchiveType = "BodyScheme";
// 2: LocalModelConfig::learn_beyond_thresholds (local_model.cpp). 3:
// LocalModelConfig::drop_contradicted.
constexpr std::uint32_t kArchiveVersion = 3;
constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();

Vector integers(const std::vector<int>& v) {
  Vector out(static_cast<Index>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) out(static_cast<Index>(k)) = v[k];
  return out;
}

// The subsets of {0..n-1} of size <= k, smallest first, each sorted; at
// most `limit` of them (C(n, k) explodes long before the pool would take them).
std::vector<std::vector<int>> subsets_up_to(int n, int k, int limit) {
  std::vector<std::vector<int>> out{{}};
  for (int size = 1; size <= k && static_cast<int>(out.size()) < limit; ++size) {
    std::vector<int> idx(size);
    std::iota(idx.begin(), idx.end(), 0);
    while (static_cast<int>(out.size()) < limit) {
      out.push_back(idx);
      int i = size - 1;
      while (i >= 0 && idx[i] == n - size + i) --i;
      if (i < 0) break;
      ++idx[i];
      for (int j = i + 1; j < size; ++j) idx[j] = idx[j - 1] + 1;
    }
  }
  return out;
}

}  // namespace

void BodySchemeConfig::validate() const {
  check_in_range("n_parts", n_parts, 2, kMaxParts);
  check_in_range("n_actions", n_actions, 1, kMaxActions);
  check_in_range("root", root, 0, n_parts - 1);
  check_in_range("max_complexity", max_complexity, 0, n_actions);
  check_non_negative("complexity_penalty", complexity_penalty);
  check_at_least("patience", patience, 1);
  check_at_least("trial_samples", trial_samples, 1);
  check_at_least("memory", memory, 1);
  check_at_least("max_models", max_models, 1);
  local.validate();
}

BodyScheme::BodyScheme(const BodySchemeConfig& config) : config_(config) {
  config_.validate();
  if (!config_.start_empty) sample_all();
}

int BodyScheme::add_model(int from, int to, std::vector<int> actions) {
  if (from < 0 || from >= config_.n_parts) {
    throw_argument_error("from", "part " + std::to_string(from) + " out of range [0, " +
                                     std::to_string(config_.n_parts) + ")");
  }
  if (to < 0 || to >= config_.n_parts) {
    throw_argument_error("to", "part " + std::to_string(to) + " out of range [0, " +
                                   std::to_string(config_.n_parts) + ")");
  }
  if (static_cast<int>(pool_.size()) >= config_.max_models) {
    throw std::runtime_error("BodyScheme::add_model: the pool is full (max_models = " +
                             std::to_string(config_.max_models) + ")");
  }
  if (static_cast<int>(actions.size()) > config_.n_actions) {
    throw_argument_error("actions", "more indices than n_actions");
  }
  auto m = std::make_unique<LocalModel>(from, to, std::move(actions), config_.n_actions, config_.local);
  pool_.push_back({next_id_, std::move(m)});
  return next_id_++;
}

void BodyScheme::sample_all() {
  const auto subsets = subsets_up_to(config_.n_actions, config_.max_complexity, config_.max_models);
  for (int i = 0; i < config_.n_parts; ++i) {
    for (int j = i + 1; j < config_.n_parts; ++j) {
      for (const auto& s : subsets) {
        if (static_cast<int>(pool_.size()) >= config_.max_models) return;
        add_model(i, j, s);
      }
    }
  }
}

std::vector<int> BodyScheme::model_ids() const {
  std::vector<int> ids;
  for (const Entry& e : pool_) ids.push_back(e.id);
  return ids;
}

const LocalModel* BodyScheme::find(int id) const {
  for (const Entry& e : pool_) {
    if (e.id == id) return e.model.get();
  }
  return nullptr;
}

const LocalModel& BodyScheme::model(int id) const {
  const LocalModel* m = find(id);
  if (m == nullptr) throw_argument_error("id", "no local model " + std::to_string(id) + " in the pool");
  return *m;
}

bool BodyScheme::remembered(int id) const {
  for (const auto& tree : memory_) {
    if (std::find(tree.begin(), tree.end(), id) != tree.end()) return true;
  }
  return false;
}

ObserveReport BodyScheme::observe(const VectorRef& a, const std::vector<std::optional<Pose>>& observed) {
  check_size("a", a.size(), config_.n_actions);
  check_finite("a", a);
  check_size("observed", static_cast<Index>(observed.size()), config_.n_parts);
  for (std::size_t i = 0; i < observed.size(); ++i) {
    if (observed[i]) check_pose(("observed[" + std::to_string(i) + "]").c_str(), *observed[i]);
  }

  ObserveReport report;
  const long long t = samples_++;
  const auto rivals = find_rivals(a, observed);
  for (const auto& [in_use, rival] : rivals) pool_[in_use].model->supersede();
  for (Entry& e : pool_) {
    const auto& yi = observed[e.model->from()];
    const auto& yj = observed[e.model->to()];
    if (!yi || !yj) continue;
    ++report.models_updated;
    const auto scored = e.model->add(a, relative_transform(*yi, *yj));
    if (!scored) continue;
    if (scored->outlier) ++report.outliers;
    // A failing run ends with as many samples in a row within the
    // thresholds as would recall a frozen model: a blocked joint near its
    // commanded angle gives a within sample by chance now and then. It ends
    // too at a sample within them while the model is still valid: the
    // failures before were isolated (a flipped tag, a wrong detection) and
    // did not change the body, so the samples before this one must not
    // start the window new models are seeded from (mixed in, they kept a
    // bent link's new models invalid for up to 75 samples).
    if (e.model->within_thresholds(*scored)) {
      e.within_run = std::min(e.within_run + 1, config_.local.change_samples);  // bounded: it never wraps
      if (e.within_run >= config_.local.change_samples || e.model->valid()) e.failing_since = -1;
    } else {
      e.within_run = 0;
      if (e.failing_since < 0) e.failing_since = t;
    }
  }
  for (const auto& [in_use, rival] : rivals) {
    // Two structure edges may share a rival only if they join the same parts (never in a tree).
    if (!pool_[rival].model->valid()) pool_[rival].model->recall();
    ++report.models_recalled;
  }
  recent_.push_back({a, observed});
  if (static_cast<int>(recent_.size()) > config_.patience) recent_.pop_front();

  std::vector<TreeEdge> edges;
  std::vector<int> ids;
  for (const Entry& e : pool_) {
    if (!e.model->valid()) continue;
    edges.push_back({e.model->from(), e.model->to(), remembered(e.id) ? 0 : e.model->complexity(), e.model->cost()});
    ids.push_back(e.id);
  }
  const auto found = layered_spanning_tree(config_.n_parts, edges, config_.complexity_penalty);
  if (found) {
    std::vector<int> tree;
    for (int k : found->edges) tree.push_back(ids[k]);
    std::sort(tree.begin(), tree.end());
    tree_ = tree;
    structure_valid_ = true;
    without_tree_ = 0;
    report.tree_found = true;
    // found->layer counts relative complexity; the report gives the models' own.
    report.layer = 0;
    for (int k : found->edges) report.layer = std::max(report.layer, model(ids[k]).complexity());
    remember(tree);
    return report;
  }
  if (structure_valid_ && config_.patience_from_first_failure) {
    // The structure turned invalid in this sample; the body changed at the
    // first sample of the failing run of one of its models that are invalid
    // now (a valid one's run, if any, did not make the change; bounded by
    // the samples kept: sampling needs them).
    long long first = t;
    for (int id : tree_) {
      for (const Entry& e : pool_) {
        if (e.id == id && e.failing_since >= 0 && !e.model->valid()) first = std::min(first, e.failing_since);
      }
    }
    without_tree_ = static_cast<int>(std::min<long long>(t - first, static_cast<long long>(recent_.size()) - 1));
  }
  structure_valid_ = false;
  // Sampling is adaptation to a changed body: before the first structure
  // the initial pool keeps learning.
  if (!tree_.empty() && ++without_tree_ >= config_.patience) {
    // Models scored on trial_samples samples that were never valid have had
    // their chance; younger ones keep theirs.
    const std::size_t before = pool_.size();
    pool_.erase(std::remove_if(pool_.begin(), pool_.end(),
                               [&](const Entry& e) {
                                 return !e.model->established() && !remembered(e.id) &&
                                        e.model->n_scored() >= config_.trial_samples;
                               }),
                pool_.end());
    report.models_dropped = static_cast<int>(before - pool_.size());
    report.models_sampled = sample_across_components();
    without_tree_ = 0;
    // The next round, if one is needed, learns from the samples after this one.
    recent_.clear();
  }
  return report;
}

std::vector<std::pair<std::size_t, std::size_t>> BodyScheme::find_rivals(
    const VectorRef& a, const std::vector<std::optional<Pose>>& observed) const {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (!config_.rival_recall) return out;
  const auto index_of = [&](int id) {
    return static_cast<std::size_t>(
        std::find_if(pool_.begin(), pool_.end(), [&](const Entry& e) { return e.id == id; }) - pool_.begin());
  };
  for (int id : tree_) {
    const std::size_t k = index_of(id);
    const LocalModel& m = *pool_[k].model;
    const auto& yi = observed[m.from()];
    const auto& yj = observed[m.to()];
    if (!yi || !yj || !m.trained() || !m.established()) continue;
    // The remembered frozen models of the same parts (usually none: then
    // nothing is predicted here, add() scores the sample once).
    std::vector<std::size_t> candidates;
    for (std::size_t r = 0; r < pool_.size(); ++r) {
      const LocalModel& rival = *pool_[r].model;
      if (r != k && rival.from() == m.from() && rival.to() == m.to() && rival.trained() && rival.established() &&
          !rival.valid() && remembered(pool_[r].id)) {
        candidates.push_back(r);
      }
    }
    if (candidates.empty()) continue;
    const Pose z = relative_transform(*yi, *yj);
    if (m.within_thresholds(m.score(a, z))) continue;
    // The one that predicts the sample best, if any predicts it within the thresholds.
    std::size_t best = pool_.size();
    double best_error = 0.0;
    for (const std::size_t r : candidates) {
      const LocalModel& rival = *pool_[r].model;
      const SampleError s = rival.score(a, z);
      const double error = rival.config().relative_error(s.error);
      if (rival.within_thresholds(s) && (best == pool_.size() || error < best_error)) {
        best = r;
        best_error = error;
      }
    }
    if (best < pool_.size()) out.emplace_back(k, best);
  }
  return out;
}

int BodyScheme::sample_across_components() {
  detail::UnionFind parts(config_.n_parts);
  for (const Entry& e : pool_) {
    if (e.model->valid()) parts.unite(e.model->from(), e.model->to());
  }
  const auto subsets = subsets_up_to(config_.n_actions, config_.max_complexity, config_.max_models);
  // A pair that still has a young model (never valid, scored on fewer than
  // trial_samples samples) is waiting for it, not for a new one.
  const auto has_young_model = [&](int i, int j) {
    return std::any_of(pool_.begin(), pool_.end(), [&](const Entry& e) {
      return e.model->from() == i && e.model->to() == j && !e.model->established() &&
             e.model->n_scored() < config_.trial_samples;
    });
  };
  int sampled = 0;
  for (int i = 0; i < config_.n_parts; ++i) {
    for (int j = i + 1; j < config_.n_parts; ++j) {
      if (parts.find(i) == parts.find(j) || has_young_model(i, j)) continue;
      std::vector<std::pair<Vector, Pose>> seen;
      for (const Sample& r : recent_) {
        if (r.observed[i] && r.observed[j]) seen.emplace_back(r.a, relative_transform(*r.observed[i], *r.observed[j]));
      }
      for (const auto& s : subsets) {
        if (static_cast<int>(pool_.size()) >= config_.max_models) return sampled;
        add_model(i, j, s);
        pool_.back().model->seed(seen, config_.score_seed_window);
        ++sampled;
      }
    }
  }
  return sampled;
}

std::optional<std::string> BodyScheme::tree_problem(const std::vector<int>& ids) const {
  std::vector<TreeEdge> edges;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const LocalModel* m = find(ids[k]);
    if (m == nullptr) return "ids[" + std::to_string(k) + "]: no local model " + std::to_string(ids[k]);
    edges.push_back({m->from(), m->to(), 0, 0.0});
  }
  const auto tree = minimum_spanning_tree(config_.n_parts, edges, 0.0);
  if (!tree || tree->size() != ids.size()) {
    return "ids: the models do not form a spanning tree of the " + std::to_string(config_.n_parts) + " parts";
  }
  return std::nullopt;
}

void BodyScheme::set_structure(const std::vector<int>& ids) {
  if (const auto problem = tree_problem(ids)) throw std::invalid_argument(*problem);
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  tree_ = sorted;
  structure_valid_ = std::all_of(ids.begin(), ids.end(), [&](int id) { return find(id)->valid(); });
  remember(sorted);
}

void BodyScheme::remember(const std::vector<int>& tree) {
  const auto it = std::find(memory_.begin(), memory_.end(), tree);
  if (it != memory_.end()) memory_.erase(it);
  memory_.push_front(tree);
  if (static_cast<int>(memory_.size()) > config_.memory) memory_.pop_back();
}

std::vector<StructureEdge> BodyScheme::structure() const {
  std::vector<StructureEdge> out;
  for (int id : tree_) {
    const LocalModel& m = model(id);
    out.push_back({m.from(), m.to(), m.actions(), id});
  }
  return out;
}

std::vector<Pose> BodyScheme::predict(const VectorRef& a) const {
  check_size("a", a.size(), config_.n_actions);
  check_finite("a", a);
  if (tree_.empty()) throw StateError("BodyScheme::predict: no structure has been found yet");
  std::vector<std::optional<Pose>> pose(config_.n_parts);
  pose[config_.root] = Pose{};
  // A tree of n parts: n - 1 passes over its edges place every part.
  for (int pass = 0; pass + 1 < config_.n_parts; ++pass) {
    for (int id : tree_) {
      const LocalModel& m = model(id);
      if (pose[m.from()] && !pose[m.to()]) {
        pose[m.to()] = *pose[m.from()] * m.predict(a);
      } else if (pose[m.to()] && !pose[m.from()]) {
        pose[m.from()] = *pose[m.to()] * m.predict(a).inverse();
      }
    }
  }
  std::vector<Pose> out;
  for (const auto& p : pose) out.push_back(p.value());
  return out;
}

BodyScheme::ReachResult BodyScheme::reach(int part, const Eigen::Vector3d& target, const VectorRef& a0,
                                          const VectorRef& lower, const VectorRef& upper, int max_iterations,
                                          double tolerance) const {
  check_in_range("part", part, 0, config_.n_parts - 1);
  check_finite("target", target);
  const Index n = config_.n_actions;
  check_size("a0", a0.size(), n);
  check_size("lower", lower.size(), n);
  check_size("upper", upper.size(), n);
  check_finite("a0", a0);
  check_finite("lower", lower);
  check_finite("upper", upper);
  for (Index k = 0; k < n; ++k) {
    if (!(lower(k) <= upper(k))) throw_argument_error("upper", "below lower at " + std::to_string(k));
  }
  check_at_least("max_iterations", max_iterations, 0);
  check_positive("tolerance", tolerance);

  const auto position = [&](const Vector& a) { return predict(a)[part].position; };
  Vector a = a0.cwiseMax(lower).cwiseMin(upper);
  Eigen::Vector3d r = position(a) - target;
  ReachResult out;
  const double h = 1e-4;        // rad, the finite-difference step
  const double damping = 1e-3;  // m per rad, keeps the step bounded near singular poses
  for (; out.iterations < max_iterations && r.norm() > tolerance; ++out.iterations) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, n);
    for (Index k = 0; k < n; ++k) {
      Vector ap = a, am = a;
      ap(k) += h;
      am(k) -= h;
      J.col(k) = (position(ap) - position(am)) / (2 * h);
    }
    // The damped Gauss–Newton direction (JᵀJ + λ²I)⁻¹ Jᵀ r: the gradient
    // Jᵀ r of ½‖r‖² rescaled by the local curvature, which steepest descent
    // lacks (it zigzags along the arm's badly scaled directions).
    const Vector g = J.transpose() * r;
    if (g.norm() < 1e-12) break;
    const Matrix H = J.transpose() * J + damping * damping * Matrix::Identity(n, n);
    const Vector direction = H.ldlt().solve(g);
    double step = 1.0;
    bool improved = false;
    for (int k = 0; k < 30 && !improved; ++k, step *= 0.5) {
      const Vector trial = (a - step * direction).cwiseMax(lower).cwiseMin(upper);
      const Eigen::Vector3d rt = position(trial) - target;
      if (rt.squaredNorm() < r.squaredNorm()) {
        a = trial;
        r = rt;
        improved = true;
      }
    }
    if (!improved) break;
  }
  out.actions = a;
  out.predicted_error = r.norm();
  return out;
}

BodyScheme::ReachResult BodyScheme::reach_from(int part, const Eigen::Vector3d& target, const MatrixRef& starts,
                                               const VectorRef& lower, const VectorRef& upper, int max_iterations,
                                               double tolerance) const {
  check_shape("starts", starts, -1, config_.n_actions);
  check_at_least("starts (rows)", starts.rows(), 1);
  ReachResult best;
  int iterations = 0;
  for (Index k = 0; k < starts.rows(); ++k) {
    ReachResult r = reach(part, target, starts.row(k).transpose(), lower, upper, max_iterations, tolerance);
    iterations += r.iterations;
    if (k == 0 || r.predicted_error < best.predicted_error) best = std::move(r);
  }
  best.iterations = iterations;
  return best;
}

void BodyScheme::save(const std::string& path) const {
  ArchiveWriter w(kArchiveType, kArchiveVersion);
  const BodySchemeConfig& c = config_;
  w.put("n_parts", static_cast<std::int64_t>(c.n_parts));
  w.put("n_actions", static_cast<std::int64_t>(c.n_actions));
  w.put("root", static_cast<std::int64_t>(c.root));
  w.put("max_complexity", static_cast<std::int64_t>(c.max_complexity));
  w.put("complexity_penalty", c.complexity_penalty);
  w.put("patience", static_cast<std::int64_t>(c.patience));
  w.put("trial_samples", static_cast<std::int64_t>(c.trial_samples));
  w.put("memory", static_cast<std::int64_t>(c.memory));
  w.put("score_seed_window", static_cast<std::int64_t>(c.score_seed_window));
  w.put("patience_from_first_failure", static_cast<std::int64_t>(c.patience_from_first_failure));
  w.put("rival_recall", static_cast<std::int64_t>(c.rival_recall));
  w.put("max_models", static_cast<std::int64_t>(c.max_models));
  w.put("start_empty", static_cast<std::int64_t>(c.start_empty));
  c.local.save_to(w, "local.");

  w.put("n_models", static_cast<std::int64_t>(pool_.size()));
  for (std::size_t k = 0; k < pool_.size(); ++k) {
    const std::string prefix = "model." + std::to_string(k) + ".";
    const Entry& e = pool_[k];
    w.put(prefix + "id", static_cast<std::int64_t>(e.id));
    w.put(prefix + "failing_since", static_cast<std::int64_t>(e.failing_since));
    w.put(prefix + "within_run", static_cast<std::int64_t>(e.within_run));
    e.model->save_to(w, prefix);
  }
  w.put("next_id", static_cast<std::int64_t>(next_id_));
  w.put("tree", integers(tree_));
  w.put("structure_valid", static_cast<std::int64_t>(structure_valid_));
  w.put("n_memory", static_cast<std::int64_t>(memory_.size()));
  for (std::size_t k = 0; k < memory_.size(); ++k) w.put("memory." + std::to_string(k), integers(memory_[k]));
  w.put("without_tree", static_cast<std::int64_t>(without_tree_));
  w.put("samples", static_cast<std::int64_t>(samples_));

  // The recent samples: one row of actions per sample, one row of pose
  // components per sample and part (zeros where the part was not seen).
  const Index n = static_cast<Index>(recent_.size()), parts = c.n_parts;
  Matrix actions(n, c.n_actions), poses(n * parts, 12);
  Vector seen(n * parts);
  for (Index i = 0; i < n; ++i) {
    const Sample& r = recent_[static_cast<std::size_t>(i)];
    actions.row(i) = r.a.transpose();
    for (Index p = 0; p < parts; ++p) {
      const auto& y = r.observed[static_cast<std::size_t>(p)];
      seen(i * parts + p) = y ? 1.0 : 0.0;
      poses.row(i * parts + p).setZero();
      if (y) poses.row(i * parts + p) = to_components(*y).transpose();
    }
  }
  w.put("recent_actions", actions);
  w.put("recent_seen", seen);
  w.put("recent_poses", poses);
  w.save(path);
}

std::unique_ptr<BodyScheme> BodyScheme::load(const std::string& path) {
  const ArchiveReader r(path, kArchiveType, kArchiveVersion);
  BodySchemeConfig c;
  c.n_parts = static_cast<int>(r.get_int("n_parts", 2, BodySchemeConfig::kMaxParts));
  c.n_actions = static_cast<int>(r.get_int("n_actions", 1, BodySchemeConfig::kMaxActions));
  c.root = static_cast<int>(r.get_int("root", 0, c.n_parts - 1));
  c.max_complexity = static_cast<int>(r.get_int("max_complexity", 0, c.n_actions));
  c.complexity_penalty = r.get_double("complexity_penalty", 0.0, kMaxFinite);
  c.patience = static_cast<int>(r.get_int("patience", 1, kMaxInt));
  c.trial_samples = static_cast<int>(r.get_int("trial_samples", 1, kMaxInt));
  c.memory = static_cast<int>(r.get_int("memory", 1, kMaxInt));
  c.score_seed_window = r.get_bool("score_seed_window");
  c.patience_from_first_failure = r.get_bool("patience_from_first_failure");
  c.rival_recall = r.get_bool("rival_recall");
  c.max_models = static_cast<int>(r.get_int("max_models", 1, kMaxInt));
  c.start_empty = r.get_bool("start_empty");
  c.local = LocalModelConfig::load_from(r, "local.");

  const Index n_models = r.get_int("n_models", 0, c.max_models);
  const Index n_recent = r.get_matrix("recent_actions", -1, c.n_actions).rows();
  if (n_recent > c.patience) r.fail("entry 'recent_actions': more samples than patience");
  // What the models and the recent samples hold; the entries bound the
  // file, the settings the windows.
  const double window = static_cast<double>(c.local.train_window);
  r.check_allocation("BodyScheme", static_cast<double>(n_models) * (window * (c.max_complexity + 12.0) + 2.0 * window * window) +
                                       static_cast<double>(n_recent) * c.n_parts * 13.0);
  // Constructed empty (nothing sampled), then filled from the archive.
  auto scheme = r.construct("BodyScheme", [&] {
    BodySchemeConfig empty = c;
    empty.start_empty = true;
    return std::make_unique<BodyScheme>(empty);
  });
  scheme->config_.start_empty = c.start_empty;

  scheme->samples_ = r.get_int("samples", 0, kMaxArchivedCount);
  scheme->next_id_ = static_cast<int>(r.get_int("next_id", 0, kMaxInt));
  for (Index k = 0; k < n_models; ++k) {
    const std::string prefix = "model." + std::to_string(k) + ".";
    Entry e;
    // Ids are handed out in increasing order and never reused.
    const int lowest = scheme->pool_.empty() ? 0 : scheme->pool_.back().id + 1;
    e.id = static_cast<int>(r.get_int(prefix + "id", lowest, static_cast<std::int64_t>(scheme->next_id_) - 1));
    e.failing_since = r.get_int(prefix + "failing_since", -1, scheme->samples_ - 1);
    e.within_run = static_cast<int>(r.get_int(prefix + "within_run", 0, c.local.change_samples));
    e.model = LocalModel::load_from(r, prefix, c.local);
    if (e.model->n_actions() != c.n_actions) r.fail("entry '" + prefix + "n_actions': not the scheme's n_actions");
    if (e.model->complexity() > c.max_complexity && !c.start_empty) {
      // add_model accepts any complexity for an engineered pool; a sampled pool never exceeds max_complexity.
      r.fail("entry '" + prefix + "actions': more than max_complexity");
    }
    if (e.model->from() >= c.n_parts || e.model->to() >= c.n_parts) {
      r.fail("entry '" + prefix + "from' / 'to': a part out of range [0, n_parts)");
    }
    scheme->pool_.push_back(std::move(e));
  }

  const auto read_tree = [&](const std::string& key) {
    const Index size = r.get_vector(key, -1).size();
    const std::vector<std::int64_t> stored = r.get_integers(key, size, 0, kMaxInt);
    std::vector<int> ids(stored.begin(), stored.end());
    if (!std::is_sorted(ids.begin(), ids.end())) r.fail("entry '" + key + "': ids not sorted");
    if (const auto problem = scheme->tree_problem(ids)) r.fail("entry '" + key + "': " + *problem);
    return ids;
  };
  if (r.get_vector("tree", -1).size() > 0) scheme->tree_ = read_tree("tree");
  scheme->structure_valid_ = r.get_bool("structure_valid");
  if (scheme->structure_valid_ && scheme->tree_.empty()) r.fail("entry 'structure_valid': set without a structure");
  const Index n_memory = r.get_int("n_memory", 0, c.memory);
  for (Index k = 0; k < n_memory; ++k) scheme->memory_.push_back(read_tree("memory." + std::to_string(k)));
  scheme->without_tree_ = static_cast<int>(r.get_int("without_tree", 0, c.patience - 1));

  const Index parts = c.n_parts;
  const Matrix actions = r.get_matrix("recent_actions", n_recent, c.n_actions);
  const std::vector<std::int64_t> seen = r.get_integers("recent_seen", n_recent * parts, 0, 1);
  const Matrix poses = r.get_matrix("recent_poses", n_recent * parts, 12);
  for (Index i = 0; i < n_recent; ++i) {
    Sample s{actions.row(i).transpose(), std::vector<std::optional<Pose>>(static_cast<std::size_t>(parts))};
    for (Index p = 0; p < parts; ++p) {
      const Index row = i * parts + p;
      if (seen[static_cast<std::size_t>(row)] == 0) continue;
      const Pose y = from_exact_components(poses.row(row).transpose());
      try {
        check_pose("pose", y);
      } catch (const std::invalid_argument& e) {
        r.fail("entry 'recent_poses': row " + std::to_string(row) + " is not a pose (" + e.what() + ")");
      }
      s.observed[static_cast<std::size_t>(p)] = y;
    }
    scheme->recent_.push_back(std::move(s));
  }
  return scheme;
}

}  // namespace myoctl::bodyscheme
