"""Gaussian processes (C++ ``myoctl::gp``).

Kernels (``SEKernel`` with ARD, ``LinearKernel``) with gradients; the exact
``GaussianProcess``; the online models ``IncrementalGP`` (O(N²) block-inverse
or Cholesky updates), ``LocalGPSet`` (Nguyen-Tuong local GPs) and ``SSGPR``
(sparse-spectrum GP), and the inverse_dynamics paper's baseline ``LWPR``
(locally weighted projection regression, not a GP), which share the ``myoctl._core.OnlineRegressor``
interface and registry; ``fit_hyperparameters`` (NLopt L-BFGS with restarts)
and ``select_subset`` (random, equidistant, k-means).

Inputs are (N, D) arrays with one sample per row, targets (N, M). Predictive
variances are latent (add ``kernel.noise_var`` for a new observation).
"""
from ._core.gp import (  # noqa: F401
    GaussianProcess,
    HyperparameterFit,
    IncrementalGP,
    IncrementalGPConfig,
    IncrementalGPView,
    Kernel,
    LinearKernel,
    LocalGPSet,
    LocalGPSetConfig,
    LWPR,
    MinimizerConfig,
    SEKernel,
    SSGPR,
    fit_hyperparameters,
    log_marginal_likelihood,
    minimizer_algorithms,
    select_subset,
)

__all__ = [
    "GaussianProcess",
    "HyperparameterFit",
    "IncrementalGP",
    "IncrementalGPConfig",
    "IncrementalGPView",
    "Kernel",
    "LinearKernel",
    "LocalGPSet",
    "LocalGPSetConfig",
    "LWPR",
    "MinimizerConfig",
    "SEKernel",
    "SSGPR",
    "fit_hyperparameters",
    "log_marginal_likelihood",
    "minimizer_algorithms",
    "select_subset",
]
