# Parameter study (docs/experiments.md): push-time limits T ∈ [4, 6] s in Arena 2 (Experiment C's
# setup; compare study_t58.yaml).
extends: exp_c.yaml

behavior:
  push_min_s: 4
  push_max_s: 6

experiment:
  name: study_t46
  trials: 20  # per arm (issue 12: 20 trials per arm on two seed sets)
