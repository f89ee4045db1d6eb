"""The paper's claims (Hartmann et al.) as data, set beside ours by the report."""
from __future__ import annotations

from ..base import Claim
from .config import VARIANTS


_PAPER_NOTE = ("the paper gives 'RMSEs 0.15 and 0.3' with no unit and no normaliser. Here: its goal timing "
               "(the next trajectory point each step) and every lap scored, while learning goes on; the error is "
               "the 3-D distance of the hand marker (as the paper's) from a trajectory on the surface the hand "
               "sweeps (our choice: the paper does not say how its targets were placed in 3-D), divided by the "
               "trajectory's semi-major axis (our choice of normaliser); RMSE in metres in result.json")
_OURS_NOTE = ("our protocol, not the paper's: the controller is given the point `delay` steps ahead (the dead "
              "time drops out of the error) and only the last eval_laps laps are scored (a burn-in)")
_BEATS_NOTE = ("Welch's t-test over the sweep's seeds, p < 0.01 (the paper states no test), under the paper's "
               "protocol; error measure as for the RMSE claims")


def _rmse_claims(key: str, arm: str, model: str, paper: float) -> tuple:
    """The paper's RMSE on one arm: under its protocol (the headline) and under ours (labelled)."""
    # The headline model: the full one, without the command fed back (§V-B, a setting measured apart).
    where = {"plant.model": model, "variant": "full", "learner.feed_command": False}
    return (
        Claim(f"{key}_rmse", f"{arm}: tracking RMSE {paper:g}", f"{paper:g} (no unit stated)", "rmse_relative",
              "<=", paper, where=dict(where, **{"evaluation.protocol": "paper"}), protocol=_PAPER_NOTE,
              unit="relative", also=("rmse_m", "mm", 1e3)),
        Claim(f"{key}_rmse_ours", f"{arm}: tracking RMSE {paper:g} — our protocol", f"{paper:g} (no unit stated)",
              "rmse_relative", "<=", paper, where=dict(where, **{"evaluation.protocol": "ours"}),
              protocol=_OURS_NOTE, unit="relative", also=("rmse_m", "mm", 1e3)),
    )


# §IV-C: correlation of the reservoir states with the joint positions,
# velocities and accelerations (≈ 0.9 / 0.3 / 0.2; our reading of the order).
PAPER_RESERVOIR_CORRELATION = {"position": 0.9, "velocity": 0.3, "acceleration": 0.2}
_PLURAL = {"position": "positions", "velocity": "velocities", "acceleration": "accelerations"}
_RESERVOIR_NOTE = ("ρ of a ridge readout from the reservoir states to each joint quantity, fitted on the first half "
                   "of the tracking steps and scored on the second, mean over joints; the paper names the "
                   "quantities, not the estimator, and its three values are read as position / velocity / "
                   "acceleration")

CLAIMS = (_rmse_claims("sim1", "Sim1 (2-DOF arm, 4 muscles)", "arm2_muscle4", 0.15)
          + _rmse_claims("sim2", "Sim2 (6-DOF arm, 12 muscles)", "arm6_muscle12", 0.3)
          + tuple(Claim(f"sim2_beats_{v}", f"the full model tracks better than the {v.replace('_', ' ')} ablation",
                        "better (no test stated)", "rmse_relative", "<", 0.01,
                        where={"plant.model": "arm6_muscle12", "evaluation.protocol": "paper"},
                        kind="beats", cell={"variant": v}, protocol=_BEATS_NOTE, unit="relative")
                  for v in VARIANTS[1:])
          + tuple(Claim(f"sim1_reservoir_{k}", f"Sim1: the reservoir state correlates with the joint {_PLURAL[k]}",
                        f"ρ ≈ {v:g}", f"reservoir_correlation.{k}", ">=", v,
                        where={"plant.model": "arm2_muscle4", "variant": "full", "evaluation.protocol": "paper",
                               "learner.feed_command": False},
                        protocol=_RESERVOIR_NOTE)
                  for k, v in PAPER_RESERVOIR_CORRELATION.items()))
