#!/usr/bin/env bash
# Regenerates docs/results/ds_reaching (the README's ds_reaching table and
# figures) from the code at HEAD. Seeds 1-10 are held out: the settings
# (controller.time_scale, teacher.clearance_m, the start grid) were chosen on
# seed 0, whose sweeps are kept as tuning_*; the grasp preset's time_scale on
# seeds 0 and 11-17 (tuning_time_scale_grasp_seeds11_18 keeps part of it) and
# teacher.front_reach_m and model.initialisation on seeds 11-18. About 50 min
# on this project's 2-core machine with 2 workers. Then:
#   myoctl report docs/results --out /tmp/report.html --readme README.md
set -euo pipefail
cd "$(dirname "$0")/.."
M=${MYOCTL:-.venv/bin/myoctl}
D=docs/results/ds_reaching
W="--workers ${WORKERS:-2}"
rm -rf "$D"
mkdir -p "$D"
for p in box grasp box_moved; do
  $M sweep ds_reaching --preset $p --seeds 10 --first-seed 1 $W --out $D/$p
  $M run ds_reaching --preset $p --seed 1 --out $D/${p}_seed1 --no-progress
done
# The grasp tuning sweeps with FRONT_OLD were made before teacher.front_reach_m was chosen (the
# teacher then came from the front from 3 cm behind the piece on): they run at that setting, as they
# were chosen; the last two sweeps chose it and checked the time scale at it.
# Every tuning sweep before the last one was made before model.initialisation was chosen (EM then
# started from k-means++ seeds): they run at that setting (INIT_OLD).
INIT_OLD="--set model.initialisation=kmeans++"
FRONT_OLD="--set teacher.front_reach_m=0.03 $INIT_OLD"
$M sweep ds_reaching --preset box $INIT_OLD --grid controller.time_scale=4,8,12,16 --seeds 1 --first-seed 0 $W \
  --out $D/tuning_time_scale_box
$M sweep ds_reaching --preset grasp $FRONT_OLD --grid controller.time_scale=4,8,12,16 --seeds 1 --first-seed 0 $W \
  --out $D/tuning_time_scale_grasp
$M sweep ds_reaching --preset grasp $FRONT_OLD --grid controller.time_scale=8,10,12 --seeds 8 --first-seed 11 $W \
  --out $D/tuning_time_scale_grasp_seeds11_18
$M sweep ds_reaching --preset box $INIT_OLD --grid model.max_components=8,16 --seeds 1 --first-seed 0 $W \
  --out $D/tuning_max_components_box
$M sweep ds_reaching --preset grasp $FRONT_OLD --grid model.max_components=4,8,12,16 --seeds 1 --first-seed 0 $W \
  --out $D/tuning_max_components_grasp
$M sweep ds_reaching --preset grasp $INIT_OLD --grid teacher.front_reach_m=0.0,0.03,0.06,0.09 --seeds 8 --first-seed 11 $W \
  --out $D/tuning_front_reach_grasp_seeds11_18
# The time scale checked again at the chosen front_reach_m (10 kept).
$M sweep ds_reaching --preset grasp $INIT_OLD --grid controller.time_scale=8,10,12 --seeds 8 --first-seed 11 $W \
  --out $D/tuning_time_scale_grasp_front9_seeds11_18
# EM's start for the task models, chosen last (time kept), on the grasp tuning seeds and the box's seed 0.
$M sweep ds_reaching --preset grasp --grid model.initialisation=time,kmeans++ --seeds 8 --first-seed 11 $W \
  --out $D/tuning_initialisation_grasp_seeds11_18
$M sweep ds_reaching --preset box --grid model.initialisation=time,kmeans++ --seeds 1 --first-seed 0 $W \
  --out $D/tuning_initialisation_box
# The time scale checked again at the time-based start (10 kept).
$M sweep ds_reaching --preset grasp --grid controller.time_scale=8,10,12 --seeds 8 --first-seed 11 $W \
  --out $D/tuning_time_scale_grasp_time_init_seeds11_18
# K's cap checked again at the time-based start (BIC takes the cap; 8 kept).
$M sweep ds_reaching --preset grasp --grid model.max_components=8,12,16 --seeds 8 --first-seed 11 $W \
  --out $D/tuning_max_components_grasp_time_init_seeds11_18
