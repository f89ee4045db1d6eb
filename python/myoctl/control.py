"""Controllers (C++ ``myoctl::control``): goal babbling with an ESN and online
local GPs; variance-regularised control (VRC) under GP forward models."""
from ._core.control import (  # noqa: F401
    BabblingStage,
    ExplorationNoiseConfig,
    GoalBabbling,
    GoalBabblingConfig,
    InverseKernel,
    TrackingLearnerConfig,
    VarianceRegularizedController,
    VrcConfig,
    VrcStep,
)

__all__ = [
    "BabblingStage",
    "ExplorationNoiseConfig",
    "GoalBabbling",
    "GoalBabblingConfig",
    "InverseKernel",
    "TrackingLearnerConfig",
    "VarianceRegularizedController",
    "VrcConfig",
    "VrcStep",
]
