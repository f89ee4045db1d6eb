#include <pybind11/functional.h>

#include <algorithm>
#include <new>
#include <optional>
#include <typeindex>
#include <unordered_map>

#include "bindings.h"
#include "myoctl/core/archive.h"
#include "myoctl/core/errors.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/stream_evaluation.h"
#include "myoctl/core/version.h"
#include "myoctl/core/warmup_tuned_regressor.h"

namespace myoctl::bindings {

namespace {

// The lock table of ObjectLock: object address -> its mutex while some call
// holds it. A weak entry expires when the last holder lets go, and the
// mutex's deleter then erases it (unless a new call has already replaced it).
struct LockTable {
  std::mutex mutex;  // guards `entries`; held only for the look-up, never while waiting for an object
  std::unordered_map<const void*, std::weak_ptr<std::mutex>> entries;
};

LockTable& lock_table() {
  static LockTable* table = new LockTable;  // never destroyed: locks may be released during interpreter exit
  return *table;
}

std::shared_ptr<std::mutex> object_mutex(const void* key) {
  LockTable& table = lock_table();
  std::lock_guard<std::mutex> guard(table.mutex);
  std::weak_ptr<std::mutex>& entry = table.entries[key];
  if (std::shared_ptr<std::mutex> existing = entry.lock()) return existing;
  std::shared_ptr<std::mutex> fresh(new std::mutex, [key](std::mutex* m) {
    delete m;
    LockTable& t = lock_table();
    std::lock_guard<std::mutex> g(t.mutex);
    auto it = t.entries.find(key);
    if (it != t.entries.end() && it->second.expired()) t.entries.erase(it);
  });
  entry = fresh;
  return fresh;
}

}  // namespace

std::vector<std::shared_ptr<std::mutex>> lock_objects(std::vector<const void*> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::shared_ptr<std::mutex>> held;
  held.reserve(keys.size());
  try {
    for (const void* key : keys) {
      std::shared_ptr<std::mutex> m = object_mutex(key);
      m->lock();
      held.push_back(std::move(m));
    }
  } catch (...) {
    unlock_objects(held);
    throw;
  }
  return held;
}

void unlock_objects(const std::vector<std::shared_ptr<std::mutex>>& held) {
  for (auto it = held.rbegin(); it != held.rend(); ++it) (*it)->unlock();
}

RegressorOptions options_from_kwargs(const std::string& model, const py::kwargs& kwargs) {
  RegressorOptions options;
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::cast<std::string>(key);
    const std::string where = model + ": option '" + name + "'";
    if (PyBool_Check(value.ptr())) {
      options[name] = value.cast<bool>();
    } else if (py::isinstance<py::array>(value) || PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())) {
      // A list of reals: a 1-D sequence or array of real numbers.
      const py::object np = py::module_::import("numpy");
      const py::array a = np.attr("asarray")(value);
      const std::string kind = py::str(a.dtype().attr("kind")).cast<std::string>();
      if (a.ndim() != 1 || (kind != "f" && kind != "i" && kind != "u")) {
        throw_argument_error(where, "a list must be a 1-D sequence of real numbers, got shape " +
                                        py::str(py::tuple(a.attr("shape"))).cast<std::string>() + " of dtype " +
                                        py::str(a.dtype()).cast<std::string>());
      }
      options[name] = np.attr("asarray")(a, "float64").cast<std::vector<double>>();
    } else if (PyLong_Check(value.ptr()) || PyIndex_Check(value.ptr())) {
      int overflow = 0;
      PyObject* index = PyNumber_Index(value.ptr());
      if (index == nullptr) throw py::error_already_set();
      const py::int_ as_int = py::reinterpret_steal<py::int_>(index);
      const long long v = PyLong_AsLongLongAndOverflow(as_int.ptr(), &overflow);
      if (overflow != 0) throw_argument_error(where, "int out of the 64-bit signed range, got " + py::str(value).cast<std::string>());
      options[name] = static_cast<std::int64_t>(v);
    } else if (PyFloat_Check(value.ptr())) {
      options[name] = value.cast<double>();
    } else if (PyUnicode_Check(value.ptr())) {
      options[name] = value.cast<std::string>();
    } else {
      throw_argument_error(where, "expected a bool, int, float, str or a list of reals, got a " +
                                      py::str(py::type::of(value).attr("__name__")).cast<std::string>());
    }
  }
  return options;
}

namespace {

std::unordered_map<std::type_index, ExclusiveRunner>& exclusive_runners() {
  static auto* runners = new std::unordered_map<std::type_index, ExclusiveRunner>();  // filled at import, GIL held
  return *runners;
}

}  // namespace

void register_exclusive_runner(const std::type_info& type, ExclusiveRunner run) {
  exclusive_runners()[std::type_index(type)] = run;
}

py::object batch_result(std::pair<Matrix, Vector> rows, bool return_variance) {
  if (!return_variance) return py::cast(std::move(rows.first));
  return py::make_tuple(std::move(rows.first), std::move(rows.second));
}

void run_exclusive(py::handle owner, const OnlineRegressor& model, const std::function<void()>& f) {
  const auto it = exclusive_runners().find(std::type_index(typeid(model)));
  if (it != exclusive_runners().end()) {
    it->second(owner, f);
    return;
  }
  ObjectLock<Gil::kKeep> lock(model);
  f();
}

void bind_core(py::module_& m) {
  // A file with the wrong content is a bad argument (ValueError); a file that
  // cannot be opened is an OSError. std::invalid_argument -> ValueError and
  // std::runtime_error -> RuntimeError come from pybind11 itself.
  //
  // Running out of memory is a MemoryError for every entry point, with the
  // library's message (what was being allocated) where it gives one; a bare
  // std::bad_alloc comes from a size the caller asked for, so say that.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::bad_alloc& e) {
      const std::string what = e.what();
      PyErr_SetString(PyExc_MemoryError,
                      what == std::bad_alloc().what()
                          ? "out of memory (std::bad_alloc): an argument asked for more memory than is available; "
                            "check the sizes passed (max_points, n_units, image size, ...)"
                          : what.c_str());
    } catch (const FormatError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  // Registered after the translator above, so it is tried first.
  py::register_exception<StateError>(m, "StateError", PyExc_RuntimeError);
  m.attr("StateError").attr("__doc__") =
      "A call the object is not ready for: a model used before it is fitted or holds any data, a stage-bound call "
      "in the wrong stage (e.g. GaussianProcess.predict before fit). The caller's call order, not a failure of the "
      "library: the message says what to call first. A RuntimeError.";

  m.def("version", &myoctl::version, "The library version, equal to myoctl.__version__.");

  py::class_<Prediction>(m, "Prediction", "Predictive distribution at one query point.")
      .def_readonly("mean", &Prediction::mean, "(n_outputs,) predictive mean")
      .def_readonly("variance", &Prediction::variance, "predictive variance shared by all outputs, >= 0")
      .def("__iter__", [](const Prediction& p) { return py::iter(py::make_tuple(p.mean, p.variance)); })
      .def("__repr__", [](const Prediction& p) {
        return "Prediction(mean=<" + std::to_string(p.mean.size()) + " values>, variance=" + std::to_string(p.variance) + ")";
      });

  py::class_<OnlineRegressor>(m, "OnlineRegressor",
                              "The interface shared by every online learner: update(x, y), predict(x), save(path).\n\n"
                              "Threading: update, predict and save keep the GIL and hold the model's lock (bindings.h; "
                              "keyed by the concrete object, so they also exclude the concrete class's calls that "
                              "release the GIL); see each class for the rest of its contract.")
      .def_property_readonly("n_inputs", &OnlineRegressor::n_inputs)
      .def_property_readonly("n_outputs", &OnlineRegressor::n_outputs)
      .def_property_readonly("name", &OnlineRegressor::name, "registry name")
      .def("update", locked<Gil::kKeep>(&OnlineRegressor::update), py::arg("x"), py::arg("y"),
           "Learn from one sample: x (n_inputs,), y (n_outputs,). NaN/Inf raise ValueError.")
      .def(
          "update_sequence",
          [](py::object self, const MatrixRef& X, const MatrixRef& Y) {
            OnlineRegressor& model = self.cast<OnlineRegressor&>();
            run_exclusive(self, model, [&] { model.update_sequence(X, Y); });
          },
          py::arg("X"), py::arg("Y"),
           "Learn from the rows of X (T, n_inputs) and Y (T, n_outputs): every row is checked first; a row that "
           "fails while learned raises naming it (see each class for whether the earlier rows are undone).")
      .def("predict", locked<Gil::kKeep>(&OnlineRegressor::predict), py::arg("x"),
           "Prediction at x (n_inputs,): (mean (n_outputs,), variance).")
      .def("predict_mean", locked<Gil::kKeep>(&OnlineRegressor::predict_mean), py::arg("x"),
           "The mean of predict(x) alone (n_outputs,), skipping the variance where it costs more than the mean "
           "(the GP family; see each class). For a recurrent model (PCESN) the same stream step as predict.")
      .def("save", locked<Gil::kKeep>(&OnlineRegressor::save), py::arg("path"));

  using Warmup = WarmupTunedRegressor;
  py::class_<Warmup, OnlineRegressor>(m, "WarmupTunedRegressor", R"(A learner that tunes its hyperparameters on its first samples, off the update path.

What make_regressor() returns for "incremental_gp", "local_gp_set", "ssgpr"
and "lwpr" when none of their hyperparameters is given (or with
hyperparameters="warmup"): a provisional model (the learner with the given
options; the GP family's kernel, unless given, with an isotropic lengthscale
sqrt(n_inputs), which suits standardised inputs in any dimension) learns the
first samples; a worker thread fits the hyperparameters (the GP family: ML-II
of an ARD SE kernel; LWPR: the initial metric from a grid, by online nMSE) on
the first warmup_first_samples distinct samples (default 25; local_gp_set and
LWPR 100) and builds the tuned learner, which replaces the provisional one
warmup_first_lag samples later (default 25; local_gp_set 50, LWPR 100); then
again each time the samples double (2x, 4x, ... the first's, the lag
doubling with them, while fewer than warmup_samples); then the final fit, on every warmup_stride-th of the first warmup_samples x
warmup_stride distinct samples (default 800 x 2; LWPR 400 x 5), swapped in
warmup_lag samples later (default 2500; LWPR 500). Distinct: a sample whose x
repeats the previous one (a robot at rest) is learned but not kept for the
fits. Each tuned learner has learned every kept sample; the update of a
swap waits for the worker if it is not done (wait_seconds). The swaps come
at fixed samples, so predictions are deterministic. cpp/include/myoctl/core/warmup_tuned_regressor.h and
gp/warmup_tuning.h have the details and the options.

Once tuned, save() writes the tuned learner (load_regressor gives back, e.g.,
an IncrementalGP); before, it raises StateError.

Threading: one call at a time (update, predict and save hold the model's
lock); the worker thread is the object's own.)")
      .def_property_readonly("phase", [](const Warmup& w) {
        ObjectLock<Gil::kKeep> lock(w);
        return to_string(w.phase());
      }, "'warming up', 'tuning', 'tuned' or 'failed'")
      .def_property_readonly("n_updates", locked<Gil::kKeep>(&Warmup::n_updates))
      .def_property_readonly("n_kept", locked<Gil::kKeep>(&Warmup::n_kept),
                             "samples kept for the fits (the warm-up's repeats of x are not)")
      .def_property_readonly("stage", locked<Gil::kKeep>(&Warmup::stage),
                             "swaps done: 0 (the provisional model predicts); the final fit's is the last")
      .def_property_readonly("warmup_samples", [](const Warmup& w) { return w.config().warmup_samples; })
      .def_property_readonly("warmup_stride", [](const Warmup& w) { return w.config().stride; })
      .def_property_readonly("warmup_first_samples", [](const Warmup& w) { return w.config().first_samples; })
      .def_property_readonly("warmup_first_lag", [](const Warmup& w) { return w.config().first_lag; })
      .def_property_readonly("warmup_lag", [](const Warmup& w) { return w.config().lag; })
      .def_property_readonly("current", [](const Warmup& w) {
        ObjectLock<Gil::kKeep> lock(w);
        return w.phase() == Warmup::Phase::kTuned ? "tuned" : w.stage() == 0 ? "provisional" : "early fit";
      }, "the model that predicts now: 'provisional', 'early fit' (one of the early fits') or 'tuned' (the final fit's)")
      .def_property_readonly("tuned_options", [](const Warmup& w) {
        ObjectLock<Gil::kKeep> lock(w);
        py::dict out;
        for (const auto& [key, value] : w.tuned_options()) {
          out[py::str(key)] = std::visit([](const auto& v) { return py::cast(v); }, value);
        }
        return out;
      }, "the tuner's options, e.g. {'lengthscales': [...], 'signal_var': s, 'noise_var': n} ({} until tuned)")
      .def_property_readonly("tuning_seconds", locked<Gil::kKeep>(&Warmup::tuning_seconds),
                             "wall time of the fit on the worker thread")
      .def_property_readonly("wait_seconds", locked<Gil::kKeep>(&Warmup::wait_seconds),
                             "time the update of the swap waited for the worker")
      .def(
          "predict_batch",
          [](Warmup& w, const MatrixRef& X, bool return_variance) {
            // A prediction changes nothing the tuned learners (the GP family, LWPR) learn: the stream loop with
            // learning off is the batch.
            ObjectLock<Gil::kKeep> lock(w);
            StreamEvaluation e = evaluate_stream(w, X, Matrix(0, w.n_outputs()), {false, return_variance});
            return batch_result({std::move(e.predictions), std::move(e.variances)}, return_variance);
          },
          py::arg("X"), py::arg("return_variance") = true,
          "Predictions at the rows of X (T, n_inputs): (means (T, n_outputs), variances (T,)), or the means alone "
          "with return_variance=False.")
      .def_property_readonly("tuning_error", [](const Warmup& w) {
        ObjectLock<Gil::kKeep> lock(w);
        return w.tuning_error();
      }, "why the fit failed ('' unless phase is 'failed')");

  m.def(
      "make_regressor",
      [](const std::string& name, Index n_inputs, Index n_outputs, const py::kwargs& options) {
        return make_regressor(name, n_inputs, n_outputs, options_from_kwargs(name, options));
      },
      py::arg("name"), py::arg("n_inputs"), py::arg("n_outputs"), R"(A new online regressor by registry name.

Parameters
----------
name : str
    One of registered_regressors().
n_inputs, n_outputs : int
    >= 1.
**options
    The model's options, each a bool, int, float, str (an enum by name,
    e.g. ``mode="cholesky"``) or a list of reals (one per input, e.g. the GP
    family's ``lengthscales``). An unknown name, or a value of the wrong type
    or out of range, raises ValueError naming the option. The GP family and
    LWPR tune their hyperparameters on their first samples unless one is
    given (``hyperparameters="given"`` to keep the defaults):
    ``warmup_samples``, ``warmup_stride``, ``warmup_lag``, ``warmup_first_samples``, ``warmup_first_lag``, and for the GP family
    ``warmup_evaluations``, ``warmup_min_lengthscale``,
    ``warmup_early_max_lengthscale`` (see WarmupTunedRegressor).

Returns
-------
OnlineRegressor
    The concrete class (e.g. myoctl.gp.IncrementalGP), or a
    WarmupTunedRegressor of it.)");
  m.def("load_regressor", &load_regressor, py::arg("path"),
        "Load any registered online regressor from a file written by its save(); returns the concrete class.");
  m.def(
      "evaluate_stream",
      [](py::object self, const MatrixRef& X, std::optional<Matrix> Y, bool learn, bool with_variance) {
        if (!py::isinstance<OnlineRegressor>(self)) {
          throw py::type_error("evaluate_stream: model must be an OnlineRegressor (e.g. make_regressor(...)), got " +
                               py::str(py::type::of(self).attr("__name__")).cast<std::string>());
        }
        OnlineRegressor& model = self.cast<OnlineRegressor&>();
        if (learn && !Y) throw_argument_error("Y", "targets are needed when learn is true");
        const Matrix none(0, model.n_outputs());
        StreamEvaluation e;
        run_exclusive(self, model, [&] {
          e = evaluate_stream(model, X, Y ? *Y : none, StreamEvaluationConfig{learn, with_variance});
        });
        py::dict out;
        out["predictions"] = e.predictions;
        out["variances"] = e.variances;
        out["predict_seconds"] = py::array_t<double>(static_cast<py::ssize_t>(e.predict_seconds.size()),
                                                     e.predict_seconds.data());
        out["update_seconds"] = py::array_t<double>(static_cast<py::ssize_t>(e.update_seconds.size()),
                                                    e.update_seconds.data());
        return out;
      },
      py::arg("model"), py::arg("X"), py::arg("Y") = py::none(), py::arg("learn") = true,
      py::arg("with_variance") = false, R"(The online protocol over a stream, in C++: for each row t of X, predict,
then (with ``learn``) learn row t of Y; the prediction at t is made before
row t is learned. The update after a prediction on the same row completes
that stream step (a PCESN's reservoir steps once per row).

Parameters
----------
model : OnlineRegressor
X : (T, n_inputs) array
Y : (T, n_outputs) array, or None when ``learn`` is false
learn : bool
    False: predict only (a test set after training).
with_variance : bool
    Also the predictive variances (predict instead of predict_mean).

Returns
-------
dict
    ``predictions`` (T, n_outputs), ``variances`` (T,) or empty,
    ``predict_seconds`` (T,) and ``update_seconds`` (T,) or empty: the
    wall-clock time of each call.

Every row is checked (shapes, NaN/Inf) before the first is used. Has the
model to itself for the whole call (its class's lock, taken exclusively).)");
  m.def("registered_regressors", &registered_regressors, "Names of the registered online regressors, sorted.");
}

}  // namespace myoctl::bindings
