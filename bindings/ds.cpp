// myoctl._core.ds: Gaussian mixture models and Gaussian mixture regression,
// the task models of the ds_reaching method.
//
// Threading: a GaussianMixture and a GaussianMixtureRegression are immutable
// once built (gaussian_mixture.h, gaussian_mixture_regression.h): every
// method is safe from several Python threads at once. Each GMR call makes its
// own workspace, so the binding needs no lock. A ReachingModulation is not
// thread-safe (step advances gamma); its methods keep the GIL, so Python
// threads call it one at a time.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "myoctl/core/errors.h"
#include "myoctl/ds/gaussian_mixture.h"
#include "myoctl/ds/gaussian_mixture_regression.h"
#include "myoctl/ds/reaching_modulation.h"
#include "myoctl/ds/task_model.h"

namespace myoctl::bindings {
namespace {

using namespace myoctl::ds;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A (K, D, D) array of the covariances.
py::array_t<double> covariance_array(const GaussianMixture& g) {
  const Index K = g.n_components(), D = g.n_dims();
  py::array_t<double> out({static_cast<py::ssize_t>(K), static_cast<py::ssize_t>(D), static_cast<py::ssize_t>(D)});
  auto a = out.mutable_unchecked<3>();
  for (Index k = 0; k < K; ++k) {
    for (Index i = 0; i < D; ++i) {
      for (Index j = 0; j < D; ++j) a(k, i, j) = g.covariance(k)(i, j);
    }
  }
  return out;
}

std::vector<Matrix> covariances_arg(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 3 || a.shape(1) != a.shape(2)) {
    throw std::invalid_argument("covariances: expected a (K, D, D) array");
  }
  std::vector<Matrix> out;
  auto r = a.unchecked<3>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    Matrix c(a.shape(1), a.shape(2));
    for (py::ssize_t i = 0; i < a.shape(1); ++i) {
      for (py::ssize_t j = 0; j < a.shape(2); ++j) c(i, j) = r(k, i, j);
    }
    out.push_back(std::move(c));
  }
  return out;
}

// x as one point (1-D, dim n) or rows of points (2-D, (N, n)).
bool is_batch(const py::array& x, const std::string& name, Index n) {
  if (x.ndim() == 1) return false;
  if (x.ndim() == 2) return true;
  throw std::invalid_argument(name + ": expected a point of " + std::to_string(n) + " values or an (N, " +
                              std::to_string(n) + ") array");
}

void bind_config(py::module_& m) {
  const GaussianMixtureConfig d;
  py::class_<GaussianMixtureConfig>(m, "GaussianMixtureConfig", "Settings of an EM fit (gaussian_mixture.h).")
      .def(py::init([](Index n_components, Index max_iterations, double tolerance, double covariance_floor,
                       Index n_init, Index kmeans_iterations, std::uint64_t seed) {
             GaussianMixtureConfig c{n_components, max_iterations, tolerance, covariance_floor, n_init,
                                     kmeans_iterations, seed};
             validate(c);
             return c;
           }),
           py::arg("n_components") = d.n_components, py::arg("max_iterations") = d.max_iterations,
           py::arg("tolerance") = d.tolerance, py::arg("covariance_floor") = d.covariance_floor,
           py::arg("n_init") = d.n_init, py::arg("kmeans_iterations") = d.kmeans_iterations, py::arg("seed") = d.seed)
      .def_readwrite("n_components", &GaussianMixtureConfig::n_components, "K, >= 1")
      .def_readwrite("max_iterations", &GaussianMixtureConfig::max_iterations, "EM iterations per seed, >= 1")
      .def_readwrite("tolerance", &GaussianMixtureConfig::tolerance,
                     "nats per sample, >= 0: EM stops when the objective rises by less")
      .def_readwrite("covariance_floor", &GaussianMixtureConfig::covariance_floor,
                     "> 0, relative to each dimension's variance: the prior that keeps every covariance positive "
                     "definite")
      .def_readwrite("n_init", &GaussianMixtureConfig::n_init, "k-means++ seeds tried, >= 1 (the best is kept)")
      .def_readwrite("kmeans_iterations", &GaussianMixtureConfig::kmeans_iterations,
                     "Lloyd iterations after the k-means++ seeding, >= 0 (0: the seeding alone)")
      .def_readwrite("seed", &GaussianMixtureConfig::seed, "seed of the k-means++ draws")
      .def("validate", [](const GaussianMixtureConfig& c) { validate(c); },
           "ValueError naming the first field out of range.");
}

void bind_mixture(py::module_& m) {
  py::class_<GaussianMixture>(m, "GaussianMixture",
                              "A Gaussian mixture with full covariances (gaussian_mixture.h). Immutable; thread-safe.")
      .def(py::init([](const Vector& weights, const Matrix& means,
                       const py::array_t<double, py::array::c_style | py::array::forcecast>& covariances) {
             return GaussianMixture(weights, means, covariances_arg(covariances));
           }),
           py::arg("weights"), py::arg("means"), py::arg("covariances"),
           "weights (K,) summing to 1, means (K, D), covariances (K, D, D) symmetric positive definite.")
      .def_property_readonly("n_components", &GaussianMixture::n_components)
      .def_property_readonly("n_dims", &GaussianMixture::n_dims)
      .def_property_readonly("weights", &GaussianMixture::weights)
      .def_property_readonly("means", &GaussianMixture::means, "(K, D)")
      .def_property_readonly("covariances", &covariance_array, "(K, D, D)")
      .def_property_readonly("n_parameters", &GaussianMixture::n_parameters, "free parameters, for the BIC")
      .def_property_readonly("history", &GaussianMixture::history,
                             "the EM objective after each iteration of the kept seed (empty if given directly)")
      .def_property_readonly("converged", &GaussianMixture::converged)
      .def(
          "log_density",
          [](const GaussianMixture& g, const py::array_t<double, py::array::forcecast>& x) -> py::object {
            if (!is_batch(x, "x", g.n_dims())) return py::float_(g.log_density(x.cast<Vector>()));
            return py::cast(g.log_density_rows(x.cast<RowMajor>()));
          },
          py::arg("x"), "log p(x) of one point (D,) or of each row of (N, D).")
      .def("log_likelihood", [](const GaussianMixture& g, const RowMajor& X) { return g.log_likelihood(X); },
           py::arg("X"), "sum of log p over the rows of X (N, D).")
      .def("responsibilities", [](const GaussianMixture& g, const RowMajor& X) { return g.responsibilities(X); },
           py::arg("X"), "p(k | x) for each row of X: (N, K).")
      .def("bic", [](const GaussianMixture& g, const RowMajor& X) { return g.bic(X); }, py::arg("X"),
           "-2 log L(X) + n_parameters ln N.")
      .def("sample", &GaussianMixture::sample, py::arg("n"), py::arg("seed") = 0, "(n, D) draws, deterministic per seed.")
      .def("save", &GaussianMixture::save, py::arg("path"))
      .def_static("load", [](const std::string& path) { return GaussianMixture::load(path); }, py::arg("path"))
      .def("__repr__", [](const GaussianMixture& g) {
        return "GaussianMixture(n_components=" + std::to_string(g.n_components()) + ", n_dims=" + std::to_string(g.n_dims()) +
               ")";
      });

  m.def(
      "fit_gaussian_mixture",
      [](const RowMajor& X, const GaussianMixtureConfig& config) { return fit_gaussian_mixture(X, config); },
      py::arg("X"), py::arg("config") = GaussianMixtureConfig(),
      "EM fit of the rows of X (N, D) with k-means++ seeding (gaussian_mixture.h).");
  m.def(
      "fit_gaussian_mixture_by_progress",
      [](const RowMajor& X, const Vector& progress, const GaussianMixtureConfig& config) {
        return fit_gaussian_mixture_by_progress(X, progress, config);
      },
      py::arg("X"), py::arg("progress"), py::arg("config") = GaussianMixtureConfig(),
      "EM fit of the rows of X (N, D) from the time-based start: row n in component floor(progress[n] K), "
      "progress in [0, 1] (gaussian_mixture.h).");

  py::class_<BicSelection>(m, "BicSelection", "fit_gaussian_mixture_bic's result.")
      .def_property_readonly("model", [](const BicSelection& s) { return GaussianMixture(*s.model); }, "the winner")
      .def_readonly("bic", &BicSelection::bic, "BIC of K = 1, 2, ...")
      .def_readonly("n_components", &BicSelection::n_components, "the winner's K");
  m.def(
      "fit_gaussian_mixture_bic",
      [](const RowMajor& X, Index max_components, const GaussianMixtureConfig& config,
         const std::optional<Vector>& progress) {
        return fit_gaussian_mixture_bic(X, max_components, config, progress ? *progress : Vector());
      },
      py::arg("X"), py::arg("max_components"), py::arg("config") = GaussianMixtureConfig(),
      py::arg("progress") = py::none(),
      "Fits K = 1 .. max_components (config but its n_components) and keeps the smallest BIC; with progress "
      "(one value in [0, 1] per row) each K from the time-based start (fit_gaussian_mixture_by_progress).");
}

void bind_regression(py::module_& m) {
  using Gmr = GaussianMixtureRegression;
  py::class_<Gmr>(m, "GaussianMixtureRegression",
                  "The conditional of a GaussianMixture's outputs given its inputs (gaussian_mixture_regression.h). "
                  "Immutable; thread-safe.")
      .def(py::init<const GaussianMixture&, std::vector<Index>, std::vector<Index>>(), py::arg("joint"),
           py::arg("inputs"), py::arg("outputs"),
           "inputs, outputs: disjoint lists of dimensions of joint (others are marginalised out).")
      .def_property_readonly("n_inputs", &Gmr::n_inputs)
      .def_property_readonly("n_outputs", &Gmr::n_outputs)
      .def_property_readonly("n_components", &Gmr::n_components)
      .def_property_readonly("inputs", &Gmr::inputs)
      .def_property_readonly("outputs", &Gmr::outputs)
      .def(
          "predict",
          [](const Gmr& g, const py::array_t<double, py::array::forcecast>& x, bool return_covariance) -> py::object {
            auto ws = g.workspace();
            if (!is_batch(x, "x", g.n_inputs())) {
              const Vector xv = x.cast<Vector>();
              Vector mean(g.n_outputs());
              if (!return_covariance) {
                g.predict(xv, ws, mean);
                return py::cast(mean);
              }
              Matrix cov(g.n_outputs(), g.n_outputs());
              g.predict(xv, ws, mean, cov);
              return py::make_tuple(mean, cov);
            }
            const RowMajor X = x.cast<RowMajor>();
            check_shape("x", X, -1, g.n_inputs());
            Matrix means(X.rows(), g.n_outputs());
            Vector mean(g.n_outputs());
            if (!return_covariance) {
              for (Index n = 0; n < X.rows(); ++n) {
                g.predict(X.row(n).transpose(), ws, mean);
                means.row(n) = mean.transpose();
              }
              return py::cast(means);
            }
            py::array_t<double> covs({static_cast<py::ssize_t>(X.rows()), static_cast<py::ssize_t>(g.n_outputs()),
                                      static_cast<py::ssize_t>(g.n_outputs())});
            auto c = covs.mutable_unchecked<3>();
            Matrix cov(g.n_outputs(), g.n_outputs());
            for (Index n = 0; n < X.rows(); ++n) {
              g.predict(X.row(n).transpose(), ws, mean, cov);
              means.row(n) = mean.transpose();
              for (Index i = 0; i < cov.rows(); ++i) {
                for (Index j = 0; j < cov.cols(); ++j) c(n, i, j) = cov(i, j);
              }
            }
            return py::make_tuple(means, covs);
          },
          py::arg("x"), py::arg("return_covariance") = false,
          "The regression mean at x (n_inputs,) or at each row of x (N, n_inputs); with return_covariance, "
          "(mean, covariance) where covariance is that of the whole conditional mixture.")
      .def(
          "predict_with_jacobian",
          [](const Gmr& g, const Vector& x) {
            auto ws = g.workspace();
            Vector mean(g.n_outputs());
            Matrix J(g.n_outputs(), g.n_inputs());
            g.predict_with_jacobian(x, ws, mean, J);
            return py::make_tuple(mean, J);
          },
          py::arg("x"), "(mean, J_mean_x = d mean / dx (n_outputs, n_inputs)) at one point.")
      .def(
          "weights",
          [](const Gmr& g, const Vector& x) {
            auto ws = g.workspace();
            Vector mean(g.n_outputs());
            g.predict(x, ws, mean);
            return Vector(g.weights(ws));
          },
          py::arg("x"), "h_k(x): each component's share of the prediction at x (sums to 1).");
}

void bind_modulation(py::module_& m) {
  const ReachingModulationConfig d;
  py::class_<ReachingModulationConfig>(m, "ReachingModulationConfig",
                                       "Settings of a ReachingModulation (reaching_modulation.h); per control step.")
      .def(py::init([](double alpha, double beta, double alpha_gamma, double gamma0, double min_joint_weight) {
             ReachingModulationConfig c{alpha, beta, alpha_gamma, gamma0, min_joint_weight};
             validate(c);
             return c;
           }),
           py::arg("alpha") = d.alpha, py::arg("beta") = d.beta, py::arg("alpha_gamma") = d.alpha_gamma,
           py::arg("gamma0") = d.gamma0, py::arg("min_joint_weight") = d.min_joint_weight)
      .def_readwrite("alpha", &ReachingModulationConfig::alpha, "Eq. 5 damping gain per step, in (0, 1] (paper 0.12)")
      .def_readwrite("beta", &ReachingModulationConfig::beta, "Eq. 5 stiffness over alpha per step, > 0 (paper 0.06)")
      .def_readwrite("alpha_gamma", &ReachingModulationConfig::alpha_gamma,
                     "Eq. 6 gain per step, in (0, 1] (paper 0.06)")
      .def_readwrite("gamma0", &ReachingModulationConfig::gamma0, "gamma at reset, in [0, 1] (paper 1)")
      .def_readwrite("min_joint_weight", &ReachingModulationConfig::min_joint_weight,
                     "floor on 1 - gamma, in (0, 1] (ours: keeps the blend regular at gamma = 1)")
      .def("validate", [](const ReachingModulationConfig& c) { validate(c); },
           "ValueError naming the first field out of range.");

  py::class_<ReachingModulation>(m, "ReachingModulation",
                                 "The spring-damper attractor blended with a task model's velocity by weighted "
                                 "damped least squares (reaching_modulation.h). One thread at a time.")
      .def(py::init<const Vector&, const Vector&, const ReachingModulationConfig&>(), py::arg("joint_weight"),
           py::arg("task_weight"), py::arg("config") = ReachingModulationConfig(),
           "joint_weight: diagonal of W_theta_bar (n_joints,); task_weight: diagonal of W_x_bar (n_task,).")
      .def_property_readonly("n_joints", &ReachingModulation::n_joints)
      .def_property_readonly("n_task", &ReachingModulation::n_task)
      .def_property_readonly("config", &ReachingModulation::config)
      .def_property_readonly("gamma", &ReachingModulation::gamma, "gamma for the next step")
      .def_property_readonly("gamma_rate", &ReachingModulation::gamma_rate)
      .def_property_readonly("spring_velocity", &ReachingModulation::spring_velocity, "theta_d^s of the last step")
      .def("reset", &ReachingModulation::reset, "gamma = gamma0, its rate 0: the start of a motion.")
      .def(
          "step",
          [](ReachingModulation& r, const Vector& theta, const Vector& theta_d, const Vector& theta_goal,
             const Vector& x_d_model, const Matrix& J_x_theta) {
            Vector out(r.n_joints());
            r.step(theta, theta_d, theta_goal, x_d_model, J_x_theta, out);
            return out;
          },
          py::arg("theta"), py::arg("theta_d"), py::arg("theta_goal"), py::arg("x_d_model"), py::arg("J_x_theta"),
          "The commanded joint velocity (rad per step) of one control step; gamma then advances.");
}

void bind_task_model(py::module_& m) {
  py::enum_<TaskModelKind>(m, "TaskModelKind", "Which task model (task_model.h).")
      .value("VELOCITY", TaskModelKind::kVelocity, "x_d^m = F(t) (Eq. 2); mixture over (t, x_d)")
      .value("ACCELERATION", TaskModelKind::kAcceleration,
             "x_d^m = x_d + tau F(x, x_d) (Eqs. 3-4); mixture over (x, x_d, x_dd)");
  py::class_<TaskModel>(m, "TaskModel",
                        "The end-effector velocity a ds_reaching motion follows, from a GMR of the demonstrations "
                        "(task_model.h). Immutable; thread-safe.")
      .def(py::init<const GaussianMixture&, TaskModelKind, Index, double>(), py::arg("joint"), py::arg("kind"),
           py::arg("n_task"), py::arg("tau") = 1.0,
           "joint: a mixture over (t, x_d) (VELOCITY) or (x, x_d, x_dd) relative to the target (ACCELERATION); "
           "tau > 0, steps.")
      .def_property_readonly("kind", &TaskModel::kind)
      .def_property_readonly("n_task", &TaskModel::n_task)
      .def_property_readonly("tau", &TaskModel::tau)
      .def_property_readonly("regression", &TaskModel::regression, py::return_value_policy::reference_internal)
      .def(
          "velocity",
          [](const TaskModel& t, double time, const Vector& x, const Vector& x_d) {
            auto ws = t.workspace();
            Vector out(t.n_task());
            t.velocity(time, x, x_d, ws, out);
            return out;
          },
          py::arg("t"), py::arg("x"), py::arg("x_d"),
          "x_d^m (n_task,): the velocity model reads t (steps), the acceleration model x and x_d (relative to the "
          "target, per step).");
}

}  // namespace

void bind_ds(py::module_& m) {
  bind_config(m);
  bind_mixture(m);
  bind_regression(m);
  bind_modulation(m);
  bind_task_model(m);
}

}  // namespace myoctl::bindings
