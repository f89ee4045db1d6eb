#include "myoctl/gp/gaussian_process.h"

#include <cmath>
#include <stdexcept>

#include "myoctl/core/archive.h"
#include "myoctl/core/errors.h"
#include "myoctl/core/flush_subnormals.h"
#include "myoctl/core/math_constants.h"
#include "myoctl/gp/hyperparameters.h"

namespace myoctl::gp {
namespace {
constexpr std::uint32_t kVersion = 1;
}  // namespace

GaussianProcess::GaussianProcess(const Kernel& kernel, double variance_floor)
    : kernel_(kernel.clone()), variance_floor_(variance_floor) {
  check_non_negative("variance_floor", variance_floor);
}

GaussianProcess::GaussianProcess(const GaussianProcess& o)
    : kernel_(o.kernel_->clone()), variance_floor_(o.variance_floor_), n_(o.n_), X_(o.X_), Y_(o.Y_), L_(o.L_),
      alpha_(o.alpha_), ws_(o.ws_) {}

GaussianProcess& GaussianProcess::operator=(const GaussianProcess& o) {
  if (this != &o) *this = GaussianProcess(o);
  return *this;
}

void GaussianProcess::fit(const MatrixRef& X, const MatrixRef& Y) {
  const FlushSubnormals flush;  // an O(N³) fit (core/flush_subnormals.h)
  check_at_least("X rows", X.rows(), 1);
  if (kernel_->n_inputs() > 0) check_shape("X", X, -1, kernel_->n_inputs());
  check_at_least("X columns", X.cols(), 1);
  check_shape("Y", Y, X.rows(), -1);
  check_at_least("Y columns", Y.cols(), 1);
  check_finite("X", X);
  check_finite("Y", Y);
  const Index n = X.rows();
  Matrix K = kernel_->gram(X);
  K.diagonal().array() += kernel_->noise_var();
  Eigen::LLT<Matrix> llt(K);
  if (llt.info() != Eigen::Success) {
    throw std::runtime_error("GaussianProcess.fit: K + noise_var*I is not positive definite "
                             "(duplicate inputs with noise_var = 0?)");
  }
  X_ = X;
  Y_ = Y;
  L_ = llt.matrixL();
  alpha_ = llt.solve(Y);
  n_ = n;
  ws_ = make_workspace();
}

void GaussianProcess::require_fitted(const char* what) const {
  if (n_ == 0) throw StateError(std::string("GaussianProcess.") + what + ": call fit first");
}

GaussianProcess::Workspace GaussianProcess::make_workspace() const {
  return Workspace{Vector(n_), Vector(n_), Matrix(n_, X_.cols())};
}

void GaussianProcess::check_workspace(const Workspace& ws) const {
  if (ws.k.size() != n_ || ws.v.size() != n_ || ws.Jk.rows() != n_ || ws.Jk.cols() != X_.cols()) {
    throw_argument_error("ws", "was not made by make_workspace() of this fit (" + std::to_string(n_) + " points)");
  }
}

void GaussianProcess::check_prediction(const char* what, const VectorRef& x, const Eigen::Ref<Vector>& mean,
                                       const Workspace& ws) const {
  require_fitted(what);
  check_size("x", x.size(), X_.cols());
  check_finite("x", x);
  check_size("mean", mean.size(), alpha_.cols());
  check_workspace(ws);
}

void GaussianProcess::predict_mean_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
  check_prediction("predict_mean", x, mean, ws);
  kernel_->cross(x, X_, ws.k);
  mean.noalias() = alpha_.transpose() * ws.k;
}

Vector GaussianProcess::predict_mean(const VectorRef& x) const {
  require_fitted("predict_mean");
  Vector mean(alpha_.cols());
  Workspace ws = make_workspace();
  predict_mean_into(x, mean, ws);
  return mean;
}

Matrix GaussianProcess::leave_one_out_means(const MatrixRef& T) const {
  require_fitted("leave_one_out_means");
  if (n_ < 2) throw StateError("GaussianProcess.leave_one_out_means: needs a fit to at least 2 points");
  check_shape("T", T, n_, -1);
  check_finite("T", T);
  // K_y⁻¹ = L⁻ᵀ L⁻¹: its diagonal is the squared column norms of L⁻¹.
  const Matrix L_inv = L_.triangularView<Eigen::Lower>().solve(Matrix::Identity(n_, n_));
  const Vector inv_diag = L_inv.colwise().squaredNorm().transpose();
  const Matrix Kinv_T = L_inv.transpose() * (L_inv * T);
  return T - (Kinv_T.array().colwise() / inv_diag.array()).matrix();
}

Vector GaussianProcess::leave_one_out_variances() const {
  require_fitted("leave_one_out_variances");
  if (n_ < 2) throw StateError("GaussianProcess.leave_one_out_variances: needs a fit to at least 2 points");
  const Matrix L_inv = L_.triangularView<Eigen::Lower>().solve(Matrix::Identity(n_, n_));
  return L_inv.colwise().squaredNorm().transpose().cwiseInverse();
}

Matrix GaussianProcess::predict_mean_batch(const MatrixRef& Xq) const {
  require_fitted("predict_mean_batch");
  check_shape("X", Xq, -1, X_.cols());
  check_finite("X", Xq);
  return kernel_->cross_matrix(Xq, X_) * alpha_;
}

double GaussianProcess::predict_into(const VectorRef& x, Eigen::Ref<Vector> mean, Workspace& ws) const {
  check_prediction("predict", x, mean, ws);
  kernel_->cross(x, X_, ws.k);
  mean.noalias() = alpha_.transpose() * ws.k;
  ws.v = ws.k;
  L_.triangularView<Eigen::Lower>().solveInPlace(ws.v);
  return std::max(kernel_->self(x) - ws.v.squaredNorm(), variance_floor_);
}

Prediction GaussianProcess::predict(const VectorRef& x) const {
  require_fitted("predict");
  Prediction p;
  p.mean.resize(alpha_.cols());
  Workspace ws = make_workspace();
  p.variance = predict_into(x, p.mean, ws);
  return p;
}

std::pair<Matrix, Vector> GaussianProcess::predict_batch(const MatrixRef& Xq) const {
  require_fitted("predict_batch");
  check_shape("X", Xq, -1, X_.cols());
  check_finite("X", Xq);
  const Matrix Ks = kernel_->cross_matrix(X_, Xq);  // N×Nq
  Matrix mean = Ks.transpose() * alpha_;
  const Matrix V = L_.triangularView<Eigen::Lower>().solve(Ks);
  Vector var(Xq.rows()), x(Xq.cols());
  for (Index i = 0; i < Xq.rows(); ++i) {
    x = Xq.row(i).transpose();
    var[i] = std::max(kernel_->self(x) - V.col(i).squaredNorm(), variance_floor_);
  }
  return {std::move(mean), std::move(var)};
}

double GaussianProcess::predict_with_grad_into(const VectorRef& x, Eigen::Ref<Vector> mean,
                                               Eigen::Ref<Matrix> J_mean_x, Eigen::Ref<Vector> J_var_x,
                                               Workspace& ws) const {
  require_fitted("predict_with_grad");
  const Index D = X_.cols();
  check_size("x", x.size(), D);
  check_finite("x", x);
  check_size("mean", mean.size(), alpha_.cols());
  check_shape("J_mean_x", J_mean_x, alpha_.cols(), D);
  check_size("J_var_x", J_var_x.size(), D);
  check_workspace(ws);
  kernel_->cross(x, X_, ws.k);
  kernel_->cross_grad_x(x, X_, ws.k, ws.Jk);
  mean.noalias() = alpha_.transpose() * ws.k;
  // One matrix-vector product per input dimension: a matrix-matrix product
  // would allocate Eigen's blocking workspace.
  for (Index d = 0; d < D; ++d) J_mean_x.col(d).noalias() = alpha_.transpose() * ws.Jk.col(d);
  // w = K_y⁻¹ k* = L⁻ᵀ (L⁻¹ k*): ws.v holds L⁻¹ k* for the variance, then w.
  ws.v = ws.k;
  L_.triangularView<Eigen::Lower>().solveInPlace(ws.v);
  const double var = kernel_->self(x) - ws.v.squaredNorm();
  if (var <= variance_floor_) {
    J_var_x.setZero();
    return variance_floor_;
  }
  L_.triangularView<Eigen::Lower>().transpose().solveInPlace(ws.v);
  kernel_->self_grad_x(x, J_var_x);
  J_var_x.noalias() -= 2.0 * ws.Jk.transpose() * ws.v;
  return var;
}

PredictionWithGrad GaussianProcess::predict_with_grad(const VectorRef& x) const {
  PredictionWithGrad p;
  p.mean.resize(alpha_.cols());
  p.J_mean_x.resize(alpha_.cols(), X_.cols());
  p.J_var_x.resize(X_.cols());
  require_fitted("predict_with_grad");
  Workspace ws = make_workspace();
  p.variance = predict_with_grad_into(x, p.mean, p.J_mean_x, p.J_var_x, ws);
  return p;
}

double GaussianProcess::log_marginal_likelihood() const {
  require_fitted("log_marginal_likelihood");
  const double n = static_cast<double>(n_), m = static_cast<double>(alpha_.cols());
  return -0.5 * Y_.cwiseProduct(alpha_).sum() - m * L_.diagonal().array().log().sum() - 0.5 * n * m * kLog2Pi;
}

Vector GaussianProcess::log_marginal_likelihood_grad() const {
  require_fitted("log_marginal_likelihood_grad");
  Vector g;
  myoctl::gp::log_marginal_likelihood(*kernel_, X_, Y_, &g);
  return g;
}

void GaussianProcess::save(const std::string& path) const {
  require_fitted("save");
  ArchiveWriter w("GaussianProcess", kVersion);
  kernel_->save(w, "kernel.");
  w.put("variance_floor", variance_floor_);
  w.put("X", X_);
  w.put("Y", Y_);
  w.put("L", L_);
  w.put("alpha", alpha_);
  w.save(path);
}

GaussianProcess GaussianProcess::load(const std::string& path) {
  ArchiveReader r(path, "GaussianProcess", kVersion);
  const std::unique_ptr<Kernel> kernel = load_kernel(r, "kernel.");
  const double floor = r.get_double("variance_floor", 0.0, kMaxFinite);
  GaussianProcess gp = r.construct("GaussianProcess", [&] { return GaussianProcess(*kernel, floor); });
  // Every size comes from an entry, so the file bounds it.
  const Index D = kernel->n_inputs() > 0 ? kernel->n_inputs() : -1;
  Matrix X = r.get_matrix("X", -1, D);
  const Index n = X.rows();
  if (n < 1 || X.cols() < 1) r.fail("GaussianProcess: no training points");
  Matrix Y = r.get_matrix("Y", n, -1);
  if (Y.cols() < 1) r.fail("GaussianProcess: no outputs");
  gp.L_ = r.get_matrix("L", n, n);
  gp.alpha_ = r.get_matrix("alpha", n, Y.cols());
  gp.X_ = std::move(X);
  gp.Y_ = std::move(Y);
  gp.n_ = n;
  gp.ws_ = gp.make_workspace();
  return gp;
}

}  // namespace myoctl::gp
