#!/usr/bin/env bash
# Regenerates docs/results/inverse_dynamics (the README's inverse_dynamics table and figures) from the code at
# HEAD: the UR10 stream (shared/data/URpickNplace.mat or $MYOCTL_DATA_DIR; the script stops if it is missing)
# for every method, as given and with every learner given the previous torque, and the four simulated
# arm7_torque streams (each seed records its own); seeds 100-109 held out (the settings were explored on seeds
# 1-2); the seed-100 runs for the figures. About 35 min on this project's 2-core machine with 2 workers. Then:
#   myoctl report docs/results --out /tmp/report.html --readme README.md
set -euo pipefail
cd "$(dirname "$0")/.."
# The recordings sit beside the checkout (shared/data), wherever the myoctl being run is installed.
export MYOCTL_DATA_DIR=${MYOCTL_DATA_DIR:-$(cd .. && pwd)/shared/data}
M=${MYOCTL:-.venv/bin/myoctl}
D=docs/results/inverse_dynamics
S="--seeds 10 --first-seed 100 --workers ${WORKERS:-2}"
rm -rf "$D"
mkdir -p "$D"
$M run inverse_dynamics --preset ur10 --seed 100 --out $D/ur10_seed100 --no-progress
$M sweep inverse_dynamics --preset ur10 $S --out $D/ur10
$M sweep inverse_dynamics --preset ur10_previous_torque $S --out $D/ur10_previous_torque
for p in sim_rhythmic sim_random sim_repeated sim_pick_place; do
  $M sweep inverse_dynamics --preset $p $S --out $D/$p
done
$M run inverse_dynamics --preset sim_pick_place --seed 100 --out $D/sim_pick_place_seed100 --no-progress
$M run inverse_dynamics --preset sim_rhythmic --seed 100 --out $D/sim_rhythmic_seed100 --no-progress
