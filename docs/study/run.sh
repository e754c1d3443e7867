#!/bin/sh
# Reproduces the README study "T1 against IT2 with equal tuning effort" from scratch (about 30 minutes on
# the 2-core machine: the two tunes 5 and 3.5 min, the held-out sweep of 16,000 runs about 20 min).
set -e
cd "$(dirname "$0")/../.."
fuzzy tune docs/study/tune_t1.toml --out docs/study/t1 --force
fuzzy tune docs/study/tune_it2.toml --out docs/study/it2 --force
fuzzy sweep docs/study/heldout.toml --out docs/study/heldout --workers 2 --force
python docs/study/report.py docs/study/heldout    # results.md and t1_vs_it2.png
