"""Reservoir computing (C++ ``myoctl::reservoir``).

The echo state network behind the tracking method and the PC-ESN of the
inverse_dynamics method:

- :class:`EchoStateNetwork` -- sparse random reservoir scaled to a spectral radius.
- :class:`HebbianPCA` -- online PCA by Sanger's generalised Hebbian rule.
- :class:`BayesianLinearRegression` -- recursive Bayesian readout, O(F^2) per sample.
- :class:`RidgeReadout` -- batch ridge readout on collected states.
- :class:`PCESN` -- input -> HebbianPCA -> reservoir -> Bayesian readout.
- :func:`spectral_radius` -- largest absolute eigenvalue of a square matrix.

``PCESN`` and ``BayesianLinearRegression`` are online regressors
(``myoctl.make_regressor("pcesn", ...)``, ``myoctl.load_regressor(path)``).
"""
from ._core.reservoir import (  # noqa: F401
    PCESN,
    BayesianLinearRegression,
    EchoStateNetwork,
    HebbianPCA,
    RidgeReadout,
    spectral_radius,
)

__all__ = [
    "BayesianLinearRegression",
    "EchoStateNetwork",
    "HebbianPCA",
    "PCESN",
    "RidgeReadout",
    "spectral_radius",
]
