"""Perception: off-screen MuJoCo rendering and AprilTag marker tracking
(C++ ``myoctl::vision``).

Frames: camera frames follow OpenCV (x right, y down, z forward; MuJoCo's
cameras look along -z with y up, ``R_cv = R_mujoco @ diag(1, -1, -1)``); a
tag frame has x to the tag's right edge, y to its top edge and z out of its
printed face, and is the frame of the marker's site in the MJCF models.
Tag sizes are the edge of the detected (black) square in metres.
"""
from ._core.vision import (  # noqa: F401
    AprilTagTracker,
    DetectorConfig,
    MarkerFrame,
    MarkerObserver,
    MarkerObserverConfig,
    MarkerSpec,
    MarkerView,
    OffscreenRenderer,
    Pose,
    PoseCandidate,
    RenderConfig,
    TagDetection,
    TagFamilyLayout,
    make_tag_image,
    make_tag_texture,
    process_gl_backend,
    rotation_angle,
    tag_families,
    tag_family_layout,
    tag_texture_name,
    tagged_markers,
)

__all__ = [
    "AprilTagTracker",
    "DetectorConfig",
    "MarkerFrame",
    "MarkerObserver",
    "MarkerObserverConfig",
    "MarkerSpec",
    "MarkerView",
    "OffscreenRenderer",
    "Pose",
    "PoseCandidate",
    "RenderConfig",
    "TagDetection",
    "TagFamilyLayout",
    "make_tag_image",
    "make_tag_texture",
    "process_gl_backend",
    "rotation_angle",
    "tag_families",
    "tag_family_layout",
    "tag_texture_name",
    "tagged_markers",
]

# The myoctl 0.1 name of DetectorConfig (one suffix, Config, for every settings struct since 0.2).
DetectorSettings = DetectorConfig
