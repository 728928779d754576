# Parameter study (docs/experiments.md): push-time limits T ∈ [5, 8] s in Arena 2 (Experiment C's
# setup; compare study_t46.yaml).
extends: exp_c.yaml

behavior:
  push_min_s: 5
  push_max_s: 8

experiment:
  name: study_t58
  trials: 20  # per arm (issue 12: 20 trials per arm on two seed sets)
