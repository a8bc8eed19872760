# flapgym optimize: the default settings (the ones docs/optimizer.md's table uses).
# Use with `flapgym optimize --config configs/optimizer/default.yaml ...`; command-line
# options override these. Keys are the fields of flapgym.baselines.OptimizerSettings.
settings:
  starts: 6          # local SLSQP solves, from the best-ranked design points
  n_design: 64       # scrambled Sobol points screened for the starts (seeded)
  n_samples: 201     # objective samples per wingbeat while optimising (final J: 1001 at rel 1e-10)
  maxiter: 200       # SLSQP iterations per start
  seed: 0
  backend: process   # or ray (pip install 'flapgym[distributed]')
  formulation: full  # or reduced (v0 shot inside every evaluation), see docs/optimizer.md
  # workers: 2       # default: the machine's cores
  # budget_s: 900    # default: no wall-clock budget (needed for determinism)
