"""The paper's claims (Polydoros et al.) that the stream part can check, as data set beside ours by the report.

Not yet checked (issue 17): Figs. 3-4 (the PCA layer, the reservoir size) and Table II on the repeated set. The
issue's own targets on the UR10 stream are claims too, labelled as not the paper's.
"""
from __future__ import annotations

from ..base import Claim

_UR10_NOTE = ("nMSE per joint (MSE / variance of the evaluated targets) averaged over the 6 joints, every "
              "sample of the stream predicted before it is learned, inputs and targets standardised on the "
              "hyper part; LWPR is myoctl's C++ implementation (its initial metric chosen on the hyper part), not "
              "the paper's library; the GP family's kernels by ML-II on the hyper part, every other setting ours")
_TIME_NOTE = ("our machine (2-core VM), the UR10 stream (the paper's Table II is on its repeated rhythmic set, "
              "8,918 samples, on its own machine), median per sample, C++ loop")

_TARGET = "(not the paper's: issue 17's target)"
_SIM_NOTE = ("arm7_torque streams of our making at 125 Hz (the paper's 120 Hz is no whole number of our 1 ms physics "
             "steps), each seed its own recording; nMSE per joint averaged; inputs standardised on the first 1,000 "
             "samples, which also fit the GP kernel and choose LWPR's metric; Welch's t-test over the seeds")

CLAIMS = (
    Claim("ur10_pcesn_lowest", "Fig. 7: on the UR10 pick-and-place stream PC-ESN has the lowest error",
          "lowest of PC-ESN, LWPR, LGP, SSGPR", "ranking.pcesn_rank", "<=", 1, where={"preset": "ur10"},
          protocol=_UR10_NOTE + "; rank 1 = lowest nMSE of the methods run", unit="rank",
          also=("methods.pcesn.nmse", "nMSE", 1)),
    Claim("ur10_pcesn_lowest_fair", "Fig. 7, with every learner given the previous torque the PC-ESN feeds back",
          "lowest of PC-ESN, LWPR, LGP, SSGPR", "ranking.pcesn_rank", "<=", 1,
          where={"preset": "ur10_previous_torque"},
          protocol=_UR10_NOTE + "; ours: the GP family also gets the previous sample's measured torques as inputs",
          unit="rank", also=("methods.pcesn.nmse", "nMSE", 1)),
    Claim("table2_pcesn_train", "Table II: PC-ESN training time per sample at 600 units", "30.38 ms",
          "timing.pcesn.update_ms.median", "<=", 30.38, where={"preset": "ur10"}, protocol=_TIME_NOTE, unit="ms"),
    Claim("table2_pcesn_predict", "Table II: PC-ESN prediction time per sample at 600 units", "0.56 ms",
          "timing.pcesn.predict_ms.median", "<=", 0.56, where={"preset": "ur10"}, protocol=_TIME_NOTE, unit="ms"),
    Claim("table2_lgp_train", "Table II: LGP training time per sample", "11.10 ms",
          "timing.local_gp_set.update_ms.median", "<=", 11.10, where={"preset": "ur10"}, protocol=_TIME_NOTE,
          unit="ms"),
    Claim("table2_lwpr_train", "Table II: LWPR training time per sample", "5.73 ms",
          "timing.lwpr.update_ms.median", "<=", 5.73, where={"preset": "ur10"}, protocol=_TIME_NOTE, unit="ms"),
    Claim("table2_ssgpr_train", "Table II: SSGPR training time per sample", "0.36 ms",
          "timing.ssgpr.update_ms.median", "<=", 0.36, where={"preset": "ur10"}, protocol=_TIME_NOTE, unit="ms"),
    *(Claim(f"fig6_{kind}_ssgpr_best", f"Fig. 6: SSGPR converges to the lowest error on the {kind} set",
            "SSGPR best", "ranking.rank.ssgpr", "<=", 1, where={"preset": f"sim_{kind}"}, protocol=_SIM_NOTE,
            unit="rank", also=("methods.ssgpr.nmse", "nMSE", 1)) for kind in ("rhythmic", "repeated")),
    *(Claim(f"fig6_{kind}_pcesn_beats_{other}", f"Fig. 6: PC-ESN ahead of {label} on the {kind} set",
            f"PC-ESN < {label}", "methods.pcesn.nmse", "<", 0.05, where={"preset": f"sim_{kind}"},
            kind="beats_metric", other=f"methods.{other}.nmse", protocol=_SIM_NOTE, unit="nMSE")
      for kind in ("rhythmic", "repeated") for other, label in (("lwpr", "LWPR"), ("local_gp_set", "LGP"))),
    Claim("fig5_pcesn_comparable", "Fig. 5: PC-ESN generalises comparably (rhythmic set, trained then tested)",
          "comparable nMSE", "ranking.test_over_best.pcesn", "<=", 1.5, where={"preset": "sim_rhythmic"},
          protocol=_SIM_NOTE + "; the test part is another draw of the same family, learning off; 'comparable' "
                               "read as within 1.5x of the best method's test nMSE", unit="x best"),
    Claim("fig7_sim_pcesn_lowest", "Fig. 7: PC-ESN has the lowest error on the simulated pick-and-place stream",
          "lowest", "ranking.rank.pcesn", "<=", 1, where={"preset": "sim_pick_place"}, protocol=_SIM_NOTE,
          unit="rank", also=("methods.pcesn.nmse", "nMSE", 1)),
    *(Claim(f"fig7_sim_pcesn_stabler_than_{other}",
            f"Fig. 7: PC-ESN more stable than {label} around the payload changes (simulated pick and place)",
            f"PC-ESN < {label}", "methods.pcesn.nmse_after_change", "<", 0.05, where={"preset": "sim_pick_place"},
            kind="beats_metric", other=f"methods.{other}.nmse_after_change",
            protocol=_SIM_NOTE + "; nMSE over the 100 samples after each pick-up and put-down", unit="nMSE")
      for other, label in (("lwpr", "LWPR"), ("ssgpr", "SSGPR"))),
    Claim("target_pcesn", "myoctl target: PC-ESN on the UR10 stream at least as good as the best ESN peer",
          _TARGET + " ≤ 0.40", "methods.pcesn.nmse", "<=", 0.40, where={"preset": "ur10"}, protocol=_UR10_NOTE,
          unit="nMSE"),
    Claim("target_best", "myoctl target: the best myoctl learner on the UR10 stream", _TARGET + " ≤ 0.30",
          "ranking.best_nmse", "<=", 0.30, where={"preset": "ur10"}, protocol=_UR10_NOTE, unit="nMSE"),
    Claim("target_bounded", "myoctl target: no learner ever predicts more than 10x the target's range",
          _TARGET + " ≤ 10", "ranking.max_range_ratio", "<=", 10.0, where={"preset": "ur10"},
          protocol="the largest |prediction| over the stream and the joints, over the joint's target range "
                   "(max - min)", unit="x range"),
)
