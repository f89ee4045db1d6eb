// myoctl._core.bodyscheme: local models of relative marker transforms, the
// spanning-tree structure search and the BodyScheme learner.
//
// Poses cross the boundary as vision.Pose (or a dict / tuple, pose_arg).
// LocalModel and BodyScheme are not thread-safe: every method holds the
// object's lock (bindings.h), releasing the GIL for observe and reach.
#include <pybind11/eigen.h>

#include <optional>
#include <string>

#include "bindings.h"
#include "myoctl/bodyscheme/body_scheme.h"
#include "myoctl/bodyscheme/local_model.h"
#include "myoctl/bodyscheme/rigid_transform.h"
#include "myoctl/bodyscheme/spanning_tree.h"
#include "myoctl/core/errors.h"

namespace myoctl::bindings {
namespace {

using namespace myoctl::bodyscheme;

py::object sample_error_object(const std::optional<SampleError>& s) {
  if (!s) return py::none();
  py::dict d;
  d["translation"] = s->error.translation;
  d["rotation"] = s->error.rotation;
  d["outlier"] = s->outlier;
  return std::move(d);
}

// observed: a sequence of n_parts entries, each None or a pose.
std::vector<std::optional<Pose>> observed_arg(const py::handle& obj) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj)) {
    throw std::invalid_argument("observed: expected a sequence with one pose or None per body part");
  }
  std::vector<std::optional<Pose>> out;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const py::object item = seq[i];
    if (item.is_none()) {
      out.emplace_back();
    } else {
      out.emplace_back(pose_arg(item, "observed[" + std::to_string(i) + "]"));
    }
  }
  return out;
}

std::vector<TreeEdge> edges_arg(const py::handle& obj) {
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj)) {
    throw std::invalid_argument("edges: expected a sequence of TreeEdge or (a, b, complexity, cost) tuples");
  }
  std::vector<TreeEdge> out;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const py::object item = seq[i];
    if (py::isinstance<TreeEdge>(item)) {
      out.push_back(item.cast<TreeEdge>());
      continue;
    }
    try {
      const py::tuple t = item.cast<py::tuple>();
      if (t.size() == 4) {
        out.push_back({t[0].cast<int>(), t[1].cast<int>(), t[2].cast<int>(), t[3].cast<double>()});
        continue;
      }
    } catch (const py::cast_error&) {
    }
    throw std::invalid_argument("edges[" + std::to_string(i) + "]: expected a TreeEdge or an (a, b, complexity, cost) tuple");
  }
  return out;
}

void bind_configs(py::module_& m) {
  py::class_<LocalModelConfig>(m, "LocalModelConfig", "Settings of a LocalModel (local_model.h).")
      .def(py::init<>())
      .def_readwrite("sigma_translation", &LocalModelConfig::sigma_translation,
                     "m, > 0: RMS translational noise of an observed relative transform (threshold 3 sigma)")
      .def_readwrite("sigma_rotation", &LocalModelConfig::sigma_rotation,
                     "rad, > 0: RMS rotational noise of an observed relative transform (threshold 3 sigma)")
      .def_readwrite("lengthscale", &LocalModelConfig::lengthscale, "rad, > 0: SE lengthscale on every action")
      .def_readwrite("train_window", &LocalModelConfig::train_window, "samples, >= 1 (the paper's 30)")
      .def_readwrite("test_window", &LocalModelConfig::test_window, "samples, >= 1 (the paper's |D_test| = 15)")
      .def_readwrite("min_test", &LocalModelConfig::min_test, "test samples before a model can be valid, 1..test_window")
      .def_readwrite("outlier_factor", &LocalModelConfig::outlier_factor, "outlier gate in thresholds, >= 1")
      .def_readwrite("min_inlier_fraction", &LocalModelConfig::min_inlier_fraction, "of the test window, in (0, 1]")
      .def_readwrite("change_samples", &LocalModelConfig::change_samples,
                     ">= 1: this many samples in a row beyond the thresholds make a model invalid at once")
      .def_readwrite("learn_beyond_thresholds", &LocalModelConfig::learn_beyond_thresholds,
                     "whether an established valid model learns a sample it mispredicts beyond a threshold")
      .def_readwrite("drop_contradicted", &LocalModelConfig::drop_contradicted,
                     "whether a young model that mispredicts drops the training sample the others contradict most")
      .def_property_readonly("threshold_translation", &LocalModelConfig::threshold_translation, "3 sigma_translation, m")
      .def_property_readonly("threshold_rotation", &LocalModelConfig::threshold_rotation, "3 sigma_rotation, rad")
      .def("validate", &LocalModelConfig::validate, "ValueError naming the first field out of range.");

  py::class_<BodySchemeConfig>(m, "BodySchemeConfig", "Settings of a BodyScheme (body_scheme.h).")
      .def(py::init<>())
      .def_readwrite("n_parts", &BodySchemeConfig::n_parts, "body parts = markers, >= 2")
      .def_readwrite("n_actions", &BodySchemeConfig::n_actions, "action signals, >= 1")
      .def_readwrite("root", &BodySchemeConfig::root, "the part predictions are relative to")
      .def_readwrite("max_complexity", &BodySchemeConfig::max_complexity,
                     "most actions one local model depends on, 0..n_actions")
      .def_readwrite("complexity_penalty", &BodySchemeConfig::complexity_penalty,
                     ">= 0, per action dependency in cost units; above 2 the layered search is optimal")
      .def_readwrite("patience", &BodySchemeConfig::patience,
                     "samples without a spanning tree before new models are sampled, >= 1 (the paper's 15)")
      .def_readwrite("trial_samples", &BodySchemeConfig::trial_samples,
                     ">= 1: samples a new model may learn without being valid before it is dropped")
      .def_readwrite("memory", &BodySchemeConfig::memory, "remembered structures, >= 1")
      .def_readwrite("score_seed_window", &BodySchemeConfig::score_seed_window,
                     "True: new models are scored leave-one-out on the samples they are seeded from")
      .def_readwrite("patience_from_first_failure", &BodySchemeConfig::patience_from_first_failure,
                     "True: patience counts from the first sample of the failing run that made the "
                     "structure invalid; False: from the sample in which it turned invalid")
      .def_readwrite("rival_recall", &BodySchemeConfig::rival_recall,
                     "True: a remembered model that predicts a sample the structure's model of the same "
                     "parts mispredicts replaces it at once (body_scheme.h)")
      .def_readwrite("max_models", &BodySchemeConfig::max_models, "pool size limit, >= 1")
      .def_readwrite("start_empty", &BodySchemeConfig::start_empty,
                     "True: no models at construction (an engineered start with add_model)")
      .def_readwrite("local", &BodySchemeConfig::local, "LocalModelConfig of every local model")
      .def("validate", &BodySchemeConfig::validate, "ValueError naming the first field out of range.");
}

void bind_results(py::module_& m) {
  py::class_<TestError>(m, "TestError", "A local model's errors over its test window (inliers' means).")
      .def_readonly("translation", &TestError::translation, "m")
      .def_readonly("rotation", &TestError::rotation, "rad")
      .def_readonly("n", &TestError::n, "samples in the window")
      .def_readonly("inliers", &TestError::inliers)
      .def_property_readonly("inlier_fraction", &TestError::inlier_fraction);
  py::class_<ObserveReport>(m, "ObserveReport", "What one BodyScheme.observe did.")
      .def_readonly("models_updated", &ObserveReport::models_updated)
      .def_readonly("outliers", &ObserveReport::outliers)
      .def_readonly("tree_found", &ObserveReport::tree_found)
      .def_readonly("layer", &ObserveReport::layer, "highest complexity of the tree, -1 without one")
      .def_readonly("models_sampled", &ObserveReport::models_sampled)
      .def_readonly("models_recalled", &ObserveReport::models_recalled,
                    "remembered models that replaced a structure model (rival recall)")
      .def_readonly("models_dropped", &ObserveReport::models_dropped);
  py::class_<StructureEdge>(m, "StructureEdge", "One local model of the structure in use.")
      .def_readonly("from_part", &StructureEdge::from)
      .def_readonly("to_part", &StructureEdge::to)
      .def_readonly("actions", &StructureEdge::actions)
      .def_readonly("model", &StructureEdge::model, "the local model's id")
      .def("__repr__", [](const StructureEdge& e) {
        std::string a;
        for (int i : e.actions) a += (a.empty() ? "" : ", ") + std::to_string(i);
        return "StructureEdge(" + std::to_string(e.from) + " -> " + std::to_string(e.to) + ", actions=[" + a + "])";
      });
  py::class_<TreeEdge>(m, "TreeEdge", "A candidate edge of the structure search.")
      .def(py::init([](int a, int b, int complexity, double cost) { return TreeEdge{a, b, complexity, cost}; }),
           py::arg("a"), py::arg("b"), py::arg("complexity"), py::arg("cost"))
      .def_readonly("a", &TreeEdge::a)
      .def_readonly("b", &TreeEdge::b)
      .def_readonly("complexity", &TreeEdge::complexity)
      .def_readonly("cost", &TreeEdge::cost);
}

void bind_functions(py::module_& m) {
  m.def("relative_transform", [](const py::object& y_i, const py::object& y_j) {
    return relative_transform(pose_arg(y_i, "y_i"), pose_arg(y_j, "y_j"));
  }, py::arg("y_i"), py::arg("y_j"), "Z_ij = Y_i^-1 Y_j: marker j's pose in marker i's frame.");
  m.def("transform_error", [](const py::object& predicted, const py::object& observed) {
    const TransformError e = transform_error(pose_arg(predicted, "predicted"), pose_arg(observed, "observed"));
    return py::make_tuple(e.translation, e.rotation);
  }, py::arg("predicted"), py::arg("observed"), "(translational m, rotational rad) error, Eqs. 5-7.");
  m.def("nearest_rotation", [](const Eigen::Matrix3d& matrix) {
    check_finite("matrix", matrix);
    return Eigen::Matrix3d(nearest_rotation(matrix));
  }, py::arg("matrix"), "The rotation closest to a 3x3 matrix (polar decomposition, det +1).");
  m.def("minimum_spanning_tree", [](int n_parts, const py::object& edges, double penalty) -> py::object {
    const auto tree = minimum_spanning_tree(n_parts, edges_arg(edges), penalty);
    if (!tree) return py::none();
    return py::cast(*tree);
  }, py::arg("n_parts"), py::arg("edges"), py::arg("penalty"), R"doc(
Indices of the spanning tree of least total cost + penalty * complexity
(Kruskal), or None if the edges do not connect all parts.)doc");
  m.def("layered_spanning_tree", [](int n_parts, const py::object& edges, double penalty) -> py::object {
    const auto tree = layered_spanning_tree(n_parts, edges_arg(edges), penalty);
    if (!tree) return py::none();
    return py::make_tuple(tree->edges, tree->layer);
  }, py::arg("n_parts"), py::arg("edges"), py::arg("penalty"), R"doc(
The paper's layered search: (edge indices, layer) of the first layer of
complexity whose edges span every part, or None. Equals
minimum_spanning_tree when penalty exceeds the spread of the costs.)doc");
}

void bind_local_model(py::module_& m) {
  py::class_<LocalModel>(m, "LocalModel", R"doc(
A local model M(Z_ij | A_ij): the transform of part j in part i's frame as a
GP function of the actions A_ij (local_model.h). add() scores a sample
before learning it; flagged outliers (a flipped tag) are not learnt; an
established model that turns invalid is frozen.

Notes
-----
Threading: not thread-safe; calls on one object are serialised by its lock.
)doc")
      .def(py::init([](int from_part, int to_part, std::vector<int> actions, int n_actions,
                       const LocalModelConfig& config) {
             return LocalModel(from_part, to_part, std::move(actions), n_actions, config);
           }),
           py::arg("from_part"), py::arg("to_part"), py::arg("actions"), py::arg("n_actions"),
           py::arg("config") = LocalModelConfig())
      .def("add", [](LocalModel& self, const Vector& a, const py::object& z) {
             const Pose pose = pose_arg(z, "z");
             std::optional<SampleError> s;
             {
               ObjectLock<> lock(self);
               s = self.add(a, pose);
             }
             return sample_error_object(s);
           }, py::arg("a"), py::arg("z"),
           "Score then learn one sample; the score {'translation', 'rotation', 'outlier'} or None before training.")
      .def("predict", locked(&LocalModel::predict), py::arg("a"), "Predicted Z_ij (a Pose) at the actions a.")
      .def("error", [](const LocalModel& self, const Vector& a, const py::object& z) {
             const Pose pose = pose_arg(z, "z");
             TransformError e;
             {
               ObjectLock<> lock(self);  // releases the GIL: no Python object inside
               e = self.error(a, pose);
             }
             return py::make_tuple(e.translation, e.rotation);
           }, py::arg("a"), py::arg("z"), "(translational, rotational) error at a against z, without learning.")
      .def_property_readonly("from_part", locked(&LocalModel::from))
      .def_property_readonly("to_part", locked(&LocalModel::to))
      .def_property_readonly("actions", locked(&LocalModel::actions))
      .def_property_readonly("complexity", locked(&LocalModel::complexity))
      .def_property_readonly("trained", locked(&LocalModel::trained))
      .def_property_readonly("valid", locked(&LocalModel::valid))
      .def_property_readonly("established", locked(&LocalModel::established))
      .def_property_readonly("superseded", locked(&LocalModel::superseded),
                             "invalid until recalled: a rival predicted a sample it mispredicted")
      .def("supersede", locked(&LocalModel::supersede),
           "Mark an established model invalid (frozen) until it is recalled; RuntimeError if not established.")
      .def("recall", locked(&LocalModel::recall),
           "Make a frozen model whose last scored sample is within the thresholds valid again on that sample.")
      .def_property_readonly("n_train", locked(&LocalModel::n_train))
      .def_property_readonly("n_scored", locked(&LocalModel::n_scored), "samples scored since the model was made")
      .def_property_readonly("test_error", locked(&LocalModel::test_error))
      .def_property_readonly("cost", locked(&LocalModel::cost))
      .def_property_readonly("config", locked(&LocalModel::config), "a copy")
      .def("save", locked(&LocalModel::save), py::arg("path"),
           "Write the model to a checksummed archive (settings, windows, counters).")
      .def_static("load", &LocalModel::load, py::arg("path"),
                  "A model from an archive written by save(); ValueError if it is damaged.");
}

void bind_body_scheme(py::module_& m) {
  py::class_<BodyScheme>(m, "BodyScheme", R"doc(
A learned body scheme (body_scheme.h): local models between markers, the
best valid spanning tree as structure, prediction through it, reaching,
and life-long adaptation to a changed body.

observe(a, observed) takes the action vector and one pose (or None for a
marker not seen) per body part.

Notes
-----
Threading: not thread-safe; calls on one object are serialised by its lock
(observe and reach release the GIL).
)doc")
      .def(py::init<const BodySchemeConfig&>(), py::arg("config"))
      .def("observe", [](BodyScheme& self, const Vector& a, const py::object& observed) {
             const auto poses = observed_arg(observed);
             ObjectLock<> lock(self);
             return self.observe(a, poses);
           }, py::arg("a"), py::arg("observed"), "Learn one sample; an ObserveReport.")
      .def("add_model", locked(&BodyScheme::add_model), py::arg("from_part"), py::arg("to_part"), py::arg("actions"),
           "Add a local model (an engineered start); its id.")
      .def("set_structure", locked(&BodyScheme::set_structure), py::arg("ids"),
           "Use (and remember) the models `ids` as the structure: an engineered start. They must span every part.")
      .def("model", [](const BodyScheme& self, int id) {
             ObjectLock<> lock(self);
             return LocalModel(self.model(id));
           }, py::arg("id"), "A copy of local model `id`.")
      .def("structure", locked(&BodyScheme::structure), "The structure in use: a list of StructureEdge.")
      .def("predict", locked(&BodyScheme::predict), py::arg("a"),
           "Poses (list of Pose) of every part relative to the root at actions a.")
      .def("reach", [](const BodyScheme& self, int part, const Eigen::Vector3d& target, const Matrix& a0,
                       const Vector& lower, const Vector& upper, int max_iterations, double tolerance) {
             // a0: one start (n_actions,) or several (k, n_actions): numpy's 1-D array arrives as a column.
             const Matrix starts = (a0.cols() == 1 && a0.rows() == self.config().n_actions) ? Matrix(a0.transpose()) : a0;
             BodyScheme::ReachResult r;
             {
               ObjectLock<> lock(self);
               r = self.reach_from(part, target, starts, lower, upper, max_iterations, tolerance);
             }
             py::dict d;
             d["actions"] = r.actions;
             d["predicted_error"] = r.predicted_error;
             d["iterations"] = r.iterations;
             return d;
           }, py::arg("part"), py::arg("target"), py::arg("a0"), py::arg("lower"), py::arg("upper"),
           py::arg("max_iterations") = 200, py::arg("tolerance") = 1e-5, R"doc(
Actions bringing `part`'s origin to `target` (root frame, m) through the
learned model (Eq. 10, damped Gauss-Newton descent within [lower, upper])
from `a0`, one start (n_actions,) or several (k, n_actions), keeping the
lowest predicted error: {'actions', 'predicted_error' (m), 'iterations'}.)doc")
      .def_property_readonly("n_models", locked(&BodyScheme::n_models))
      .def("model_ids", locked(&BodyScheme::model_ids), "Ids of the pool's models, oldest first (gaps where dropped).")
      .def_property_readonly("has_structure", locked(&BodyScheme::has_structure))
      .def_property_readonly("structure_valid", locked(&BodyScheme::structure_valid))
      .def_property_readonly("samples_without_tree", locked(&BodyScheme::samples_without_tree))
      .def_property_readonly("n_remembered", locked(&BodyScheme::n_remembered))
      .def_property_readonly("config", locked(&BodyScheme::config), "a copy")
      .def("save", locked(&BodyScheme::save), py::arg("path"), R"doc(
Write the whole body scheme (settings, every local model, the structure, the
remembered structures and the recent samples) to a checksummed archive.)doc")
      .def_static("load", &BodyScheme::load, py::arg("path"), R"doc(
A body scheme from an archive written by save(): it goes on learning exactly
as the saved one would have. ValueError if the file is damaged or
inconsistent, OSError if it cannot be read.)doc");
}

}  // namespace

void bind_bodyscheme(py::module_& m) {
  bind_configs(m);
  bind_results(m);
  bind_functions(m);
  bind_local_model(m);
  bind_body_scheme(m);
}

}  // namespace myoctl::bindings
