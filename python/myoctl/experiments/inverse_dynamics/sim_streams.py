"""Simulated inverse-dynamics streams from ``arm7_torque``, mirroring the paper's data sets (Table I).

A joint-space PD controller at the plant's own 500 Hz tracks a reference trajectory; every fourth control
period the consistent sample of the last physics step (``GroundTruth.dynamics``: q, q̇, q̈ and the actuator
torques that produced q̈) is recorded, so samples come at 125 Hz. The paper's sets are recorded at 120 Hz (no
whole number of our 1 ms physics steps): 125 Hz is the nearest rate we can sample exactly (and the UR10's own).

Kinds (the paper's sets they stand for in brackets):
  rhythmic   three sinusoids per joint, 0.1-0.5 Hz (Sarcos); the test part has the same frequencies and
             amplitudes, other phases
  random     minimum-jerk moves between random via-points every 1-2 s (BaxterRand)
  repeated   one 10 s rhythmic pattern played again and again (BaxterRepeat)
  pick_place moves between a pick and a place pose with a payload picked up and put down every cycle (UR10)
Noise, documented in the settings: Gaussian on the recorded q, q̇, q̈ (encoder, velocity estimate,
differentiated acceleration) and on τ (a current-based torque estimate).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...config import Config, setting
from ...sim import Plant

KINDS = ("rhythmic", "random", "repeated", "pick_place")
# Samples (train, test) of the paper's sets (Table I): Sarcos, BaxterRand, BaxterRepeat; UR10 is one stream.
PAPER_SIZES = {"rhythmic": (13622, 5500), "random": (15000, 5000), "repeated": (6000, 2918), "pick_place": (12352, 0)}
CONTROL_PER_SAMPLE = 4  # 2 ms control periods per 8 ms sample


@dataclass(frozen=True)
class SimStreamConfig(Config):
    """How a simulated stream is recorded (every value ours)."""

    train_samples: int = setting(0, unit="samples", range="[0, 1000000]",
                                 doc="samples of the training part (0 = the paper's size for the kind)")
    test_samples: int = setting(-1, unit="samples", range="[-1, 1000000]",
                                doc="samples of the test part (-1 = the paper's size for the kind)")
    amplitude: float = setting(0.5, unit="rad", range="(0, 1.5]", doc="largest excursion of a joint from its centre")
    kp: float = setting(200.0, unit="N m / rad", range="(0, 10000]",
                        doc="PD stiffness of the shoulder joints; the others scale with their torque limits")
    kd: float = setting(20.0, unit="N m s / rad", range="[0, 1000]", doc="PD damping, scaled as kp")
    payload_kg: float = setting(2.0, unit="kg", range="[0, 10]",
                                doc="pick_place: the payload (the UR10 stream's is 4 kg on a 10 kg-payload arm; "
                                    "2 kg is a similar share of arm7_torque's shoulder torque)")
    noise_q: float = setting(5e-5, unit="rad", range="[0, 1]", doc="std of the recorded joint angles")
    noise_qd: float = setting(0.01, unit="rad/s", range="[0, 10]", doc="std of the recorded joint velocities")
    noise_qdd: float = setting(0.5, unit="rad/s²", range="[0, 100]", doc="std of the recorded accelerations")
    noise_tau: float = setting(0.002, range="[0, 1]",
                               doc="std of the recorded torques, as a fraction of each joint's torque limit")


def sizes(cfg: SimStreamConfig, kind: str) -> tuple[int, int]:
    train, test = PAPER_SIZES[kind]
    return (cfg.train_samples or train, test if cfg.test_samples < 0 else cfg.test_samples)


def _rhythmic(param_rng, phase_rng, n_joints: int, amplitude: float):
    """Three sinusoids per joint: frequencies and amplitudes from param_rng, phases from phase_rng."""
    freqs = param_rng.uniform(0.1, 0.5, (n_joints, 3))
    phases = phase_rng.uniform(0, 2 * np.pi, (n_joints, 3))
    amps = param_rng.dirichlet(np.ones(3), n_joints) * amplitude

    def ref(t):
        arg = 2 * np.pi * freqs * t + phases
        return (amps * np.sin(arg)).sum(1), (amps * 2 * np.pi * freqs * np.cos(arg)).sum(1)

    return ref


def _min_jerk_through(points: np.ndarray, times: np.ndarray):
    """Minimum-jerk segments (rest to rest) through via-points at the given times."""

    def ref(t):
        k = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
        T = times[k + 1] - times[k]
        s = np.clip((t - times[k]) / T, 0.0, 1.0)
        shape = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
        dshape = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / T
        d = points[k + 1] - points[k]
        return points[k] + shape * d, dshape * d

    return ref


def _reference(cfg: SimStreamConfig, kind: str, rng, shared_rng, n_joints: int, duration: float):
    """q_ref(t), q̇_ref(t) (relative to the centre pose), and for pick_place the payload mass over time. rng is
    the part's own; shared_rng draws what the training and test parts share (the rhythmic set's frequencies and
    amplitudes: its test part is the same motion with other phases, as the paper's sets are one kind of motion)."""
    a = cfg.amplitude
    if kind == "rhythmic":
        return _rhythmic(shared_rng, rng, n_joints, a), None
    if kind == "repeated":
        base = _rhythmic(rng, rng, n_joints, a)  # the caller gives both parts the same rng: the same pattern
        period = 10.0

        def ref(t):
            # One pattern of `period` s, played again and again: blended into itself over the last second.
            tau = t % period
            q0, qd0 = base(tau)
            q1, qd1 = base(tau - period)
            blend = np.clip(tau - (period - 1.0), 0.0, 1.0)
            return (1 - blend) * q0 + blend * q1, (1 - blend) * qd0 + blend * qd1

        return ref, None
    if kind == "random":
        times = np.cumsum(np.r_[0.0, rng.uniform(1.0, 2.0, int(duration) + 2)])
        points = rng.uniform(-a, a, (len(times), n_joints))
        points[0] = 0.0
        return _min_jerk_through(points, times), None
    # pick_place: rest at pick (load picked up), lift, move, lower to place (load put down), back.
    pick = rng.uniform(-a, a, n_joints) * 0.6
    place = rng.uniform(-a, a, n_joints) * 0.6
    lift = (pick + place) / 2 + np.r_[0.0, -0.3, 0.0, 0.4, 0.0, 0.0, 0.0][:n_joints] * a
    cycle = [np.zeros(n_joints), pick, lift, place, lift]
    seg = np.array([1.5, 1.0, 1.5, 1.0, 1.5])  # s per move (dwell included in the rest at the ends)
    n_cycles = int(duration / seg.sum()) + 2
    points = np.vstack([cycle[i % len(cycle)] for i in range(len(cycle) * n_cycles + 1)])
    times = np.r_[0.0, np.cumsum(np.tile(seg, n_cycles + 1))][: len(points)]
    # Loaded from the arrival at the pick pose to the arrival at the place pose.
    pick_times = times[1::5]
    place_times = times[3::5]

    def mass(t):
        k = np.searchsorted(pick_times, t, side="right") - 1
        return cfg.payload_kg if k >= 0 and k < len(place_times) and t < place_times[k] else 0.0

    return _min_jerk_through(points, times), mass


def record(cfg: SimStreamConfig, kind: str, seed: int) -> dict:
    """The stream: inputs (q, q̇, q̈) and targets τ of the training part and the test part, and for
    pick_place the samples at which the payload changes."""
    rng = np.random.default_rng(seed)
    plant = Plant("arm7_torque", seed=seed)
    n = len(plant.joint_names)
    limits = np.asarray(plant.command_max)
    scale = limits / limits.max()
    kp, kd = cfg.kp * scale, cfg.kd * scale
    centre = np.r_[0.0, 0.6, 0.0, 1.0, 0.0, 0.4, 0.0][:n]  # elbow bent, hand in front of the pedestal
    dt = plant.control_dt
    if kind not in KINDS:
        raise ValueError(f"kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    n_train, n_test = sizes(cfg, kind)
    base_seed = int(rng.integers(1 << 62))
    parts, changes = [], []
    for part, count in enumerate((n_train, n_test)):
        if count == 0:
            parts.append((np.zeros((0, 3 * n)), np.zeros((0, n))))
            continue
        duration = count * CONTROL_PER_SAMPLE * dt
        # The repeated set's test part plays the same pattern as its training part.
        part_rng = np.random.default_rng(base_seed if kind == "repeated" else base_seed + part)
        shared_rng = np.random.default_rng([base_seed, 1])
        ref, mass = _reference(cfg, kind, part_rng, shared_rng, n, duration)
        plant.set_joint_positions(centre + ref(0.0)[0])
        X, Y = np.empty((count, 3 * n)), np.empty((count, n))
        loaded = 0.0
        plant.set_payload(0.0)
        t = 0.0
        for i in range(count):
            for _ in range(CONTROL_PER_SAMPLE):
                if mass is not None and mass(t) != loaded:
                    loaded = mass(t)
                    plant.set_payload(loaded)
                    if part == 0:
                        changes.append(i)
                q_ref, qd_ref = ref(t)
                truth = plant.ground_truth()  # the recording's own controller may use the exact state
                tau = kp * (centre + q_ref - truth.joint_positions) + kd * (qd_ref - truth.joint_velocities)
                plant.step(np.clip(tau, -limits, limits))
                t += dt
            d = plant.ground_truth().dynamics
            X[i] = np.r_[d.joint_positions, d.joint_velocities, d.joint_accelerations]
            Y[i] = d.joint_torques
        X += rng.normal(size=X.shape) * np.r_[np.full(n, cfg.noise_q), np.full(n, cfg.noise_qd),
                                              np.full(n, cfg.noise_qdd)]
        Y += rng.normal(size=Y.shape) * cfg.noise_tau * limits
        parts.append((X, Y))
    return {"train": parts[0], "test": parts[1], "load_changes": changes, "sample_s": CONTROL_PER_SAMPLE * dt,
            "torque_limits": limits}
