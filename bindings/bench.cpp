// myoctl._bench: C++ timing helpers for benchmarks/gp_bench.py, a module of
// its own so the production module myoctl._core carries no benchmark code.
// Built with MYOCTL_BUILD_BENCHMARKS into the build tree's package, never
// installed. Every measurement is taken in C++ with a monotonic clock, per
// call, with the GIL released; the models come from myoctl._core (imported
// first, so their types are known here).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <thread>

#include "bindings.h"
#include "myoctl/core/errors.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/core/timer.h"
#include "myoctl/ds/gaussian_mixture_regression.h"
#include "myoctl/ds/reaching_modulation.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/kernel.h"

namespace myoctl::bindings {
namespace {

using namespace myoctl::gp;
using namespace pybind11::literals;

// CPU seconds this thread has run (CLOCK_THREAD_CPUTIME_ID). A call's
// thread-CPU time is its wall time without the time the thread was not
// running: on a shared 2-core VM a preemption adds milliseconds to the wall
// time of any call, which says nothing about the call's own worst case (the
// hypervisor's steal time of the vCPU stays in it: the guest cannot see it
// per thread). It does not count a wait either (a blocking refactor's wait on its worker):
// the benchmark reports those separately (refactor_wait_s).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Seconds of timed(x_i, y_i) for each row pair of X and Y, each followed by
// an untimed after(); the GIL is released throughout. Column 0: wall time;
// with thread_cpu, column 1: the call's thread-CPU time.
template <class Timed, class After>
Matrix time_rows(const MatrixRef& X, const MatrixRef& Y, Timed timed, After after, bool thread_cpu = false) {
  check_shape("Y", Y, X.rows(), -1);
  Matrix t(X.rows(), thread_cpu ? 2 : 1);
  Vector x(X.cols()), y(Y.cols());
  py::gil_scoped_release release;
  for (Index i = 0; i < X.rows(); ++i) {
    x = X.row(i).transpose();
    y = Y.row(i).transpose();
    // The thread-CPU reads nest inside the wall-clock ones, so a call's
    // thread-CPU time never includes time outside its wall time (a vCPU
    // stolen between two reads counts on both clocks or on neither).
    Timer timer;
    const double cpu0 = thread_cpu ? thread_cpu_seconds() : 0.0;
    timed(x, y);
    const double cpu1 = thread_cpu ? thread_cpu_seconds() : 0.0;
    t(i, 0) = timer.seconds();
    if (thread_cpu) t(i, 1) = cpu1 - cpu0;
    after();
  }
  return t;
}

// time_rows' result as Python sees it: (n,) wall seconds, or (n, 2) wall and
// thread-CPU seconds.
py::object as_times(const Matrix& t) {
  return t.cols() == 1 ? py::cast(Vector(t.col(0))) : py::cast(t);
}

// The untimed after() of a paced loop: call i starts at start + i * period
// (it sleeps until then), as a robot's learner would be called; period 0:
// back to back.
class Pacer {
 public:
  explicit Pacer(double period_s)
      : period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(period_s))),
        start_(std::chrono::steady_clock::now()) {}
  void operator()() {
    if (period_.count() > 0) std::this_thread::sleep_until(start_ + (++i_) * period_);
  }

 private:
  std::chrono::steady_clock::duration period_;
  std::chrono::steady_clock::time_point start_;
  Index i_ = 0;
};

// Seconds of each prediction of `model` (an OnlineRegressor, or a
// GaussianProcess with its own workspace) at the rows of X, the mean alone
// when with_variance is false; the GIL is released.
template <class Model>
Vector time_predictions(Model& model, const MatrixRef& X, bool with_variance) {
  check_shape("X", X, -1, model.n_inputs());
  Vector t(X.rows()), x(X.cols()), mean(model.n_outputs());
  double sink = 0.0;
  py::gil_scoped_release release;
  for (Index i = 0; i < X.rows(); ++i) {
    x = X.row(i).transpose();
    Timer timer;
    if (with_variance) {
      sink += model.predict_into(x, mean);
    } else {
      model.predict_mean_into(x, mean);
    }
    t[i] = timer.seconds();
    sink += mean[0];
  }
  t[0] += 0.0 * sink;
  return t;
}

void bind_gp_timing(py::module_& m) {
  m.def(
      "memory_pass",
      [](Index n_doubles, int repeats) {
        check_at_least("n_doubles", n_doubles, 1);
        Vector buf = Vector::Random(n_doubles);
        double best_read = 1e300, best_rw = 1e300, sink = 0.0;
        {
          py::gil_scoped_release release;
          for (int r = 0; r < repeats; ++r) {
            Timer t;
            sink += buf.sum();
            best_read = std::min(best_read, t.seconds());
            t.restart();
            buf *= 1.0000001;
            best_rw = std::min(best_rw, t.seconds());
          }
        }
        return py::make_tuple(best_read, best_rw, sink);
      },
      "n_doubles"_a, "repeats"_a = 10,
      "Best-of-repeats seconds for one read pass and one read+write pass over n_doubles doubles.");

  m.def(
      "time_add",
      [](IncrementalGP& g, const MatrixRef& X, const MatrixRef& Y) {
        return as_times(time_rows(X, Y, [&g](const Vector& x, const Vector& y) { g.add(x, y); },
                                  [&g] { g.remove(g.size() - 1); }));
      },
      "gp"_a, "X"_a, "Y"_a, "Seconds of each add() (each followed by an untimed remove of the new slot).");

  m.def(
      "time_update",
      [](OnlineRegressor& model, const MatrixRef& X, const MatrixRef& Y, double period_s, bool thread_cpu) {
        check_non_negative("period_s", period_s);
        return as_times(time_rows(X, Y, [&model](const Vector& x, const Vector& y) { model.update(x, y); },
                                  Pacer(period_s), thread_cpu));
      },
      "model"_a, "X"_a, "Y"_a, "period_s"_a = 0.0, "thread_cpu"_a = false,
      "Seconds of each update() (for a full IncrementalGP: a replace); period_s > 0 paces the calls as a control "
      "loop of that period (s). thread_cpu=True: an (n, 2) array, wall and thread-CPU seconds (the call's cost "
      "without the time its thread was preempted).");

  m.def(
      "time_rank_one",
      [](Index n, Index count, double period_s, bool thread_cpu) {
        check_at_least("n", n, 1);
        check_at_least("count", count, 1);
        check_non_negative("period_s", period_s);
        // The machine's own jitter for a step of an inverse update's size: a
        // fixed symmetric rank-one update of an n×n matrix (the O(n²) memory
        // pass of Eq. 6), paced like time_update. A learner cannot have a
        // worst case below this reference's.
        Matrix Q = Matrix::Identity(n, n);
        const Vector v = Vector::Constant(n, 1e-3);
        const Matrix none(count, 0);  // count timed calls without data
        Matrix t = time_rows(none, none, [&](const Vector&, const Vector&) {
          Q.selfadjointView<Eigen::Lower>().rankUpdate(v, -1e-9);
        }, Pacer(period_s), thread_cpu);
        t(0, 0) += 0.0 * Q(n - 1, 0);
        return as_times(t);
      },
      "n"_a, "count"_a, "period_s"_a = 0.0, "thread_cpu"_a = false,
      "Seconds of each of `count` fixed rank-one updates of an n×n matrix, paced by period_s as time_update: the "
      "machine's jitter floor for an O(n²) step; thread_cpu as time_update.");

  m.def("time_predict", &time_predictions<OnlineRegressor>, "model"_a, "X"_a, "with_variance"_a = true,
        "Seconds of each allocation-free prediction: predict_into (mean and variance), or predict_mean_into with "
        "with_variance=False.");
  m.def("time_gp_predict", &time_predictions<GaussianProcess>, "model"_a, "X"_a, "with_variance"_a = true,
        "time_predict for a fitted GaussianProcess (its own workspace).");

  m.def(
      "time_refit",
      [](const Kernel& kernel, const MatrixRef& X, const MatrixRef& Y, int repeats) {
        Vector t(repeats);
        py::gil_scoped_release release;
        for (int r = 0; r < repeats; ++r) {
          GaussianProcess g(kernel);
          Timer timer;
          g.fit(X, Y);
          t[r] = timer.seconds();
        }
        return t;
      },
      "kernel"_a, "X"_a, "Y"_a, "repeats"_a = 3, "Seconds of each from-scratch GaussianProcess.fit (Cholesky).");
}

void bind_ds_timing(py::module_& m) {
  m.def(
      "time_ds_control_step",
      [](const ds::GaussianMixtureRegression& gmr, ds::ReachingModulation& modulation, const MatrixRef& states,
         const VectorRef& theta, const VectorRef& theta_d, const VectorRef& theta_goal, const MatrixRef& J_x_theta) {
        // The acceleration model (Eqs. 3-4, tau = 1): inputs (x, x_d), output x_dd.
        const Index n = modulation.n_task();
        if (gmr.n_inputs() != 2 * n || gmr.n_outputs() != n) {
          throw std::invalid_argument("gmr: expected an acceleration model, inputs (x, x_d) of 2 x " +
                                      std::to_string(n) + " and outputs x_dd of " + std::to_string(n));
        }
        check_shape("states", states, -1, 2 * n);
        auto ws = gmr.workspace();
        Vector state(2 * n), acc(n), x_d_model(n), out(modulation.n_joints());
        Vector t(states.rows());
        py::gil_scoped_release release;
        for (Index i = 0; i < states.rows(); ++i) {
          state = states.row(i).transpose();
          Timer timer;
          gmr.predict(state, ws, acc);
          x_d_model = state.tail(n) + acc;
          modulation.step(theta, theta_d, theta_goal, x_d_model, J_x_theta, out);
          t[i] = timer.seconds();
        }
        return t;
      },
      "gmr"_a, "modulation"_a, "states"_a, "theta"_a, "theta_d"_a, "theta_goal"_a, "J_x_theta"_a,
      "Seconds of each ds_reaching control step at the rows of states (x, x_d): the acceleration model's GMR, "
      "x_d^m = x_d + x_dd, and ReachingModulation.step with the given joint state and Jacobian.");
}

}  // namespace
}  // namespace myoctl::bindings

PYBIND11_MODULE(_bench, m) {
  m.doc() = "C++ timing helpers for benchmarks/gp_bench.py (private; not installed)";
  pybind11::module_::import("myoctl._core");
  myoctl::bindings::bind_gp_timing(m);
  myoctl::bindings::bind_ds_timing(m);
}
