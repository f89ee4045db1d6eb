// myoctl._core.gp: kernels, exact and online Gaussian processes, the
// hyperparameter fit, subset selection and SSGPR (cpp/include/myoctl/gp).
//
// At the numpy boundary every array argument is read through an Eigen::Ref:
// a float64 array in Fortran order is used in place, anything else (C order,
// other dtypes) is copied once into a temporary. Every returned array is a
// copy owned by Python.
//
// Threading contract of the bound models (GaussianProcess, IncrementalGP,
// LocalGPSet, SSGPR): any number of Python threads may use one model. Every
// call that touches a model runs without the GIL under the model's
// reader/writer lock: reads (predict, predict_batch, properties, save) hold
// it shared and run in parallel, each prediction with a workspace of its
// own; writes (update, add, replace, remove, fit, refactor) hold it
// exclusively. Kernels are immutable and need no lock.
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "bindings.h"
#include "myoctl/gp/bounded_minimizer.h"
#include "myoctl/core/errors.h"
#include "myoctl/core/stream_evaluation.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/hyperparameters.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/kernel.h"
#include "myoctl/gp/linear_kernel.h"
#include "myoctl/gp/local_gp_set.h"
#include "myoctl/gp/lwpr.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/gp/ssgpr.h"
#include "myoctl/gp/subset_selection.h"

namespace myoctl::bindings {
namespace {

constexpr double kLowNoiseRatio = 1e-4;

using namespace myoctl::gp;
using namespace pybind11::literals;

const char* kPredictDoc = R"(Predictive mean and latent variance at one input.

Parameters
----------
x : (n_inputs,) array_like

Returns
-------
Prediction
    ``mean`` (n_outputs,) and ``variance`` (float, >= variance_floor);
    unpacks as ``mean, var = model.predict(x)``.)";

const char* kPredictMeanDoc = R"(Predictive mean alone at one input, skipping the variance.

What a controller that does not use the variance needs: the variance costs
O(N²) per (local) model, the mean O(N (D + M)) (an exact GP at N = 2,000:
benchmarks/gp_bench.py, mean_only). Equal to ``predict(x).mean`` up to
rounding.

Parameters
----------
x : (n_inputs,) array_like

Returns
-------
(n_outputs,) ndarray)";

const char* kPredictBatchDoc = R"(Predictions at many inputs.

Parameters
----------
X : (N, n_inputs) array_like
return_variance : bool, default True
    False returns the means alone and skips the variances' cost (see
    predict_mean).

Returns
-------
mean : (N, n_outputs) ndarray
var : (N,) ndarray
    Latent variances, >= variance_floor; only with return_variance.)";

// ---- per-object reader/writer locks ------------------------------------------

// The lock of the Python object `owner`, made on first use and dropped when
// the object dies (a weak reference's callback, pybind11's keep_alive
// pattern). Call with the GIL held: the GIL guards the table.
std::shared_ptr<std::shared_mutex> lock_of(py::handle owner) {
  // Leaked on purpose: weak-reference callbacks may run during interpreter
  // shutdown, after static destructors.
  static auto* table = new std::unordered_map<PyObject*, std::shared_ptr<std::shared_mutex>>();
  PyObject* key = owner.ptr();
  const auto it = table->find(key);
  if (it != table->end()) return it->second;
  auto mu = std::make_shared<std::shared_mutex>();
  py::cpp_function drop([key](py::handle weak) {
    table->erase(key);
    weak.dec_ref();
  });
  (void)py::weakref(owner, drop).release();
  table->emplace(key, mu);
  return mu;
}

// f() without the GIL, holding owner's lock as Lock: shared for a read of
// the model, unique for a write. The GIL is released before waiting for the
// lock, so a thread waiting never blocks the one holding it. f must not
// touch Python objects; its result is converted after the lock and the GIL
// are back.
template <typename Lock, typename F>
auto locked(py::handle owner, F&& f) -> decltype(f()) {
  const std::shared_ptr<std::shared_mutex> mu = lock_of(owner);
  py::gil_scoped_release release;
  Lock lock(*mu);
  return f();
}

template <typename F>
auto reading(py::handle owner, F&& f) -> decltype(f()) {
  return locked<std::shared_lock<std::shared_mutex>>(owner, std::forward<F>(f));
}

template <typename F>
auto writing(py::handle owner, F&& f) -> decltype(f()) {
  return locked<std::unique_lock<std::shared_mutex>>(owner, std::forward<F>(f));
}

// A non-const method `f` of T bound as a write under the object's lock.
template <typename T, typename R, typename... Args>
auto write_method(R (T::*f)(Args...)) {
  return [f](py::object self, Args... args) -> R {
    T& model = self.cast<T&>();
    return writing(self, [&]() -> R { return (model.*f)(args...); });
  };
}

// ---- predictions with a workspace per call ---------------------------------

// Means (Nq×M) and variances (Nq) of a const model with
// predict_into(x, mean, ws), with one workspace for the call.
// With with_variance false, the means alone (predict_mean_into) and an
// empty variance vector.
template <typename Model>
std::pair<Matrix, Vector> predict_rows(const Model& model, const MatrixRef& X, bool with_variance) {
  check_shape("X", X, -1, model.n_inputs());
  auto ws = model.make_workspace();
  Matrix mean(X.rows(), model.n_outputs());
  Vector var(with_variance ? X.rows() : 0), m(model.n_outputs()), x(X.cols());
  for (Index i = 0; i < X.rows(); ++i) {
    x = X.row(i).transpose();
    if (with_variance) {
      var[i] = model.predict_into(x, m, ws);
    } else {
      model.predict_mean_into(x, m, ws);
    }
    mean.row(i) = m.transpose();
  }
  return {std::move(mean), std::move(var)};
}

// A read-only view of a model owned by another Python object (a local model
// of a LocalGPSet): it keeps the owner alive and reads under its lock.
template <typename Model>
struct View {
  py::object owner;
  const Model* model;
};

template <typename Model>
const Model& model_of(const Model& m) { return m; }
template <typename Model>
const Model& model_of(const View<Model>& v) { return *v.model; }
template <typename Model>
py::handle owner_of(py::handle self, const Model&) { return self; }
template <typename Model>
py::handle owner_of(py::handle, const View<Model>& v) { return v.owner; }

// A const method `f` of M bound as a read under the object's lock, on the
// bound type T (M itself, or a View<M>); a returned reference is copied
// before the lock is released.
template <typename T = void, typename M, typename R, typename... Args>
auto read_method(R (M::*f)(Args...) const) {
  using Bound = std::conditional_t<std::is_void_v<T>, M, T>;
  using Result = std::decay_t<R>;
  return [f](py::object self, Args... args) -> Result {
    const Bound& t = self.cast<const Bound&>();
    const M& model = model_of(t);
    return reading(owner_of(self, t), [&]() -> Result { return (model.*f)(args...); });
  };
}

// A read by a function f(const model&) (a property) on the bound type T.
template <typename T, typename F>
auto getter(F f) {
  return [f](py::object self) {
    const T& t = self.cast<const T&>();
    return reading(owner_of(self, t), [&] { return f(model_of(t)); });
  };
}

// predict and predict_batch of a bound model or view T, under the lock.
template <typename T, typename Class>
void def_predictions(Class& cls) {
  cls.def(
         "predict",
         [](py::object self, const VectorRef& x) {
           const T& t = self.cast<const T&>();
           const auto& model = model_of(t);
           return reading(owner_of(self, t), [&] {
             Prediction p;
             p.mean.resize(model.n_outputs());
             auto ws = model.make_workspace();
             p.variance = model.predict_into(x, p.mean, ws);
             return p;
           });
         },
         "x"_a, kPredictDoc)
      .def(
          "predict_mean",
          [](py::object self, const VectorRef& x) {
            const T& t = self.cast<const T&>();
            const auto& model = model_of(t);
            return reading(owner_of(self, t), [&] {
              Vector mean(model.n_outputs());
              auto ws = model.make_workspace();
              model.predict_mean_into(x, mean, ws);
              return mean;
            });
          },
          "x"_a, kPredictMeanDoc)
      .def(
          "predict_batch",
          [](py::object self, const MatrixRef& X, bool return_variance) {
            const T& t = self.cast<const T&>();
            return batch_result(reading(owner_of(self, t), [&] { return predict_rows(model_of(t), X, return_variance); }),
                                return_variance);
          },
          "X"_a, "return_variance"_a = true, kPredictBatchDoc);
}

// The read-only interface of an IncrementalGP, bound on the model and on a
// Inverse mode at a noise variance far below the signal's: K_y is so ill
// conditioned that the Sherman-Morrison updates lose accuracy between
// rebuilds (gp_bench.py: 1e-3 relative error at noise 1e-6, Cholesky 1e-11).
// A RuntimeWarning, not an error: the tracking paper uses the inverse.
void warn_if_inverse_at_low_noise(const Kernel& kernel, const IncrementalGPConfig& c) {
  if (c.mode != UpdateMode::kInverse) return;
  const Index d = kernel.n_inputs() > 0 ? kernel.n_inputs() : std::max<Index>(c.n_inputs, 1);
  const double signal = kernel.self(Vector::Zero(d));
  const double noise = kernel.noise_var();
  if (signal > 0.0 && noise < kLowNoiseRatio * signal) {
    const std::string msg = "IncrementalGP mode='inverse' with noise_var/signal = " + std::to_string(noise / signal) +
                            " (< 1e-4): its updates drift (about 1e-3 relative at 1e-6); mode='cholesky' stays "
                            "near 1e-11 (benchmarks/gp_bench.py)";
    if (PyErr_WarnEx(PyExc_RuntimeWarning, msg.c_str(), 1) != 0) throw py::error_already_set();
  }
}

// View of a local model.
template <typename T, typename Class>
void def_incremental_gp_reads(Class& cls) {
  def_predictions<T>(cls);
  cls.def("drop_index", read_method<T>(&IncrementalGP::drop_index), "The slot the drop policy would replace now.")
      .def("__len__", read_method<T>(&IncrementalGP::size))
      .def_property_readonly("size", read_method<T>(&IncrementalGP::size))
      .def_property_readonly("max_points", read_method<T>(&IncrementalGP::max_points))
      .def_property_readonly("n_inputs", read_method<T>(&IncrementalGP::n_inputs))
      .def_property_readonly("n_outputs", read_method<T>(&IncrementalGP::n_outputs))
      .def_property_readonly("mode", getter<T>([](const IncrementalGP& g) { return to_string(g.settings().mode); }))
      .def_property_readonly("drop", getter<T>([](const IncrementalGP& g) { return to_string(g.settings().drop); }))
      .def_property_readonly("kernel", getter<T>([](const IncrementalGP& g) { return g.kernel().clone(); }), "a copy")
      .def_property_readonly("X", read_method<T>(&IncrementalGP::X), "(size, D) stored inputs by slot (copy)")
      .def_property_readonly("Y", read_method<T>(&IncrementalGP::Y), "(size, M) stored targets by slot (copy)")
      .def_property_readonly("n_refactors", read_method<T>(&IncrementalGP::n_refactors))
      .def_property_readonly("n_check_refactors", read_method<T>(&IncrementalGP::n_check_refactors))
      .def_property_readonly("n_schur_clamps", read_method<T>(&IncrementalGP::n_schur_clamps))
      .def_property_readonly("refactor_pending", read_method<T>(&IncrementalGP::refactor_pending),
                             "a background rebuild (refactor_lag > 0) is in flight")
      .def_property_readonly("refactor_lag",
                             getter<T>([](const IncrementalGP& g) { return g.settings().refactor_lag; }))
      .def_property_readonly("refactor_wait_seconds", read_method<T>(&IncrementalGP::refactor_wait_seconds),
                             "seconds updates have waited for an unfinished background rebuild (0 when paced)")
      .def_property_readonly("last_check_residual", read_method<T>(&IncrementalGP::last_check_residual))
      .def("save", read_method<T>(&IncrementalGP::save), "path"_a);
}

py::array_t<std::int64_t> index_array(const std::vector<Index>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  auto r = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) r(static_cast<py::ssize_t>(i)) = static_cast<std::int64_t>(v[i]);
  return a;
}

// A float or an array of floats as a vector (bounds of the fit).
Vector as_vector(const py::handle& obj, const char* name) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a || a.ndim() > 1) throw std::invalid_argument(std::string(name) + ": expected a number or a 1-D array");
  Vector v(a.size());
  for (py::ssize_t i = 0; i < a.size(); ++i) v[i] = a.data()[i];
  return v;
}

void bind_kernels(py::module_& m) {
  py::class_<Kernel>(m, "Kernel", R"(A covariance function (immutable).

Hyperparameters are fixed at construction; ``with_log_params`` makes a new
kernel. Immutable, so safe from any number of threads. ``noise_var`` is added on the training diagonal only. Gradients are
with respect to the log-hyperparameters ``log_params`` (noise last, order
``param_names``).)")
      .def_property_readonly("type", &Kernel::type)
      .def_property_readonly("n_inputs", &Kernel::n_inputs, "input dimension D (0: any)")
      .def_property_readonly("noise_var", &Kernel::noise_var, "observation noise variance σ_n², >= 0")
      .def_property_readonly("n_params", &Kernel::n_params)
      .def_property_readonly("log_params", &Kernel::log_params, "(n_params,) log-hyperparameters")
      .def_property_readonly("params", &Kernel::params, "(n_params,) hyperparameters in natural units")
      .def_property_readonly("param_names", &Kernel::param_names)
      .def("with_log_params", &Kernel::with_log_params, "theta"_a,
           "The same kind of kernel with log-hyperparameters theta (n_params,).")
      .def(
          "__call__",
          [](const Kernel& k, const MatrixRef& A, std::optional<Matrix> B) {
            return B ? k.cross_matrix(A, *B) : k.gram(A);
          },
          "A"_a, "B"_a = py::none(),
          R"(Covariance matrix without noise.

Parameters
----------
A : (Na, D) array_like
B : (Nb, D) array_like, optional
    Defaults to A (then the result is exactly symmetric).

Returns
-------
(Na, Nb) ndarray)")
      .def(
          "cross",
          [](const Kernel& k, const VectorRef& x, const MatrixRef& X) {
            k.check_input("x", x);
            check_shape("X", X, -1, x.size());
            Vector out(X.rows());
            k.cross(x, X, out);
            return out;
          },
          "x"_a, "X"_a, "k(x, X_i) for the rows of X (N, D): (N,) ndarray.")
      .def(
          "cross_grad_x",
          [](const Kernel& k, const VectorRef& x, const MatrixRef& X) {
            k.check_input("x", x);
            check_shape("X", X, -1, x.size());
            Vector kx(X.rows());
            k.cross(x, X, kx);
            Matrix J(X.rows(), X.cols());
            k.cross_grad_x(x, X, kx, J);
            return J;
          },
          "x"_a, "X"_a, "J[i, d] = ∂k(x, X_i)/∂x_d: (N, D) ndarray.")
      .def(
          "cross_grad_log_params",
          [](const Kernel& k, const VectorRef& x, const MatrixRef& X) {
            k.check_input("x", x);
            check_shape("X", X, -1, x.size());
            Matrix J(X.rows(), k.n_params());
            k.cross_grad_log_params(x, X, J);
            return J;
          },
          "x"_a, "X"_a, "J[i, p] = ∂k(x, X_i)/∂log_params[p]: (N, n_params) ndarray (noise column 0).")
      .def(
          "gram_grad_log_params",
          [](const Kernel& k, const MatrixRef& X) {
            const Matrix K = k.gram(X);
            py::list out;
            for (Index p = 0; p < k.n_params(); ++p) out.append(k.gram_grad_log_param(X, K, p));
            return out;
          },
          "X"_a, "[∂(K + σ_n² I)/∂log_params[p] for each p]: list of (N, N) ndarrays.")
      .def("closeness", &Kernel::closeness, "x"_a, "z"_a, "k(x, z)/sqrt(k(x, x) k(z, z)), in [-1, 1].")
      .def("__repr__", [](const Kernel& k) {
        std::string s = k.type() + "(";
        const Vector p = k.params();
        const auto names = k.param_names();
        for (Index i = 0; i < p.size(); ++i) {
          s += (i ? ", " : "") + names[static_cast<std::size_t>(i)].substr(4) + "=" + py::repr(py::float_(p[i])).cast<std::string>();
        }
        return s + ")";
      });

  py::class_<SEKernel, Kernel>(m, "SEKernel", R"(Squared-exponential kernel with ARD.

k(x, z) = signal_var * exp(-0.5 * sum_d (x_d - z_d)**2 / lengthscales_d**2)

Parameters
----------
lengthscales : (D,) array_like
    In input units, each > 0.
signal_var : float
    σ_f² > 0.
noise_var : float
    σ_n² >= 0.

log_params = [log signal_var, log lengthscales..., log noise_var], the
order of scikit-learn's ``ConstantKernel * RBF + WhiteKernel`` theta.)")
      .def(py::init<const VectorRef&, double, double>(), "lengthscales"_a, "signal_var"_a = 1.0, "noise_var"_a = 0.01)
      .def_property_readonly("lengthscales", &SEKernel::lengthscales)
      .def_property_readonly("signal_var", &SEKernel::signal_var);

  py::class_<LinearKernel, Kernel>(m, "LinearKernel", R"(Linear kernel k(x, z) = scale * x·z (any input dimension).

A GP with it is Bayesian ridge regression with ridge noise_var / scale.

Parameters
----------
scale : float
    > 0.
noise_var : float
    σ_n² >= 0.)")
      .def(py::init<double, double>(), "scale"_a = 1.0, "noise_var"_a = 0.01)
      .def_property_readonly("scale", &LinearKernel::scale);
}

void bind_models(py::module_& m) {
  py::class_<GaussianProcess>(m, "GaussianProcess", R"(Exact GP regression (Cholesky), zero prior mean.

Parameters
----------
kernel : Kernel
    Copied.
variance_floor : float
    Lower bound of the predictive variance, >= 0.

Threading: safe from any number of Python threads. Predictions and other
reads run in parallel without the GIL; fit waits for them and runs alone.)")
      .def(py::init<const Kernel&, double>(), "kernel"_a, "variance_floor"_a = 1e-12)
      .def("fit", write_method(&GaussianProcess::fit), "X"_a, "Y"_a,
           R"(Fit on X (N, D) and Y (N, M) or (N,). O(N³).)")
      .def("predict", read_method(&GaussianProcess::predict), "x"_a, kPredictDoc)
      .def("predict_mean", read_method(&GaussianProcess::predict_mean), "x"_a, kPredictMeanDoc)
      .def(
          "predict_batch",
          [](py::object self, const MatrixRef& X, bool return_variance) -> py::object {
            const GaussianProcess& g = self.cast<const GaussianProcess&>();
            if (!return_variance) return py::cast(reading(self, [&] { return g.predict_mean_batch(X); }));
            return batch_result(reading(self, [&] { return g.predict_batch(X); }), true);
          },
          "X"_a, "return_variance"_a = true, kPredictBatchDoc)
      .def(
          "predict_with_grad",
          [](py::object self, const VectorRef& x) {
            const GaussianProcess& g = self.cast<const GaussianProcess&>();
            PredictionWithGrad p = reading(self, [&] { return g.predict_with_grad(x); });
            return py::make_tuple(p.mean, p.variance, p.J_mean_x, p.J_var_x);
          },
          "x"_a, R"(Prediction and its derivatives with respect to the input.

Parameters
----------
x : (D,) array_like

Returns
-------
mean : (M,) ndarray
var : float
J_mean_x : (M, D) ndarray
    ∂mean/∂x.
J_var_x : (D,) ndarray
    ∂var/∂x (zero where the variance floor is active).)")
      .def("leave_one_out_means", read_method(&GaussianProcess::leave_one_out_means), "T"_a, R"(Leave-one-out means (R&W Eq. 5.12).

Row i is the mean at X[i] of the GP with the same kernel fitted to every
point but i, for targets T (N, M') (the fitted Y gives the fit's own
leave-one-out predictions): N refits from one factorisation, O(N³ + N² M').
Needs a fit to at least 2 points.)")
      .def("log_marginal_likelihood", read_method(&GaussianProcess::log_marginal_likelihood),
           "log p(Y | X, θ), summed over the M outputs.")
      .def("log_marginal_likelihood_grad", read_method(&GaussianProcess::log_marginal_likelihood_grad),
           "Gradient of the log marginal likelihood wrt kernel.log_params: (n_params,) ndarray.")
      .def_property_readonly("kernel", getter<GaussianProcess>([](const GaussianProcess& g) { return g.kernel().clone(); }), "a copy")
      .def_property_readonly("n_points", read_method(&GaussianProcess::n_points))
      .def_property_readonly("n_inputs", read_method(&GaussianProcess::n_inputs))
      .def_property_readonly("n_outputs", read_method(&GaussianProcess::n_outputs))
      .def_property_readonly("X", read_method(&GaussianProcess::X), "(N, D) training inputs (copy)")
      .def_property_readonly("Y", read_method(&GaussianProcess::Y), "(N, M) training targets (copy)")
      .def_property_readonly("alpha", read_method(&GaussianProcess::alpha), "(N, M) K_y⁻¹ Y (copy)")
      .def("save", read_method(&GaussianProcess::save), "path"_a)
      .def_static("load", &GaussianProcess::load, "path"_a);

  py::class_<IncrementalGP, OnlineRegressor> gp(m, "IncrementalGP", R"(Online GP over at most max_points points, O(N²) per update.

add() grows K_y⁻¹ by block inversion (Eq. 6 of the tracking paper) or, in
"cholesky" mode, appends a row to the Cholesky factor; replace(i, x, y)
swaps a stored point (Sherman–Morrison / Cholesky up- and downdate);
update() adds while there is room, then replaces the point chosen by
`drop`. All outputs share the kernel and the factorisation.

Parameters
----------
kernel : Kernel
    Copied; noise_var must be > 0.
max_points : int
    Capacity N_max >= 1 (storage allocated now).
n_outputs : int
    M >= 1.
drop : {"oldest", "least_change"}
    Which point update() replaces once full ("least_change": the smallest
    leave-one-out residual).
mode : {"inverse", "cholesky"}
    Keep K_y⁻¹ (the paper's) or its Cholesky factor (more stable).
refactor_every : int
    Rebuild from scratch after this many updates (0: only when the cheap
    consistency check after each update fails).
refactor_lag : int
    0 (default): a rebuild runs inside the update that asks for it (O(N³)
    there). > 0: it runs in a worker thread and is swapped in after
    ``refactor_lag`` updates plus the replay of the updates made since (two
    per update), so no update costs more than about three ordinary ones;
    results do not depend on the worker's timing. ``refactor_pending`` tells
    whether one is in flight.
check_tolerance : float
    Threshold of that check, > 0.
variance_floor : float
    Lower bound of the predictive variance, >= 0.
n_inputs : int
    D; 0 takes the kernel's (needed for LinearKernel).

Threading: safe from any number of Python threads. Predictions (predict,
predict_batch) and other reads run in parallel without the GIL, each with
its own workspace; updates (update, add, replace, remove, fit, refactor)
wait for them and run alone.)");
  gp.def(py::init([](const Kernel& kernel, Index max_points, Index n_outputs, const std::string& drop,
                       const std::string& mode, Index refactor_every, Index refactor_lag, double check_tolerance,
                       double variance_floor, Index n_inputs) {
             IncrementalGPConfig s;
             s.refactor_lag = refactor_lag;
             s.max_points = max_points;
             s.n_outputs = n_outputs;
             s.drop = parse_drop_policy("drop", drop);
             s.mode = parse_update_mode("mode", mode);
             s.refactor_every = refactor_every;
             s.check_tolerance = check_tolerance;
             s.variance_floor = variance_floor;
             s.n_inputs = n_inputs;
             warn_if_inverse_at_low_noise(kernel, s);
             return std::make_unique<IncrementalGP>(kernel, s);
           }),
           "kernel"_a, "max_points"_a, "n_outputs"_a = IncrementalGPConfig{}.n_outputs,
           "drop"_a = to_string(IncrementalGPConfig{}.drop), "mode"_a = to_string(IncrementalGPConfig{}.mode),
           "refactor_every"_a = IncrementalGPConfig{}.refactor_every,
           "refactor_lag"_a = IncrementalGPConfig{}.refactor_lag,
           "check_tolerance"_a = IncrementalGPConfig{}.check_tolerance,
           "variance_floor"_a = IncrementalGPConfig{}.variance_floor, "n_inputs"_a = IncrementalGPConfig{}.n_inputs)
      .def(py::init([](const Kernel& kernel, const IncrementalGPConfig& config) {
             warn_if_inverse_at_low_noise(kernel, config);
             return std::make_unique<IncrementalGP>(kernel, config);
           }),
           "kernel"_a, "config"_a,
           "From an IncrementalGPConfig.")
      .def("add", write_method(&IncrementalGP::add), "x"_a, "y"_a,
           "Append (x (D,), y (M,)) as slot size. O(N²). RuntimeError when full.")
      .def("replace", write_method(&IncrementalGP::replace), "i"_a, "x"_a, "y"_a,
           "Replace the point in slot i by (x, y). O(N²).")
      .def("remove", write_method(&IncrementalGP::remove), "i"_a, "Delete slot i; later slots move down by one. O(N²).")
      .def("update", write_method(&IncrementalGP::update), "x"_a, "y"_a,
           "add() while there is room, else replace the slot drop_index() names. O(N²).")
      .def("fit", write_method(&IncrementalGP::fit), "X"_a, "Y"_a,
           "Replace all points by X (N, D), Y (N, M), N <= max_points. O(N³).")
      .def("refactor", write_method(&IncrementalGP::refactor), "Rebuild the factorisation from the stored points. O(N³).")
      .def_static("load", &IncrementalGP::load, "path"_a);
  def_incremental_gp_reads<IncrementalGP>(gp);

  py::class_<View<IncrementalGP>> view(m, "IncrementalGPView", R"(A read-only view of a local model of a LocalGPSet.

The read methods of IncrementalGP (predict, predict_batch, X, Y, ...); no
update, add, replace, remove, fit or refactor (the set keeps its centres
in step with its models). Keeps the set alive; reads under the set's lock,
so it is as thread-safe as the set.)");
  def_incremental_gp_reads<View<IncrementalGP>>(view);


  py::class_<LocalGPSet, OnlineRegressor> set(m, "LocalGPSet", R"(Local GPs (Nguyen-Tuong et al.), as in the tracking paper.

A sample trains the local model whose centre is closest (kernel
similarity) if the closeness exceeds min_closeness, else it opens a new
model while there are fewer than max_models; predict blends the n_pred
closest models weighted by closeness (mean and variance).

Parameters
----------
kernel : Kernel
    Shared by the local models; noise_var > 0.
max_models : int
max_points_per_model : int
min_closeness : float
    In [0, 1].
n_pred : int
    1 <= n_pred <= max_models.
n_outputs : int
drop, mode, refactor_every, refactor_lag, check_tolerance, variance_floor, n_inputs
    As for IncrementalGP, passed to every local model.

Threading: safe from any number of Python threads. Predictions (predict,
predict_batch) and other reads run in parallel without the GIL, each with
its own workspace; updates (update) wait for them and run alone.)");
  set.def(py::init([](const Kernel& kernel, Index max_models, Index max_points_per_model, double min_closeness,
                       Index n_pred, Index n_outputs, const std::string& drop, const std::string& mode,
                       Index refactor_every, Index refactor_lag, double check_tolerance, double variance_floor,
                       Index n_inputs) {
             LocalGPSetConfig s;
             s.model.refactor_lag = refactor_lag;
             s.max_models = max_models;
             s.model.max_points = max_points_per_model;
             s.min_closeness = min_closeness;
             s.n_pred = n_pred;
             s.model.n_outputs = n_outputs;
             s.model.drop = parse_drop_policy("drop", drop);
             s.model.mode = parse_update_mode("mode", mode);
             s.model.refactor_every = refactor_every;
             s.model.check_tolerance = check_tolerance;
             s.model.variance_floor = variance_floor;
             s.model.n_inputs = n_inputs;
             warn_if_inverse_at_low_noise(kernel, s.model);
             return std::make_unique<LocalGPSet>(kernel, s);
           }),
           "kernel"_a, "max_models"_a = LocalGPSetConfig{}.max_models,
           "max_points_per_model"_a = LocalGPSetConfig{}.model.max_points,
           "min_closeness"_a = LocalGPSetConfig{}.min_closeness, "n_pred"_a = LocalGPSetConfig{}.n_pred,
           "n_outputs"_a = LocalGPSetConfig{}.model.n_outputs, "drop"_a = to_string(LocalGPSetConfig{}.model.drop),
           "mode"_a = to_string(LocalGPSetConfig{}.model.mode),
           "refactor_every"_a = LocalGPSetConfig{}.model.refactor_every,
           "refactor_lag"_a = LocalGPSetConfig{}.model.refactor_lag,
           "check_tolerance"_a = LocalGPSetConfig{}.model.check_tolerance,
           "variance_floor"_a = LocalGPSetConfig{}.model.variance_floor, "n_inputs"_a = LocalGPSetConfig{}.model.n_inputs)
      .def(py::init([](const Kernel& kernel, const LocalGPSetConfig& config) {
             warn_if_inverse_at_low_noise(kernel, config.model);
             return std::make_unique<LocalGPSet>(kernel, config);
           }),
           "kernel"_a, "config"_a, "From a LocalGPSetConfig.")
      .def("update", write_method(&LocalGPSet::update), "x"_a, "y"_a,
           "Train the closest local model on (x (D,), y (M,)), or open a new one.")
      .def_property_readonly("kernel", getter<LocalGPSet>([](const LocalGPSet& s) { return s.kernel().clone(); }),
                             "a copy (shared by the local models)")
      .def_property_readonly("n_models", read_method(&LocalGPSet::n_models))
      .def_property_readonly("size", read_method(&LocalGPSet::size), "stored points over all models")
      .def(
          "model",
          [](py::object self, Index k) {
            const LocalGPSet& set = self.cast<const LocalGPSet&>();
            const IncrementalGP* model = reading(self, [&] { return &set.model(k); });
            return View<IncrementalGP>{self, model};
          },
          "k"_a, "Local model k, 0 <= k < n_models: a read-only IncrementalGPView that keeps the set alive.")
      .def("centre", read_method(&LocalGPSet::centre), "k"_a, "(D,) centre of model k (copy)")
      .def("closeness", read_method(&LocalGPSet::closeness), "x"_a, "(n_models,) closeness of x to each model")
      .def("save", read_method(&LocalGPSet::save), "path"_a)
      .def_static("load", &LocalGPSet::load, "path"_a);
  def_predictions<LocalGPSet>(set);

  py::class_<SSGPR, OnlineRegressor> ssgpr(m, "SSGPR", R"(Sparse-spectrum GP regression learned online (Gijsberts & Metta).

Random Fourier features of the SE kernel (n_features frequencies, 2 *
n_features features) and Bayesian linear regression with an O(F²)
recursive Cholesky update per sample.

Parameters
----------
n_features : int
    F >= 1.
kernel : SEKernel
    noise_var > 0.
seed : int
    Seed of the frequencies.
n_outputs : int
variance_floor : float

Threading: safe from any number of Python threads. Predictions (predict,
predict_batch) and other reads run in parallel without the GIL, each with
its own workspace; updates (update) wait for them and run alone.)");
  ssgpr.def(py::init([](Index n_features, const SEKernel& kernel, std::uint64_t seed, Index n_outputs,
                       double variance_floor) {
             SSGPRConfig s;
             s.n_features = n_features;
             s.seed = seed;
             s.n_outputs = n_outputs;
             s.variance_floor = variance_floor;
             return std::make_unique<SSGPR>(kernel, s);
           }),
           "n_features"_a, "kernel"_a, "seed"_a = SSGPRConfig{}.seed, "n_outputs"_a = SSGPRConfig{}.n_outputs,
           "variance_floor"_a = SSGPRConfig{}.variance_floor)
      .def("update", write_method(&SSGPR::update), "x"_a, "y"_a, "Rank-one update with (x (D,), y (M,)). O(F²).")
      .def_property_readonly("kernel", getter<SSGPR>([](const SSGPR& g) { return g.kernel().clone(); }), "a copy")
      .def_property_readonly("n_features", read_method(&SSGPR::n_features))
      .def_property_readonly("n_samples", read_method(&SSGPR::n_samples))
      .def_property_readonly("frequencies", read_method(&SSGPR::frequencies), "(F, D) frequencies (copy)")
      .def("features", read_method(&SSGPR::features), "x"_a, "(2F,) features φ(x)")
      .def_property_readonly("weights", read_method(&SSGPR::weights), "(2F, M) posterior mean weights")
      .def("save", read_method(&SSGPR::save), "path"_a)
      .def_static("load", &SSGPR::load, "path"_a);
  def_predictions<SSGPR>(ssgpr);

  py::class_<LWPR, OnlineRegressor> lwpr(m, "LWPR", R"(Locally weighted projection regression (Vijayakumar et al. 2005).

Receptive fields with incremental PLS per output, distance-metric
adaptation, pruning, bounded predictions (cpp/include/myoctl/gp/lwpr.h has
the algorithm and what differs from the paper). Usually made by
``make_regressor("lwpr", n_inputs, n_outputs, **options)``; the options are
the keyword arguments here.

Threading: safe from any number of Python threads; calls run one at a time
without the GIL (a prediction uses the model's working buffers).)");
  lwpr.def(py::init([](Index n_inputs, Index n_outputs, const py::kwargs& options) {
             // The class itself, never the registry's warm-up (make_regressor("lwpr", ...) for that).
             RegressorOptions o = options_from_kwargs(LWPR::kRegistryName, options);
             const auto h = o.find("hyperparameters");
             if (h != o.end() && h->second != RegressorOption(std::string("given"))) {
               throw_argument_error("LWPR: option 'hyperparameters'",
                                    "the class takes its options as given; make_regressor(\"lwpr\", ...) tunes "
                                    "init_d on the first samples");
             }
             o["hyperparameters"] = std::string("given");
             std::unique_ptr<OnlineRegressor> base = make_regressor(LWPR::kRegistryName, n_inputs, n_outputs, o);
             return std::unique_ptr<LWPR>(static_cast<LWPR*>(base.release()));
           }),
           "n_inputs"_a, "n_outputs"_a)
      .def("update", write_method(&LWPR::update), "x"_a, "y"_a, "Learn one sample (x (n_inputs,), y (n_outputs,)).")
      .def(
          "predict",
          [](py::object self, const VectorRef& x) {
            LWPR& model = self.cast<LWPR&>();
            return writing(self, [&] { return model.predict(x); });
          },
          "x"_a, kPredictDoc)
      .def(
          "predict_mean",
          [](py::object self, const VectorRef& x) {
            LWPR& model = self.cast<LWPR&>();
            return writing(self, [&] { return model.predict_mean(x); });
          },
          "x"_a, kPredictMeanDoc)
      .def(
          "predict_batch",
          [](py::object self, const MatrixRef& X, bool return_variance) {
            // A prediction changes nothing an LWPR learns: the stream loop with learning off is the batch.
            LWPR& model = self.cast<LWPR&>();
            auto rows = writing(self, [&] {
              StreamEvaluation e = evaluate_stream(model, X, Matrix(0, model.n_outputs()), {false, return_variance});
              return std::make_pair(std::move(e.predictions), std::move(e.variances));
            });
            return batch_result(std::move(rows), return_variance);
          },
          "X"_a, "return_variance"_a = true, kPredictBatchDoc)
      .def("n_receptive_fields", read_method(&LWPR::n_receptive_fields), "output"_a,
           "Receptive fields of output `output`.")
      .def("center", read_method(&LWPR::center), "output"_a, "k"_a, "(n_inputs,) centre of field k of `output`")
      .def("distance_metric", read_method(&LWPR::distance_metric), "output"_a, "k"_a,
           "(n_inputs, n_inputs) D = M^T M of field k of `output`")
      .def("n_projections", read_method(&LWPR::n_projections), "output"_a, "k"_a, "PLS projections of field k")
      .def("weight_sum", read_method(&LWPR::weight_sum), "output"_a, "k"_a, "W, the (forgotten) sum of weights")
      .def_property_readonly("n_updates", read_method(&LWPR::n_updates))
      .def("save", read_method(&LWPR::save), "path"_a)
      .def_static("load", &LWPR::load, "path"_a);

  // The base class's update_sequence and evaluate_stream take these models' own lock, exclusively.
  const ExclusiveRunner exclusive = [](py::handle owner, const std::function<void()>& f) { writing(owner, f); };
  register_exclusive_runner(typeid(IncrementalGP), exclusive);
  register_exclusive_runner(typeid(LocalGPSet), exclusive);
  register_exclusive_runner(typeid(SSGPR), exclusive);
  register_exclusive_runner(typeid(LWPR), exclusive);
}

void bind_fitting(py::module_& m) {
  m.def(
      "log_marginal_likelihood",
      [](const Kernel& kernel, const MatrixRef& X, const MatrixRef& Y) {
        Vector g;
        const double v = log_marginal_likelihood(kernel, X, Y, &g);
        return py::make_tuple(v, g);
      },
      "kernel"_a, "X"_a, "Y"_a, R"(Log marginal likelihood of (X (N, D), Y (N, M) or (N,)) under kernel.

Returns
-------
value : float
    Summed over the M outputs.
grad : (n_params,) ndarray
    With respect to kernel.log_params.)");

  py::class_<HyperparameterFit>(m, "HyperparameterFit", "Result of fit_hyperparameters; unpacks as (kernel, value).")
      .def_property_readonly("kernel", [](const HyperparameterFit& f) { return f.kernel->clone(); })
      .def_readonly("log_marginal_likelihood", &HyperparameterFit::log_marginal_likelihood)
      .def_readonly("n_evaluations", &HyperparameterFit::n_evaluations)
      .def_readonly("start_values", &HyperparameterFit::start_values, "best value reached from each start")
      .def_readonly("start_status", &HyperparameterFit::start_status, "NLopt result of each start")
      .def("__iter__", [](const HyperparameterFit& f) {
        return py::iter(py::make_tuple(py::cast(f.kernel->clone()), f.log_marginal_likelihood));
      });

  m.def(
      "fit_hyperparameters",
      [](const MatrixRef& X, const MatrixRef& Y, const Kernel& kernel0, int restarts, std::uint64_t seed,
         const py::object& lower, const py::object& upper, int max_evaluations) {
        HyperparameterFitConfig s;
        s.restarts = restarts;
        s.seed = seed;
        s.lower = as_vector(lower, "lower");
        s.upper = as_vector(upper, "upper");
        s.max_evaluations = max_evaluations;
        py::gil_scoped_release release;
        return fit_hyperparameters(X, Y, kernel0, s);
      },
      "X"_a, "Y"_a, "kernel0"_a, "restarts"_a = HyperparameterFitConfig{}.restarts,
      "seed"_a = HyperparameterFitConfig{}.seed, "lower"_a = HyperparameterFitConfig{}.lower[0],
      "upper"_a = HyperparameterFitConfig{}.upper[0], "max_evaluations"_a = HyperparameterFitConfig{}.max_evaluations,
      R"(Maximise the log marginal likelihood over the kernel's hyperparameters.

NLopt LD_LBFGS with the analytic gradient, in log space, inside box bounds;
one start from kernel0 (clipped into the bounds) and `restarts` more drawn
uniformly in the log bounds with `seed` (scikit-learn's scheme).

Parameters
----------
X : (N, D) array_like
Y : (N, M) or (N,) array_like
kernel0 : Kernel
restarts : int
seed : int
lower, upper : float or (n_params,) array_like
    Bounds in natural units (not logs), > 0.
max_evaluations : int
    Per start.

Returns
-------
HyperparameterFit
    ``kernel, value = fit_hyperparameters(...)``.)");

  m.def(
      "select_subset",
      [](const MatrixRef& X, Index n, const std::string& method, std::uint64_t seed, Index max_iterations,
         Index n_init) {
        const SubsetMethod sm = parse_subset_method("method", method);
        std::vector<Index> idx;
        {
          py::gil_scoped_release release;
          idx = select_subset(X, n, sm, seed, max_iterations, n_init);
        }
        return index_array(idx);
      },
      "X"_a, "n"_a, "method"_a = "kmeans", "seed"_a = 0, "max_iterations"_a = 100, "n_init"_a = 4,
      R"(Indices of n training points out of the rows of X (pam_vrc paper).

Parameters
----------
X : (N, D) array_like
n : int
    1 <= n <= N.
method : {"random", "equidistant", "kmeans"}
    "equidistant" takes every (N/n)-th row (deterministic); "kmeans" the
    member of each k-means cluster nearest its centroid (k-means++ starts).
seed : int
max_iterations, n_init : int
    Lloyd iterations per run and k-means runs (the best is kept).

Returns
-------
(n,) int64 ndarray
    Distinct, ascending.)");
}

}  // namespace

namespace {

// IncrementalGPConfig and LocalGPSetConfig, each bound once: defaults come
// from the structs (py::init<>()), and the model constructors read theirs
// from the same structs.
void bind_configs(py::module_& m) {
  py::class_<IncrementalGPConfig>(m, "IncrementalGPConfig",
                                  "Settings of an IncrementalGP (incremental_gp.h); defaults as the C++ struct.")
      .def(py::init<>())
      .def_readwrite("max_points", &IncrementalGPConfig::max_points,
                     "capacity N_max (points), >= 1; memory N_max²/2 doubles, allocated at construction")
      .def_readwrite("n_outputs", &IncrementalGPConfig::n_outputs, "output dimension M, >= 1")
      .def_readwrite("n_inputs", &IncrementalGPConfig::n_inputs,
                     "input dimension D, >= 0; 0 takes the kernel's (LinearKernel needs it set)")
      .def_property(
          "mode", [](const IncrementalGPConfig& c) { return to_string(c.mode); },
          [](IncrementalGPConfig& c, const std::string& v) { c.mode = parse_update_mode("mode", v); },
          "'inverse' (K_y⁻¹ by block inversion, the tracking paper's) or 'cholesky' (more stable at low noise)")
      .def_property(
          "drop", [](const IncrementalGPConfig& c) { return to_string(c.drop); },
          [](IncrementalGPConfig& c, const std::string& v) { c.drop = parse_drop_policy("drop", v); },
          "which point update() replaces once full: 'oldest' or 'least_change'")
      .def_readwrite("refactor_every", &IncrementalGPConfig::refactor_every,
                     "rebuild from scratch after this many updates (count), >= 0; 0: only when the drift check fails")
      .def_readwrite("refactor_lag", &IncrementalGPConfig::refactor_lag,
                     "updates (count), in [0, 100000]: 0 rebuilds inside the update that asks; > 0 rebuilds in a "
                     "worker thread, swapped in after this many updates plus the replay of those since")
      .def_readwrite("check_tolerance", &IncrementalGPConfig::check_tolerance,
                     "threshold of the drift check (relative, dimensionless), > 0")
      .def_readwrite("variance_floor", &IncrementalGPConfig::variance_floor,
                     "lower bound on the predictive variance, >= 0 (squared output units)");

  py::class_<LocalGPSetConfig>(m, "LocalGPSetConfig", "Settings of a LocalGPSet (local_gp_set.h); defaults as the C++ struct.")
      .def(py::init<>())
      .def_readwrite("max_models", &LocalGPSetConfig::max_models, "maximum number of local models K_max, >= 1")
      .def_readwrite("min_closeness", &LocalGPSetConfig::min_closeness,
                     "in [0, 1] (kernel similarity): a point less close than this to every model opens a new one")
      .def_readwrite("n_pred", &LocalGPSetConfig::n_pred, "models blended per prediction, 1 <= n_pred <= max_models")
      .def_readwrite("model", &LocalGPSetConfig::model,
                     "IncrementalGPConfig of every local model (max_points: points per model; n_outputs, n_inputs: "
                     "the set's); a reference, so c.model.mode = 'cholesky' changes c");
}

}  // namespace

// MinimizerConfig and the algorithm names (bounded_minimizer.h): the solver
// settings of the VRC controller and of studies over NLopt's algorithms.
void bind_minimizer(py::module_& m) {
  py::class_<MinimizerConfig>(m, "MinimizerConfig",
                              "Settings of a bounded NLopt solve (bounded_minimizer.h); defaults as the C++ struct.")
      .def(py::init<>())
      .def_readwrite("algorithm", &MinimizerConfig::algorithm,
                     "NLopt's name without NLOPT_: 'LD_MMA', 'LD_SLSQP', 'LD_LBFGS', 'LN_COBYLA', 'LN_BOBYQA', "
                     "'GN_DIRECT_L', ... (minimizer_algorithms() lists them)")
      .def_readwrite("max_evaluations", &MinimizerConfig::max_evaluations, "objective calls per solve, >= 1")
      .def_readwrite("max_seconds", &MinimizerConfig::max_seconds, "wall time per solve, s, >= 0 (0 = no cap)")
      .def_readwrite("ftol_rel", &MinimizerConfig::ftol_rel, "relative tolerance on the objective, >= 0")
      .def_readwrite("xtol_rel", &MinimizerConfig::xtol_rel, "relative tolerance on x, >= 0");
  m.def("minimizer_algorithms", &BoundedMinimizer::algorithm_names, "The NLopt algorithm names MinimizerConfig takes.");
}

void bind_gp(py::module_& m) {
  bind_configs(m);
  bind_minimizer(m);
  bind_kernels(m);
  bind_models(m);
  bind_fitting(m);
}

}  // namespace myoctl::bindings
