#include "archived_classes.h"

#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "file_bytes.h"
#include "myoctl/bodyscheme/body_scheme.h"
#include "myoctl/bodyscheme/local_model.h"
#include "myoctl/core/online_regressor.h"
#include "myoctl/ds/gaussian_mixture.h"
#include "myoctl/ds/gaussian_mixture_regression.h"
#include "myoctl/gp/gaussian_process.h"
#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/linear_kernel.h"
#include "myoctl/gp/local_gp_set.h"
#include "myoctl/gp/lwpr.h"
#include "myoctl/gp/ridge_kernel.h"
#include "myoctl/gp/se_kernel.h"
#include "myoctl/gp/ssgpr.h"
#include "myoctl/reservoir/bayesian_linear_regression.h"
#include "myoctl/reservoir/echo_state_network.h"
#include "myoctl/reservoir/hebbian_pca.h"
#include "myoctl/reservoir/pcesn.h"
#include "myoctl/reservoir/ridge_readout.h"

namespace myoctl::test {
namespace {

constexpr Index kD = 2;  // input dimension of the small models

// A smooth 2-D target, sampled at a deterministic sequence of points.
Vector sample_x(int i) { return (Vector(kD) << 0.37 * i - 1.1, 0.91 * ((i * 7) % 5) - 1.6).finished(); }
Vector sample_y(const Vector& x, Index m) {
  Vector y(m);
  for (Index k = 0; k < m; ++k) y[k] = std::sin(x[0] + static_cast<double>(k)) + 0.3 * x[1];
  return y;
}

void train(OnlineRegressor& model, int n) {
  for (int i = 0; i < n; ++i) {
    const Vector x = sample_x(i);
    model.update(x, sample_y(x, model.n_outputs()));
  }
}

// An online learner that loaded is used: predict, update, predict. A model
// whose (resealed, edited) state is valid but extreme — finite weights whose
// products overflow — may refuse a call with the learner's own clean error
// (the reservoir learners check a candidate state before they commit it); it
// must never crash, trip a sanitizer, or leave a state that a later call
// crashes on. Such an error ends the use: the model stays as it was.
void use(OnlineRegressor& model) {
  const Vector x = Vector::Constant(model.n_inputs(), 0.25);
  try {
    (void)model.predict(x);
    model.update(x, Vector::Constant(model.n_outputs(), 0.5));
    (void)model.predict(x);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

gp::SEKernel se_kernel() { return gp::SEKernel(Vector::Constant(kD, 0.8), 1.2, 1e-2); }

ArchivedClass incremental_gp(const std::string& variant, gp::UpdateMode mode, gp::DropPolicy drop) {
  return {"IncrementalGP/" + variant,
          [=](const std::string& path) {
            gp::IncrementalGPConfig s;
            s.max_points = 5;
            s.n_outputs = 2;
            s.mode = mode;
            s.drop = drop;
            s.refactor_every = 4;
            gp::IncrementalGP g(se_kernel(), s);
            train(g, 7);  // past capacity: replaced points, a refactor, a pending correction
            g.save(path);
          },
          [](const std::string& path) { use(*gp::IncrementalGP::load(path)); }};
}

ArchivedClass gaussian_process(const std::string& variant, std::function<std::unique_ptr<gp::Kernel>()> kernel) {
  return {"GaussianProcess/" + variant,
          [=](const std::string& path) {
            Matrix X(4, kD), Y(4, 1);
            for (int i = 0; i < 4; ++i) {
              X.row(i) = sample_x(i).transpose();
              Y.row(i) = sample_y(sample_x(i), 1).transpose();
            }
            gp::GaussianProcess g(*kernel());
            g.fit(X, Y);
            g.save(path);
          },
          [](const std::string& path) {
            const gp::GaussianProcess g = gp::GaussianProcess::load(path);
            (void)g.predict(Vector::Constant(g.n_inputs(), 0.25));
          }};
}

ArchivedClass pcesn(const std::string& variant, Index n_components) {
  return {"PCESN/" + variant,
          [=](const std::string& path) {
            reservoir::PcesnConfig c;
            c.n_inputs = 3;
            c.n_outputs = 2;
            c.n_components = n_components;
            c.esn.n_units = 6;
            c.esn.sparsity = 0.5;
            reservoir::PCESN m(c);
            for (int i = 0; i < 5; ++i) {
              const Vector u = (Vector(3) << sample_x(i), 0.1 * i).finished();
              m.update(u, sample_y(sample_x(i), 2));
            }
            m.save(path);
          },
          [](const std::string& path) { use(*reservoir::PCESN::load(path)); }};
}

// A one-joint arm seen by a camera: the base marker at the origin, the link's
// marker 0.3 m out along the link, its frame turned by the joint angle a
// (plus a small deterministic wobble, as noise). A blocked joint stays at 0.4.
std::vector<std::optional<bodyscheme::Pose>> arm_markers(double a, bool blocked, int i) {
  const double q = blocked ? 0.4 : a;
  bodyscheme::Pose link;
  link.rotation = Eigen::AngleAxisd(q + 0.002 * std::sin(3.0 * i), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  link.position = Eigen::Vector3d(0.3 * std::cos(q), 0.3 * std::sin(q), 0.001 * std::cos(5.0 * i));
  return {bodyscheme::Pose{}, link};
}
double arm_action(int i) { return 1.1 * std::sin(1.7 * i); }

bodyscheme::LocalModelConfig small_local_config() {
  bodyscheme::LocalModelConfig c;
  c.sigma_translation = 0.005;
  c.sigma_rotation = 0.03;
  c.train_window = 4;
  c.test_window = 3;
  c.min_test = 2;
  c.change_samples = 2;
  return c;
}

std::vector<ArchivedClass> make_list() {
  std::vector<ArchivedClass> list;
  list.push_back(incremental_gp("inverse_oldest", gp::UpdateMode::kInverse, gp::DropPolicy::kOldest));
  list.push_back(incremental_gp("cholesky_oldest", gp::UpdateMode::kCholesky, gp::DropPolicy::kOldest));
  list.push_back(
      incremental_gp("cholesky_least_change", gp::UpdateMode::kCholesky, gp::DropPolicy::kLeastChange));
  list.push_back({"LocalGPSet",
                  [](const std::string& path) {
                    gp::LocalGPSetConfig s;
                    s.max_models = 3;
                    s.model.max_points = 3;
                    s.min_closeness = 0.6;
                    gp::LocalGPSet set(se_kernel(), s);
                    train(set, 8);
                    set.save(path);
                  },
                  [](const std::string& path) { use(*gp::LocalGPSet::load(path)); }});
  list.push_back({"SSGPR",
                  [](const std::string& path) {
                    gp::SSGPRConfig s;
                    s.n_features = 3;
                    s.n_outputs = 2;
                    gp::SSGPR m(se_kernel(), s);
                    train(m, 4);
                    m.save(path);
                  },
                  [](const std::string& path) { use(*gp::SSGPR::load(path)); }});
  list.push_back({"LWPR",
                  [](const std::string& path) {
                    gp::LwprConfig c;
                    c.n_inputs = kD;
                    c.n_outputs = 2;
                    c.init_d = 4.0;
                    c.max_receptive_fields = 2;
                    gp::LWPR m(c);
                    train(m, 4);
                    m.save(path);
                  },
                  [](const std::string& path) { use(*gp::LWPR::load(path)); }});
  list.push_back(gaussian_process("se", [] { return std::make_unique<gp::SEKernel>(se_kernel()); }));
  list.push_back(gaussian_process("linear", [] { return std::make_unique<gp::LinearKernel>(0.7, 1e-2); }));
  list.push_back(gaussian_process(
      "ridge", [] { return std::make_unique<gp::RidgeKernel>(0.7, 0.2, Vector::Constant(kD, 1.5), 1e-2); }));
  list.push_back({"EchoStateNetwork",
                  [](const std::string& path) {
                    reservoir::EsnConfig c;
                    c.n_inputs = kD;
                    c.n_units = 6;
                    c.sparsity = 0.5;
                    c.n_feedback = 1;
                    c.feedback_scale = 0.1;
                    reservoir::EchoStateNetwork esn(c);
                    for (int i = 0; i < 3; ++i) esn.step(sample_x(i), Vector::Constant(1, 0.1 * i));
                    esn.save(path);
                  },
                  [](const std::string& path) {
                    reservoir::EchoStateNetwork esn = reservoir::EchoStateNetwork::load(path);
                    const Vector u = Vector::Constant(esn.n_inputs(), 0.25);
                    if (esn.n_feedback() > 0) {
                      esn.step(u, Vector::Zero(esn.n_feedback()));
                    } else {
                      esn.step(u);
                    }
                  }});
  list.push_back({"HebbianPCA",
                  [](const std::string& path) {
                    reservoir::HebbianPcaConfig c;
                    c.n_inputs = 3;
                    c.n_components = 2;
                    reservoir::HebbianPCA pca(c);
                    for (int i = 0; i < 4; ++i) pca.update((Vector(3) << sample_x(i), 0.2 * i).finished());
                    pca.save(path);
                  },
                  [](const std::string& path) {
                    reservoir::HebbianPCA pca = reservoir::HebbianPCA::load(path);
                    Vector out(pca.n_components());
                    pca.transform(Vector::Constant(pca.n_inputs(), 0.25), out);
                    try {
                      pca.update(Vector::Constant(pca.n_inputs(), 0.5));
                    } catch (const std::exception&) {
                    }
                  }});
  list.push_back({"BayesianLinearRegression",
                  [](const std::string& path) {
                    reservoir::BlrConfig c;
                    c.n_features = kD;
                    c.n_outputs = 2;
                    c.forgetting = 0.99;
                    reservoir::BayesianLinearRegression m(c);
                    train(m, 4);
                    m.save(path);
                  },
                  [](const std::string& path) { use(*reservoir::BayesianLinearRegression::load(path)); }});
  list.push_back({"RidgeReadout",
                  [](const std::string& path) {
                    reservoir::RidgeConfig c;
                    c.n_features = kD;
                    c.n_outputs = 2;
                    reservoir::RidgeReadout m(c);
                    Matrix X(4, kD), Y(4, 2);
                    for (int i = 0; i < 4; ++i) {
                      X.row(i) = sample_x(i).transpose();
                      Y.row(i) = sample_y(sample_x(i), 2).transpose();
                    }
                    m.fit(X, Y);
                    m.save(path);
                  },
                  [](const std::string& path) {
                    const reservoir::RidgeReadout m = reservoir::RidgeReadout::load(path);
                    (void)m.predict(Matrix::Constant(1, m.n_features(), 0.25));
                  }});
  list.push_back(pcesn("with_pca", 2));
  list.push_back(pcesn("without_pca", 0));
  list.push_back({"GaussianMixture",
                  [](const std::string& path) {
                    Matrix X(8, 3);
                    for (int i = 0; i < 8; ++i) X.row(i) << sample_x(i).transpose(), sample_y(sample_x(i), 1)[0];
                    ds::GaussianMixtureConfig c;
                    c.n_components = 2;
                    c.max_iterations = 5;
                    ds::fit_gaussian_mixture(X, c).save(path);
                  },
                  [](const std::string& path) {
                    const auto g = ds::GaussianMixture::load(path);
                    (void)g->log_density(Vector::Constant(g->n_dims(), 0.25));
                    if (g->n_dims() < 2) return;
                    std::vector<Index> out;
                    for (Index d = 1; d < g->n_dims(); ++d) out.push_back(d);
                    const ds::GaussianMixtureRegression gmr(*g, {0}, out);
                    auto ws = gmr.workspace();
                    Vector mean(gmr.n_outputs());
                    Matrix cov(gmr.n_outputs(), gmr.n_outputs()), jac(gmr.n_outputs(), 1);
                    gmr.predict(Vector::Constant(1, 0.25), ws, mean, cov);
                    gmr.predict_with_jacobian(Vector::Constant(1, 0.25), ws, mean, jac);
                  }});
  list.push_back({"LocalModel",
                  [](const std::string& path) {
                    bodyscheme::LocalModel m(0, 1, {0}, 1, small_local_config());
                    for (int i = 0; i < 6; ++i) {
                      const auto y = arm_markers(arm_action(i), false, i);
                      m.add(Vector::Constant(1, arm_action(i)), bodyscheme::relative_transform(*y[0], *y[1]));
                    }
                    m.save(path);
                  },
                  [](const std::string& path) {
                    const auto m = bodyscheme::LocalModel::load(path);
                    const Vector a = Vector::Constant(m->n_actions(), 0.25);
                    if (m->trained()) (void)m->predict(a);
                    m->add(a, *arm_markers(0.25, false, 0)[1]);
                  }});
  list.push_back({"BodyScheme",
                  [](const std::string& path) {
                    // Both models of the one link (rigid and on the joint),
                    // a structure, then a blocked joint: frozen models, a
                    // failing run and recent samples in the archive.
                    bodyscheme::BodySchemeConfig c;
                    c.local = small_local_config();
                    c.patience = 3;
                    c.memory = 2;
                    bodyscheme::BodyScheme scheme(c);
                    for (int i = 0; i < 9; ++i) scheme.observe(Vector::Constant(1, arm_action(i)), arm_markers(arm_action(i), i >= 7, i));
                    scheme.save(path);
                  },
                  [](const std::string& path) {
                    const auto scheme = bodyscheme::BodyScheme::load(path);
                    const int n = scheme->config().n_parts;
                    const Vector a = Vector::Constant(scheme->config().n_actions, 0.25);
                    if (scheme->has_structure()) (void)scheme->predict(a);
                    std::vector<std::optional<bodyscheme::Pose>> observed(static_cast<std::size_t>(n));
                    const auto y = arm_markers(0.25, false, 0);
                    observed[0] = y[0];
                    observed[static_cast<std::size_t>(n - 1)] = y[1];
                    scheme->observe(a, observed);
                  }});
  return list;
}

}  // namespace

void ArchivedClass::load_bytes(const std::string& path, const std::string& bytes) const {
  write_file(path, bytes);
  load_and_use(path);
}

const std::vector<ArchivedClass>& archived_classes() {
  static const std::vector<ArchivedClass> list = make_list();
  return list;
}

}  // namespace myoctl::test
