#!/usr/bin/env bash
# Regenerates docs/results/tracking (the README's tracking table and figures)
# and benchmarks/results/tracking_noise.json from the code at HEAD.
# Seeds 100-109 are held out: the presets were tuned on seeds 0-9.
# About 25 min on this project's 2-core machine (measured at 17e0ae7). Then:
#   myoctl report docs/results --out /tmp/report.html --readme README.md
set -euo pipefail
cd "$(dirname "$0")/.."
M=${MYOCTL:-.venv/bin/myoctl}
D=docs/results/tracking
S="--seeds 10 --first-seed 100 --workers ${WORKERS:-2}"
rm -rf "$D"
mkdir -p "$D"
$M run tracking --preset sim1 --seed 100 --video --out $D/sim1 --no-progress
$M sweep tracking --preset sim1 --grid evaluation.protocol=paper,ours $S --out $D/sim1_protocols
$M sweep tracking --preset sim2 --grid variant=full,no_esn,no_gp,random_babbling --reference variant=full $S \
  --out $D/sim2_ablation
$M sweep tracking --preset sim2 --set evaluation.protocol=ours $S --out $D/sim2_ours
$M run tracking --preset pam17 --seed 100 --out $D/pam17 --no-progress
$M run tracking --preset pam17_lengths --seed 100 --out $D/pam17_lengths --no-progress
$M sweep tracking --preset paper_sim1 $S --out $D/paper_sim1
$M run tracking --preset paper_sim2 --seed 100 --out $D/paper_sim2 --no-progress
$M run tracking --preset paper_pam17 --seed 100 --out $D/paper_pam17 --no-progress
$M sweep tracking --preset sim1 --grid learner.feed_command=false,true --reference learner.feed_command=false $S \
  --out $D/sim1_feed_command
${PYTHON:-.venv/bin/python} benchmarks/tracking_noise.py --seeds 5 --first-seed 100
