# Parameter study (docs/experiments.md): Δτ = 40 px in Experiment A's setup (compare
# study_dtau20.yaml).
extends: exp_a.yaml

behavior:
  d1d2_threshold_px: 40

experiment:
  name: study_dtau40
  trials: 20  # per arm (issue 12: 20 trials per arm on two seed sets)
