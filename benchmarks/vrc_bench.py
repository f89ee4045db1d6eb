#!/usr/bin/env python3
"""VarianceRegularizedController solve time and NLopt algorithm study (issue 15).

The pam_vrc paper chose LD_MMA by running NLopt's algorithms on the Eq. 17
surface. This benchmark does the same on a synthetic antagonistic pair (ours,
not the paper's data): the joint angle q follows the pressure difference of
two muscles whose pressures lag their desired values (first order, 3 steps),
quantised like an encoder; the forward model is the paper's s(4) composition

    s = [q_t, q_t-1, q_t-2, p^a_t, p^b_t, p^a,des_t-1, p^b,des_t-1],  action = [p^a,des_t, p^b,des_t]

-> target Δq = q_t+1 - q_t, one exact GP (ARD SE, hyperparameters by marginal
likelihood) on 100 training points chosen by k-means from 2,000 samples of
random pressure steps. Each algorithm then tracks a reference (a sine with
sharp steps) for STEPS control steps in closed loop on the synthetic pair;
per algorithm: solve time per step (median, p99, max), evaluations, capped
and failed solves, and the objective reached per step relative to the best
any algorithm reached from the same state (the state sequence is replayed
from LD_MMA's run, so every algorithm solves the same problems). Then
LD_MMA in closed loop with c = 0, 1, 1e4: how far the visited states lie
from the training inputs, and the tracking error. The one-step controller
drives this synthetic pair nearly bang-bang (most actions on the bounds):
this benchmark measures the solver, not the paper's control result, which
needs the PAM plant (issue 15's pam_vrc experiment).

Target (issue 15): median LD_MMA solve <= 1 ms per step with 100 points.
Results go to benchmarks/results/vrc.json and a table is printed.

Usage: vrc_bench.py [--quick] [--output PATH]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine_info import machine  # noqa: E402
import myoctl  # noqa: E402
from myoctl import control, gp  # noqa: E402

HERE = Path(__file__).resolve().parent
ALGORITHMS = ("LD_MMA", "LD_SLSQP", "LD_LBFGS", "LN_COBYLA", "LN_BOBYQA", "GN_DIRECT_L")
P_MAX = 3.0            # bar, the paper's cap on the desired pressure
ENCODER = np.radians(0.036)  # the paper's encoder resolution
VARIANCE_WEIGHTS = (0.0, 1.0, 1e4)  # c of Eq. 17 (ours: 1 is the plain expectation)


class SyntheticPair:
    """q'' = k (p_a - p_b) - d q' - s q (per step), pressures lag their desired values."""

    def __init__(self):
        self.p = np.zeros(2)
        self.q, self.v = 0.0, 0.0
        self.qs = [0.0, 0.0, 0.0]
        self.last_des = np.zeros(2)

    def state(self):
        q = np.round(np.array(self.qs[-3:][::-1]) / ENCODER) * ENCODER  # q_t, q_t-1, q_t-2
        return np.concatenate([q, self.p, self.last_des])

    def step(self, des):
        self.p += (des - self.p) / 3.0
        a = 0.02 * (self.p[0] - self.p[1]) - 0.3 * self.v - 0.05 * self.q + 0.01 * np.sin(3 * self.q)
        self.v += a
        self.q += self.v
        self.qs.append(self.q)
        self.last_des = des.copy()
        return np.round(self.q / ENCODER) * ENCODER


def training_data(n_samples, rng):
    pair = SyntheticPair()
    X, y = [], []
    des = rng.uniform(0, P_MAX, 2)
    for t in range(n_samples):
        if t % 15 == 0:
            des = rng.uniform(0, P_MAX, 2)
        s = pair.state()
        q_next = pair.step(des)
        X.append(np.concatenate([s, des]))
        y.append(q_next - s[0])
    return np.array(X), np.array(y)


def forward_model(n_points, rng):
    X, y = training_data(2000, rng)
    idx = gp.select_subset(X, n_points, "kmeans", 0)
    Xs, ys = X[idx], y[idx, None]
    k0 = gp.SEKernel(X.std(axis=0) + 1e-3, float(ys.var()) + 1e-12, 1e-3 * float(ys.var()) + 1e-14)
    fit = gp.fit_hyperparameters(Xs, ys, k0, restarts=2, seed=0, lower=1e-12, upper=1e4)
    g = gp.GaussianProcess(fit.kernel)
    g.fit(Xs, ys)
    return g, Xs


def reference(steps):
    t = np.arange(steps + 1)
    r = np.radians(10.0) * np.sin(2 * np.pi * t / 200.0)
    r[(t // 100) % 2 == 1] += np.radians(5.0)  # sharp steps
    return r


def run(g, algorithm, states, targets, closed_loop, c=1.0):
    cfg = control.VrcConfig()
    cfg.solver.algorithm = algorithm
    cfg.variance_weight = c
    cfg.error_weights = np.array([1.0 / g.kernel.params[-2]])  # Q = 1 / sigma_f^2 (ours)
    vrc = control.VarianceRegularizedController([g], cfg)
    pair = SyntheticPair() if closed_loop else None
    times, evals, objectives, visited = [], [], [], []
    for k in range(len(targets)):
        s = pair.state() if closed_loop else states[k]
        r = vrc.step(s, np.array([targets[k] - s[0]]))
        times.append(r.solve_seconds)
        evals.append(r.n_evaluations)
        objectives.append(r.objective)
        visited.append(s)
        if closed_loop:
            pair.step(r.action)
    return vrc, np.array(times), np.array(evals), np.array(objectives), np.array(visited)


def summary(t):
    t = 1e3 * np.asarray(t)
    return {"median_ms": float(np.median(t)), "p99_ms": float(np.percentile(t, 99)), "max_ms": float(t.max())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="a short smoke run (the test suite)")
    ap.add_argument("--output", type=Path, default=HERE / "results" / "vrc.json")
    args = ap.parse_args(argv)
    steps = 60 if args.quick else 1000
    n_points = 30 if args.quick else 100
    rng = np.random.default_rng(0)
    t0 = time.perf_counter()
    info = machine()
    g, Xs = forward_model(n_points, rng)
    ref = reference(steps)
    # LD_MMA in closed loop gives the state sequence every algorithm then solves.
    _, _, _, _, states = run(g, "LD_MMA", None, ref[1:], closed_loop=True)
    targets = ref[1:]
    rows = {}
    for name in ALGORITHMS:
        vrc, times, evals, objectives, _ = run(g, name, states, targets, closed_loop=False)
        rows[name] = {"solve": summary(times), "evaluations_median": float(np.median(evals)),
                      "capped": int(vrc.n_capped), "failed": int(vrc.n_failed), "objectives": objectives}
    best = np.min(np.stack([r["objectives"] for r in rows.values()]), axis=0)
    for r in rows.values():
        obj = r.pop("objectives")
        r["objective_over_best_median"] = float(np.median(obj / np.maximum(best, 1e-300)))
        r["objective_over_best_p99"] = float(np.percentile(obj / np.maximum(best, 1e-300), 99))
    # The variance term: distance of the visited states to the nearest training
    # input (standardised), and the closed-loop tracking, for c = 0, 1, 1e4.
    distance = {}
    for c in VARIANCE_WEIGHTS:
        vrc, _, _, _, visited = run(g, "LD_MMA", None, ref[1:], closed_loop=True, c=c)
        d = np.min(np.linalg.norm((visited[:, None, :7] - Xs[None, :, :7]) / Xs[:, :7].std(axis=0), axis=2), axis=1)
        q_next = visited[1:, 0]  # the (quantised) angle each step reached
        err = np.degrees(np.sqrt(np.mean((q_next - ref[1:len(q_next) + 1]) ** 2)))
        distance[f"c={c:g}"] = {"median": float(np.median(d)), "p90": float(np.percentile(d, 90)),
                                "tracking_rmse_deg": float(err)}
    result = {"benchmark": "vrc_bench", "issue": 15, "quick": args.quick, "machine": info,
              "versions": {"myoctl": myoctl.__version__},
              "setting": {"n_points": n_points, "n_inputs": int(Xs.shape[1]), "steps": steps,
                          "composition": "s(4) + action (synthetic pair, ours)",
                          "kernel": [float(v) for v in g.kernel.params]},
              "algorithms": rows, "variance_term_distance_to_data": distance,
              "target": {"LD_MMA_median_ms_at_most": 1.0,
                         "held": rows["LD_MMA"]["solve"]["median_ms"] <= 1.0},
              "run_seconds": time.perf_counter() - t0}
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=1))
    print(f"VRC, {n_points} training points, {Xs.shape[1]} inputs, {steps} steps (machine: {info['cpu']})")
    print(f"{'algorithm':>12} {'median ms':>10} {'p99 ms':>8} {'max ms':>8} {'evals':>6} {'capped':>6} "
          f"{'failed':>6} {'obj/best':>9} {'p99':>7}")
    for name, r in rows.items():
        s = r["solve"]
        print(f"{name:>12} {s['median_ms']:>10.3f} {s['p99_ms']:>8.3f} {s['max_ms']:>8.2f} {r['evaluations_median']:>6.0f} "
              f"{r['capped']:>6} {r['failed']:>6} {r['objective_over_best_median']:>9.3f} "
              f"{r['objective_over_best_p99']:>7.2f}")
    print("LD_MMA closed loop: distance of the visited states to the nearest training input (standardised), "
          "tracking RMSE: " + ", ".join(f"{k}: median {v['median']:.2f}, p90 {v['p90']:.2f}, "
                                        f"{v['tracking_rmse_deg']:.2f} deg" for k, v in distance.items()))
    print(f"written: {args.output}")


if __name__ == "__main__":
    main()
