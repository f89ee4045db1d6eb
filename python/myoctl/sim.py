"""MuJoCo plants: the simulated muscle robots (C++ ``myoctl::sim``).

``Plant(name_or_path, control_dt=None, dead_time=None, seed=0)`` steps a
bundled model (``models()``) at a fixed control period; ``step(command)``
returns an ``Observation`` (noisy, quantised sensors), ``ground_truth()`` the
exact state; ``Plant.description`` (a ``PlantDescription``) what it read from
its model, read-only. Actuation models: Hill muscles (MuJoCo), McKibben PAMs
(``pam_static_force`` and pressure dynamics in C++), position servos, PID
joint servos (a PID in C++ at every physics step), torque motors; every
command passes a dead time. ``Plant.geom_shape(name)`` (a ``GeomShape``)
is a geom's shape as the model states it. ``ConfigurationCheck(plant)``
poses a copy of the nominal model at a joint configuration (collisions,
marker poses) without touching the plant; ``SiteKinematics(plant, site)``
gives a site's position and Jacobian on such a copy (forward kinematics).
"""
from ._core.sim import (  # noqa: F401
    ConfigurationCheck,
    ConfigurationReport,
    DynamicsSample,
    GeomShape,
    GroundTruth,
    Marker,
    Observation,
    PamConfig,
    Plant,
    PlantDescription,
    SensorNoise,
    SiteKinematics,
    add_model_dir,
    find_model,
    model_search_path,
    models,
    mujoco_version,
    pam_max_contraction,
    pam_static_force,
)

__all__ = [
    "ConfigurationCheck",
    "ConfigurationReport",
    "DynamicsSample",
    "GroundTruth",
    "Marker",
    "Observation",
    "PamConfig",
    "Plant",
    "PlantDescription",
    "SensorNoise",
    "SiteKinematics",
    "add_model_dir",
    "find_model",
    "model_search_path",
    "models",
    "mujoco_version",
    "pam_max_contraction",
    "pam_static_force",
]

# The myoctl 0.1 name of PamConfig (one suffix, Config, for every settings struct since 0.2).
PamParams = PamConfig
