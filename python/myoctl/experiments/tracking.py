"""The tracking method end to end (Hartmann et al.): goal babbling with an echo
state network and online local GPs learns, from scratch and online, to make
the hand of a muscle arm follow a trajectory from the hand position and the
muscle lengths alone.

The learning itself is C++ (``myoctl.control.GoalBabbling``); this module
sets up the presets, drives the plant, measures and draws.

Presets follow the parameter kinds of the paper's Table I (learn steps, step
time, ESN units, spectral radius, GP sizes, n_pred, delay, min closeness);
the values are ours, chosen for the simulated arms here.

Tracking error: at step t the controller is given the trajectory point it
should reach ``delay`` steps later (its commands show after that dead time)
and the error is the distance between the hand and the trajectory point of
step t, in the task plane (x, y). ``rmse_m`` is over the last ``eval_laps``
laps; ``rmse_relative`` divides it by the trajectory's semi-major axis.
"""
from __future__ import annotations

import copy
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context

import numpy as np

from .. import control, sim, trajectories
from ..results import figure_backend, write_result

VARIANTS = ("full", "no_esn", "no_gp", "random_babbling")

PRESETS: dict[str, dict] = {
    # Sim1: 2-DOF arm, 4 Hill muscles, ellipse.
    "sim1": dict(
        model="arm2_muscle4", control_dt=0.04, esn_substeps=2, learn_steps=12000, warmup_steps=100,
        opt_obs=200, n_units=100, spectral_radius=0.9, input_scale=0.2, sparsity=0.1,
        max_models=40, max_points=200, n_pred=3, delay=2, min_closeness=0.3, max_displacement=0.0,
        noise_stddev=0.15, noise_hold=4, goal_timeout=20, goal_tolerance=0.01,
        trajectory=dict(kind="ellipse", centre=(0.0, 0.0), semi_major=0.10, semi_minor=0.06, n_points=100),
        goal_enlarge=1.4, n_goals=200, laps=12, eval_laps=10,
        camera="floor_camera", hand_marker="marker_hand",
    ),
    # Sim2: 6-DOF arm, 12 Hill muscles, ellipse.
    "sim2": dict(
        model="arm6_muscle12", control_dt=0.06, esn_substeps=2, learn_steps=30000, warmup_steps=150,
        opt_obs=300, n_units=150, spectral_radius=0.9, input_scale=0.2, sparsity=0.1,
        max_models=60, max_points=400, n_pred=3, delay=3, min_closeness=0.3, max_displacement=0.0,
        noise_stddev=0.1, noise_hold=4, goal_timeout=20, goal_tolerance=0.015,
        trajectory=dict(kind="ellipse", centre=(0.0, 0.0), semi_major=0.15, semi_minor=0.09, n_points=100),
        goal_enlarge=1.4, n_goals=300, laps=12, eval_laps=10,
    ),
    # Real: the 7-DOF arm with 17 PAMs, figure 8 in 2-D with 150 goal points.
    # Commands are pressures in bar (0..6): the exploration noise is in bar too.
    "real": dict(
        model="arm7_pam17", control_dt=0.1, esn_substeps=2, learn_steps=15000, warmup_steps=150,
        opt_obs=300, n_units=150, spectral_radius=0.9, input_scale=0.5, sparsity=0.1,
        max_models=60, max_points=400, n_pred=3, delay=3, min_closeness=0.3, max_displacement=0.0,
        noise_stddev=0.5, noise_hold=4, goal_timeout=20, goal_tolerance=0.015,
        trajectory=dict(kind="figure_eight", centre=(0.0, 0.0), half_width=0.12, half_height=0.08, n_points=150),
        trajectory_origin="workspace",
        goal_enlarge=1.3, n_goals=300, laps=12, eval_laps=10,
    ),
}

QUICK = dict(learn_steps=3000, laps=3, eval_laps=2)


def preset_config(preset: str, quick: bool = False) -> dict:
    if preset not in PRESETS:
        raise ValueError(f"unknown preset {preset!r}; known: {', '.join(PRESETS)}")
    cfg = copy.deepcopy(PRESETS[preset])
    cfg["preset"] = preset
    if quick:
        cfg.update(QUICK)
    return cfg


def _trajectory(cfg: dict, home_xy: np.ndarray) -> np.ndarray:
    t = dict(cfg["trajectory"])
    kind = t.pop("kind")
    centre = np.asarray(t.pop("centre"), float) + home_xy
    if kind == "ellipse":
        return trajectories.ellipse(centre, t["semi_major"], t["semi_minor"], t["n_points"])
    if kind == "figure_eight":
        return trajectories.figure_eight(centre, t["half_width"], t["half_height"], t["n_points"])
    raise ValueError(f"unknown trajectory kind {kind!r}")


def _settle_relaxed(plant, steps: int = 25):
    """Every muscle relaxed for ``steps`` control periods; returns the last observation."""
    relaxed = plant.command_min.copy()
    for _ in range(steps):
        obs = plant.step(relaxed)
    return obs


def _workspace_centre(plant, seed: int) -> np.ndarray:
    """Mean hand position (task plane) over 40 random commands held 0.5 s each."""
    rng = np.random.default_rng(seed)
    hold = max(1, int(round(0.5 / plant.control_dt)))
    points = []
    for _ in range(40):
        u = rng.uniform(plant.command_min, plant.command_max)
        for _ in range(hold):
            obs = plant.step(u)
        points.append(obs.marker_positions[0, :2].copy())
    return np.mean(points, axis=0)


def _semi_major(cfg: dict) -> float:
    t = cfg["trajectory"]
    return float(t["semi_major"] if t["kind"] == "ellipse" else t["half_width"])


def babbling_config(cfg: dict, variant: str, seed: int) -> control.GoalBabblingConfig:
    if variant not in VARIANTS:
        raise ValueError(f"unknown variant {variant!r}; known: {', '.join(VARIANTS)}")
    c = control.GoalBabblingConfig()
    lc = c.learner
    lc.n_units = cfg["n_units"]
    lc.spectral_radius = cfg["spectral_radius"]
    lc.input_scale = cfg["input_scale"]
    lc.sparsity = cfg["sparsity"]
    lc.esn_substeps = cfg["esn_substeps"]
    lc.max_models = cfg["max_models"]
    lc.max_points = cfg["max_points"]
    lc.n_pred = cfg["n_pred"]
    lc.delay = cfg["delay"]
    lc.min_closeness = cfg["min_closeness"]
    lc.max_displacement = cfg["max_displacement"]
    lc.seed = seed
    lc.use_esn = variant != "no_esn"
    lc.kernel = control.InverseKernel.LINEAR if variant == "no_gp" else control.InverseKernel.SE
    c.learner = lc
    n = c.noise
    n.stddev = cfg["noise_stddev"]
    n.hold_steps = cfg["noise_hold"]
    c.noise = n
    c.warmup_steps = cfg["warmup_steps"]
    c.opt_obs = cfg["opt_obs"]
    c.learn_steps = cfg["learn_steps"]
    c.goal_timeout = cfg["goal_timeout"]
    c.goal_tolerance = cfg["goal_tolerance"]
    c.random_babbling = variant == "random_babbling"
    c.seed = seed
    return c


class _HandSensor:
    """Hand position in the task plane: the marker site, or the AprilTag seen by the camera.

    With the camera, one frame is rendered and detected per control step; a
    frame where the tag is not detected gives NaN (the learner forms no
    learning pair across it).
    """

    def __init__(self, plant, cfg: dict, camera: bool):
        self.observer = None
        if camera:
            if not cfg.get("camera"):
                with_camera = ", ".join(k for k, v in PRESETS.items() if v.get("camera"))
                raise ValueError(f"preset {cfg['preset']!r} has no camera view of the hand; "
                                 f"--camera works with: {with_camera}")
            from .. import vision

            self.marker = cfg["hand_marker"]
            self.observer = vision.MarkerObserver(plant, camera=cfg["camera"], width=640, height=480,
                                                  markers=[self.marker])

    def position(self, obs) -> np.ndarray:
        if self.observer is None:
            return obs.marker_positions[0, :2].copy()
        pose = self.observer.observe().poses.get(self.marker)
        if pose is None:
            return np.full(2, np.nan)  # not seen this frame
        return np.asarray(pose["position"])[:2].copy()


def run_once(cfg: dict, variant: str = "full", seed: int = 0, camera: bool = False,
             progress: bool = False) -> dict:
    """One learning run and its tracking evaluation; returns metrics and traces."""
    substeps = cfg["esn_substeps"]
    plant = sim.Plant(cfg["model"], control_dt=cfg["control_dt"] / substeps, seed=seed)
    hand = _HandSensor(plant, cfg, camera)
    n_sensors = plant.n_commands
    relaxed = plant.command_min.copy()
    # The trajectory's centre offset is measured from the relaxed hand (the
    # symmetric hanging arms) or, for an arm whose relaxed posture lies at the
    # edge of its reach (the PAM arm), from the centre of what it reaches.
    origin = cfg.get("trajectory_origin", "relaxed")
    if origin == "workspace":
        traj = _trajectory(cfg, _workspace_centre(plant, seed))
        plant.reset()
        obs = _settle_relaxed(plant)
    elif origin == "relaxed":
        obs = _settle_relaxed(plant)
        traj = _trajectory(cfg, obs.marker_positions[0, :2].copy())
    else:
        raise ValueError(f"unknown trajectory_origin {origin!r}; known: relaxed, workspace")
    goals = trajectories.goal_set(traj, cfg["goal_enlarge"], cfg["n_goals"], seed)
    learner = control.GoalBabbling(n_sensors, 2, plant.command_min, plant.command_max, goals,
                                   babbling_config(cfg, variant, seed))

    sensors = np.zeros((substeps, n_sensors))
    u = relaxed.copy()

    def advance(command):
        nonlocal obs
        for k in range(substeps):
            obs = plant.step(command)
            sensors[k] = obs.actuator_lengths
        return hand.position(obs)

    bar = None
    if progress:
        try:
            from tqdm import tqdm

            # disable=None: no bar when stderr is not a terminal (logs, CI)
            bar = tqdm(total=learner.learning_steps_total, desc=f"{cfg['preset']}/{variant}/seed{seed}",
                       unit="step", leave=False, mininterval=0.5, disable=None)
        except ImportError:
            bar = None

    stage_time = {}
    ctrl_time = []
    goal_dist, goal_start, last_goal = [], [], None
    t_stage = time.perf_counter()
    stage = learner.stage
    fit_s = float("nan")
    while learner.stage != control.BabblingStage.TRACK:
        pos = advance(u)
        before = learner.stage
        t0 = time.perf_counter()
        u = learner.learn_step(sensors, pos)
        dt = time.perf_counter() - t0
        if before == control.BabblingStage.COLLECT and learner.stage != before:
            fit_s = dt  # this step fitted the hyperparameters: reported apart
        elif before == control.BabblingStage.BABBLE:
            ctrl_time.append(dt)
        if learner.stage == control.BabblingStage.BABBLE:
            goal = learner.goal
            goal_start.append(last_goal is None or not np.array_equal(goal, last_goal))
            goal_dist.append(float(np.linalg.norm(pos - goal)))
            last_goal = goal.copy()
        if learner.stage != stage:
            now = time.perf_counter()
            stage_time[stage.name.lower()] = now - t_stage
            t_stage, stage = now, learner.stage
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()

    n = len(traj)
    delay = cfg["delay"]
    laps = cfg["laps"]
    hand_xy = np.zeros((laps * n, 2))
    target_xy = np.zeros((laps * n, 2))
    pos = advance(u)
    for t in range(laps * n):
        t0 = time.perf_counter()
        u = learner.track_step(sensors, pos, traj[(t + delay) % n])
        ctrl_time.append(time.perf_counter() - t0)
        pos = advance(u)
        hand_xy[t] = pos
        target_xy[t] = traj[(t + 1) % n]
    stage_time["track"] = time.perf_counter() - t_stage

    err = np.linalg.norm(hand_xy - target_xy, axis=1)
    lap_rmse = np.sqrt(np.nanmean(err.reshape(laps, n) ** 2, axis=1))
    eval_err = err[-cfg["eval_laps"] * n:]
    rmse = float(np.sqrt(np.nanmean(eval_err ** 2)))
    ctrl_time = np.asarray(ctrl_time)
    return {
        "variant": variant,
        "seed": seed,
        "rmse_m": rmse,
        "rmse_relative": rmse / _semi_major(cfg),
        "lap_rmse_m": lap_rmse,
        "missing_fraction": float(np.mean(~np.isfinite(err))),
        "n_local_gps": int(learner.n_models),
        "n_gp_points": int(learner.n_points),
        "n_learned": int(learner.n_learned),
        "fit_log_marginal_likelihood": learner.fit_log_marginal_likelihood,
        "stage_time_s": stage_time,
        # Babbling and tracking steps (predict + learn); the one-off fit apart.
        "control_step_ms": {"mean": 1e3 * float(ctrl_time.mean()), "p99": 1e3 * float(np.percentile(ctrl_time, 99)),
                            "max": 1e3 * float(ctrl_time.max())},
        "hyperparameter_fit_s": fit_s,
        "control_dt_s": cfg["control_dt"],
        "babbling_closest_approach_m": _closest_approach_summary(goal_dist, goal_start),
        "traces": {"hand_xy": hand_xy, "target_xy": target_xy, "trajectory": traj, "goal_dist": np.asarray(goal_dist),
                   "goal_start": np.asarray(goal_start, bool),
                   "points_per_lap": n},
    }


def _closest_approaches(goal_dist, goal_start) -> tuple[np.ndarray, np.ndarray]:
    """Per babbling goal: the step it ended at and how close the hand came to it."""
    d = np.asarray(goal_dist, float)
    starts = np.flatnonzero(np.asarray(goal_start, bool))
    if len(d) == 0 or len(starts) == 0:
        return np.zeros(0), np.zeros(0)
    ends = np.append(starts[1:], len(d))
    closest = np.array([np.nanmin(d[a:b]) if np.isfinite(d[a:b]).any() else np.nan for a, b in zip(starts, ends)])
    return ends, closest


def _closest_approach_summary(goal_dist, goal_start) -> dict:
    """Mean closest approach to the babbling goals in the first and last tenth of babbling:
    the learning curve in two numbers."""
    _, closest = _closest_approaches(goal_dist, goal_start)
    k = max(1, len(closest) // 10)
    if len(closest) < 2:
        return {"first_tenth": float("nan"), "last_tenth": float("nan"), "goals": int(len(closest))}
    return {"first_tenth": float(np.nanmean(closest[:k])), "last_tenth": float(np.nanmean(closest[-k:])),
            "goals": int(len(closest))}


def _figures(out_dir: str, cfg: dict, r: dict) -> list[str]:
    figure_backend()
    import matplotlib.pyplot as plt

    tr = r["traces"]
    n = tr["points_per_lap"]
    hand, target, traj = tr["hand_xy"], tr["target_xy"], tr["trajectory"]
    names = []
    # Fig. 3: the last ten tracked laps against the target.
    fig, ax = plt.subplots(figsize=(5.5, 5))
    k = min(10, len(hand) // n)
    ax.plot(np.append(traj[:, 0], traj[0, 0]), np.append(traj[:, 1], traj[0, 1]), "k--", lw=2, label="target")
    for lap in range(k):
        seg = hand[len(hand) - (k - lap) * n: len(hand) - (k - lap - 1) * n]
        ax.plot(seg[:, 0], seg[:, 1], lw=0.8, alpha=0.7)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{cfg['preset']}: {k} successive laps, RMSE {1e3 * r['rmse_m']:.1f} mm "
                 f"({r['rmse_relative']:.3f} rel.)")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tracking_laps.png"), dpi=120)
    plt.close(fig)
    names.append("tracking_laps.png")
    # Fig. 5: x and y over time.
    t = np.arange(len(hand)) * cfg["control_dt"]
    fig, axes = plt.subplots(2, 1, figsize=(8, 4.5), sharex=True)
    for i, (ax, lab) in enumerate(zip(axes, "xy")):
        ax.plot(t, target[:, i], "k--", lw=1.2, label="target")
        ax.plot(t, hand[:, i], lw=0.9, label="hand")
        ax.set_ylabel(f"{lab} (m)")
    axes[0].legend(loc="upper right")
    axes[1].set_xlabel("tracking time (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tracking_xy.png"), dpi=120)
    plt.close(fig)
    names.append("tracking_xy.png")
    # Learning curve: how close the hand gets to each babbling goal, and RMSE per tracking lap.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    ends, closest = _closest_approaches(tr["goal_dist"], tr["goal_start"])
    if len(closest):
        w = max(1, len(closest) // 40)
        smooth = np.convolve(np.nan_to_num(closest, nan=np.nanmean(closest)), np.ones(w) / w, mode="valid")
        axes[0].plot(ends, 1e3 * closest, ".", ms=2, alpha=0.3, color="tab:gray")
        axes[0].plot(ends[w - 1:], 1e3 * smooth, color="tab:blue", label=f"running mean of {w} goals")
        axes[0].legend(loc="upper right")
    axes[0].set_xlabel("babbling step")
    axes[0].set_ylabel("closest approach to the goal (mm)")
    axes[0].set_title("goal babbling")
    axes[1].plot(np.arange(1, len(r["lap_rmse_m"]) + 1), 1e3 * np.asarray(r["lap_rmse_m"]), "o-")
    axes[1].set_xlabel("tracking lap")
    axes[1].set_ylabel("RMSE (mm)")
    axes[1].set_title("tracking, learning online")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "learning_curve.png"), dpi=120)
    plt.close(fig)
    names.append("learning_curve.png")
    return names


def _summary(r: dict) -> dict:
    return {k: v for k, v in r.items() if k != "traces"}


def _run_variant(args):
    cfg, variant, seed = args
    return _summary(run_once(cfg, variant, seed, camera=False, progress=False))


def ablation(cfg: dict, seeds: int, base_seed: int, workers: int, progress: bool = False) -> dict:
    """Every variant over ``seeds`` seeds in parallel processes; Welch's t-test vs full."""
    from scipy import stats

    jobs = [(cfg, v, base_seed + s) for v in VARIANTS for s in range(seeds)]
    results = []
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(_run_variant, j) for j in jobs]
        for f in as_completed(futures):
            r = f.result()
            results.append(r)
            if progress:
                print(f"ablation {len(results)}/{len(jobs)}: {r['variant']} seed {r['seed']}: "
                      f"relative RMSE {r['rmse_relative']:.3f}", flush=True)
    results.sort(key=lambda r: (VARIANTS.index(r["variant"]), r["seed"]))
    by_variant = {v: [r for r in results if r["variant"] == v] for v in VARIANTS}
    table = {}
    full = np.array([r["rmse_relative"] for r in by_variant["full"]])
    for v, rs in by_variant.items():
        vals = np.array([r["rmse_relative"] for r in rs])
        entry = {"rmse_relative": vals, "mean": float(vals.mean()), "std": float(vals.std(ddof=1)) if len(vals) > 1 else 0.0}
        if v != "full" and len(vals) > 1:
            t, p = stats.ttest_ind(full, vals, equal_var=False)
            entry["welch_t"] = float(t)
            entry["welch_p"] = float(p)
            entry["full_better"] = bool(full.mean() < vals.mean())
        table[v] = entry
    return table


def _ablation_figure(out_dir: str, cfg: dict, table: dict) -> str:
    figure_backend()
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.5, 4))
    means = [table[v]["mean"] for v in VARIANTS]
    stds = [table[v]["std"] for v in VARIANTS]
    ax.bar(VARIANTS, means, yerr=stds, capsize=5, color=["tab:green", "tab:blue", "tab:orange", "tab:red"])
    for i, v in enumerate(VARIANTS):
        if "welch_p" in table[v]:
            ax.text(i, means[i] + stds[i], f"p={table[v]['welch_p']:.1e}", ha="center", va="bottom", fontsize=8)
    ax.set_ylabel("relative tracking RMSE")
    ax.set_title(f"{cfg['preset']}: ablations, {len(table['full']['rmse_relative'])} seeds (mean ± sd)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "ablation.png"), dpi=120)
    plt.close(fig)
    return "ablation.png"


def run(out_dir: str, seed: int = 0, quick: bool = False, preset: str = "sim1", camera: bool = False,
        ablate: bool = False, seeds: int = 10, workers: int = 2, progress: bool = True) -> dict:
    cfg = preset_config(preset, quick)
    os.makedirs(out_dir, exist_ok=True)
    t0 = time.perf_counter()
    r = run_once(cfg, "full", seed, camera=camera, progress=progress)
    figures = _figures(out_dir, cfg, r)
    metrics = _summary(r)
    timing = {"main_run": time.perf_counter() - t0}
    if ablate:
        if seeds < 2:
            raise ValueError(f"--seeds must be >= 2 for the ablation t-tests, got {seeds}")
        t1 = time.perf_counter()
        metrics["ablation"] = ablation(cfg, seeds, seed, workers, progress)
        timing["ablation"] = time.perf_counter() - t1
        figures.append(_ablation_figure(out_dir, cfg, metrics["ablation"]))
    config = dict(cfg, camera=camera, ablate=ablate, seeds=seeds if ablate else None, quick=quick)
    path = write_result(out_dir, "tracking", config=config, seed=seed, metrics=metrics, timing=timing,
                        figures=figures)
    summary = (f"preset {preset}: relative tracking RMSE {metrics['rmse_relative']:.3f} "
               f"({1e3 * metrics['rmse_m']:.1f} mm over {cfg['eval_laps']} laps), "
               f"{metrics['control_step_ms']['mean']:.2f} ms per control step of {1e3 * cfg['control_dt']:.0f} ms, "
               f"{timing['main_run']:.1f} s wall")
    if ablate:
        summary += "; ablation " + ", ".join(
            f"{v} {metrics['ablation'][v]['mean']:.3f} (p={metrics['ablation'][v]['welch_p']:.1e})"
            for v in VARIANTS[1:])
    return {"result": path, "metrics": metrics, "summary": summary}
