"""A synthetic body for the body-scheme tests: a chain of revolute joints about
parallel z axes seen by a camera, a marker on the base and one at the end of
every link, so the true structure is known exactly (the Python twin of the
C++ tests' planar_chain.h, reduced to what the Python tests use)."""
from __future__ import annotations

import numpy as np

from myoctl.vision import Pose


def rot(axis, angle):
    """Rotation matrix by `angle` about `axis` (Rodrigues)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def chain_poses(q, lengths=(0.3, 0.25), blocked=None):
    """Exact marker poses (list of Pose) at joint angles q; blocked: {joint: angle}."""
    blocked = blocked or {}
    R = rot([1, 0, 0], 2.3) @ rot([0, 0, 1], 0.4)
    p = np.array([0.1, -0.05, 1.5])
    out = [Pose(R, p)]
    for j, length in enumerate(lengths):
        R = R @ rot([0, 0, 1], blocked.get(j, q[j]))
        p = p + R @ np.array([length, 0.0, 0.0])
        out.append(Pose(R @ rot([1, 1, 0], 0.2), p))
    return out


def observe(q, rng, position_noise=0.002, rotation_noise=0.01, missing=0.0, **kwargs):
    """Noisy observations (Pose or None per marker)."""
    out = []
    for pose in chain_poses(q, **kwargs):
        if missing and rng.uniform() < missing:
            out.append(None)
            continue
        w = rotation_noise * rng.standard_normal(3)
        R = pose.rotation @ rot(w, np.linalg.norm(w)) if np.linalg.norm(w) > 0 else pose.rotation
        out.append(Pose(R, pose.position + position_noise * rng.standard_normal(3)))
    return out
