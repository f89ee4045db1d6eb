"""Dynamical-system task models (C++ ``myoctl::ds``, the ds_reaching paper,
Hersch et al.): Gaussian mixture models fitted by EM with k-means++ seeding
or from slices of the demonstrations' time (the time-based start),
a covariance floor that keeps every covariance positive definite and the
number of components chosen by BIC, and Gaussian mixture regression with its
conditional covariance and the Jacobian of its mean; the velocity and
acceleration task models built on it; and the joint-space
spring-damper blended with the task model by weighted damped least squares."""
from ._core.ds import (  # noqa: F401
    BicSelection,
    GaussianMixture,
    GaussianMixtureConfig,
    GaussianMixtureRegression,
    ReachingModulation,
    ReachingModulationConfig,
    TaskModel,
    TaskModelKind,
    fit_gaussian_mixture,
    fit_gaussian_mixture_bic,
    fit_gaussian_mixture_by_progress,
)

__all__ = [
    "BicSelection",
    "GaussianMixture",
    "GaussianMixtureConfig",
    "GaussianMixtureRegression",
    "ReachingModulation",
    "ReachingModulationConfig",
    "TaskModel",
    "TaskModelKind",
    "fit_gaussian_mixture",
    "fit_gaussian_mixture_bic",
    "fit_gaussian_mixture_by_progress",
]
