#!/usr/bin/env bash
# Regenerates docs/results/body_scheme (the README's body_scheme table and
# figures) from the code at HEAD. Seeds 240-259 are held out: the settings
# were developed on seeds 0-2 and 100, the GP lengthscale chosen on seeds
# 0-17 (Table I) and 0-5 (Fig. 7): the tuning_lengthscale_* sweeps below;
# seeds 200-219 (the held-out set until the failing-run fix of stop 37 was
# found on its deformed-limb runs 204, 207, 208, 217 and 219) and 220-239 (the held-out set at a 1 rad
# lengthscale; deformed-limb seed 230 was traced) have been looked at. The
# learner.learn_beyond_thresholds = false default was chosen on dev seeds 0-5
# (the tuning_learn_beyond_thresholds_* sweeps below) after 240-259 had shown,
# at the previous code, that a blocked roll joint goes mostly unnoticed at the
# paper's noise (also seen on the dev seeds): 240-259 stay the held-out set.
# learner.drop_contradicted was chosen on the dev seeds as well (the last
# sweeps below) and measured once on 240-259 before it became the default; the
# lengthscale and learn_beyond_thresholds sweeps were made before it existed
# (the folders in the repository are those runs) and are run here without it
# (DROP_OFF below), as they were chosen: without it the code takes the path it
# took then.
# Table I: 20 runs per fault and noise level, and without rival recall at the
# vision noise (the ablation); Fig. 7 (and its extension to the 6-DOF arm): 10
# runs per noise level. About 120 min on
# this project's 2-core machine with 2 workers. Then:
#   myoctl report docs/results --out /tmp/report.html --readme README.md
set -euo pipefail
cd "$(dirname "$0")/.."
M=${MYOCTL:-.venv/bin/myoctl}
D=docs/results/body_scheme
W="--workers ${WORKERS:-2}"
DROP_OFF="--set learner.drop_contradicted=false"
rm -rf "$D"
mkdir -p "$D"
$M run body_scheme --preset blocked_joint --seed 240 --out $D/blocked_joint_seed240 --no-progress
$M run body_scheme --preset fig7 --seed 240 --out $D/fig7_seed240 --no-progress
$M run body_scheme --preset fig7_paper_noise --seed 240 --out $D/fig7_paper_noise_seed240 --no-progress
$M run body_scheme --preset fig7_arm6 --seed 240 --out $D/fig7_arm6_seed240 --no-progress
for p in blocked_joint blocked_joint_paper_noise deformed_limb deformed_limb_paper_noise; do
  $M sweep body_scheme --preset $p --seeds 20 --first-seed 240 $W --out $D/$p
done
# The ablation: remembered models recalled only after change_samples samples in a row.
for p in blocked_joint deformed_limb; do
  $M sweep body_scheme --preset $p --set learner.rival_recall=false --seeds 20 --first-seed 240 $W \
    --out $D/${p}_no_rival_recall
done
# The ablation of learner.learn_beyond_thresholds on the held-out seeds (an established valid model
# learning the samples it mispredicts beyond a threshold, as before it was chosen).
for p in blocked_joint blocked_joint_paper_noise deformed_limb deformed_limb_paper_noise; do
  $M sweep body_scheme --preset $p --set learner.learn_beyond_thresholds=true --seeds 20 --first-seed 240 $W \
    --out $D/${p}_learn_beyond_thresholds
done
for p in fig7 fig7_paper_noise tool tool_paper_noise fig7_arm6 fig7_arm6_paper_noise; do
  $M sweep body_scheme --preset $p --seeds 10 --first-seed 240 $W --out $D/$p
done
# The lengthscale's choice, on the dev seeds (not the held-out ones).
for p in deformed_limb blocked_joint; do
  $M sweep body_scheme --preset $p $DROP_OFF --grid learner.lengthscale=1.0,2.0 --seeds 18 --first-seed 0 $W \
    --out $D/tuning_lengthscale_$p
done
for p in fig7 fig7_paper_noise; do
  $M sweep body_scheme --preset $p $DROP_OFF --grid learner.lengthscale=1.0,2.0 --seeds 6 --first-seed 0 $W \
    --out $D/tuning_lengthscale_$p
done
# Whether an established valid model learns what it mispredicts, on the dev seeds.
for p in blocked_joint blocked_joint_paper_noise deformed_limb deformed_limb_paper_noise; do
  $M sweep body_scheme --preset $p $DROP_OFF --grid learner.learn_beyond_thresholds=false,true --seeds 6 --first-seed 0 $W \
    --out $D/tuning_learn_beyond_thresholds_$p
done
# learner.drop_contradicted (the default once every folder here was regenerated with it): chosen
# against false on the dev seeds (0-17 for Table I at the vision core's noise, 0-5 at the paper's and for
# Fig. 7), after dev seeds 6 and 10 of the deformed limb had been traced, and measured once on the
# held-out seeds at the vision core's noise before it became the default (those runs are the default
# rows above now); these sweeps were run again, dev seeds first, after a young model's drops in add()
# were held back until its window holds test_window samples (stop 43: a quick Fig. 7 run had shown
# good samples dropped from windows of 5-8). Its ablation on the held-out seeds at the vision core's
# noise (at the paper's the outlier gate seldom acts: the dev seeds' runs were bit for bit the same).
for p in deformed_limb blocked_joint; do
  $M sweep body_scheme --preset $p --grid learner.drop_contradicted=false,true --seeds 18 --first-seed 0 $W \
    --out $D/tuning_drop_contradicted_$p
done
for p in deformed_limb_paper_noise blocked_joint_paper_noise fig7; do
  $M sweep body_scheme --preset $p --grid learner.drop_contradicted=false,true --seeds 6 --first-seed 0 $W \
    --out $D/tuning_drop_contradicted_$p
done
for p in deformed_limb blocked_joint; do
  $M sweep body_scheme --preset $p $DROP_OFF --seeds 20 --first-seed 240 $W --out $D/${p}_no_drop_contradicted
done
