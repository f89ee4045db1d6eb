"""The paper's claims (Hersch et al.) as data, set beside ours by the report."""
from __future__ import annotations

from ..base import Claim
from .config import ControllerConfig

# Fig. 8: successes from new start positions (the paper's counts) and the rates as the paper states them.
PAPER_SUCCESSES = {("box", "velocity"): (22, 24), ("box", "acceleration"): (24, 24),
                   ("grasp", "velocity"): (5, 21), ("grasp", "acceleration"): (18, 21)}
PAPER_PERCENT = {("box", "velocity"): 91, ("box", "acceleration"): 100, ("grasp", "velocity"): 24,
                 ("grasp", "acceleration"): 86}

_END = ControllerConfig()  # when a reproduction is judged: the defaults' end of the motion
_SUCCESS_NOTE = ("successes over the start grid (24 box / 21 grasp starts spread by farthest-point sampling over "
                 "the reachable table, 4 cm above it), judged in the simulator once the motion has ended "
                 f"(gamma < {_END.gamma_done:g} and the hand at rest, at most "
                 f"{_END.steps + _END.settle_max_steps} steps; the paper does not say when it judged): "
                 "box = the released object ends inside the box and neither it nor the arm touched the box before; grasp = the piece between "
                 "thumb and fingers, tilted < 15 deg, moved < 2 cm. Our scripted teacher, our arm4_reach scene; "
                 "the paper's constants (alpha 0.12, beta 0.06, alpha_gamma 0.06) over controller.time_scale "
                 "control steps (the paper gives no time unit). Mean over the seeds")
_OBJECT_NOTE = ("the criterion as our issue words it ('the object ends inside the box without touching its walls') "
                "read literally, a second row: a box success needs only "
                "that the object did not touch the box (the arm may; under it the attractor alone, whose arm sweeps "
                "into the box, succeeds often: see attractor_object_success_rate). ")
_TASK = {"box": "putting the object into the box", "grasp": "reaching to grasp the chess piece"}


def _success_claims() -> tuple:
    out = []
    for (task, model), (k, n) in PAPER_SUCCESSES.items():
        if model == "acceleration":
            relation, statement = ">=", f"Fig. 8, {_TASK[task]}: the acceleration model succeeds from {k} of {n} starts"
        elif task == "box":
            relation, statement = ">=", f"Fig. 8, {_TASK[task]}: the velocity model succeeds from {k} of {n} starts"
        else:
            relation, statement = "<=", (f"Fig. 7-8, {_TASK[task]}: the velocity model fails from most starts "
                                         f"({k} of {n} succeed)")
        out.append(Claim(f"{task}_{model}_success", statement, f"{k}/{n} = {PAPER_PERCENT[(task, model)]} %",
                         f"{model}_success_rate", relation, k / n, where={"task": task, "preset": task},
                         protocol=_SUCCESS_NOTE, unit="success rate",
                         also=(f"{model}_successes", "starts", 1)))
        if task == "box":
            out.append(Claim(f"box_{model}_success_object", statement + " (only the object must not touch the "
                             "box)", f"{k}/{n} = {PAPER_PERCENT[(task, model)]} %",
                             f"{model}_object_success_rate", relation, k / n, where={"task": task, "preset": task},
                             protocol=_OBJECT_NOTE + _SUCCESS_NOTE, unit="success rate",
                             also=(f"{model}_object_successes", "starts", 1)))
    out.append(Claim("grasp_acceleration_beats_velocity",
                     "the acceleration model copes with new starts where the velocity model does not (grasp)",
                     "86 % vs 24 %", "acceleration_success_rate", ">", 0.05, kind="beats_metric",
                     other="velocity_success_rate", where={"task": "grasp", "preset": "grasp"},
                     protocol="Welch's t-test over the seeds; " + _SUCCESS_NOTE, unit="success rate"))
    out.append(Claim("box_moved_replans", "Fig. 6: when the box moves during the motion, the acceleration model "
                                          "re-plans online and still puts the object into the box",
                     "succeeds (one example)", "acceleration_success_rate", ">=", 0.9,
                     where={"preset": "box_moved"},
                     protocol="the box moved 6 cm to the right (-y, away from the starts) at step 60 of every reproduction, the target read every "
                              "step; 'still succeeds' read as from at least 90 % of the starts (ours); "
                              + _SUCCESS_NOTE, unit="success rate", also=("acceleration_successes", "starts", 1)))
    return tuple(out)


CLAIMS = _success_claims()
