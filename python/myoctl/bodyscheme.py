"""Body schemes (C++ ``myoctl::bodyscheme``, the body_scheme paper, Sturm et
al.): local GP models of the relative transforms between visual markers as
functions of the action signals, the minimal spanning tree over the valid
ones as the robot's kinematic structure, prediction and reaching through
it, and life-long adaptation when a joint blocks or a link deforms."""
from ._core.bodyscheme import (  # noqa: F401
    BodyScheme,
    BodySchemeConfig,
    LocalModel,
    LocalModelConfig,
    ObserveReport,
    StructureEdge,
    TestError,
    TreeEdge,
    layered_spanning_tree,
    minimum_spanning_tree,
    nearest_rotation,
    relative_transform,
    transform_error,
)

__all__ = [
    "BodyScheme",
    "BodySchemeConfig",
    "LocalModel",
    "LocalModelConfig",
    "ObserveReport",
    "StructureEdge",
    "TestError",
    "TreeEdge",
    "layered_spanning_tree",
    "minimum_spanning_tree",
    "nearest_rotation",
    "relative_transform",
    "transform_error",
]
