# A quick look (about a minute per monarch case on 2 cores): fewer starts and iterations.
# Reaches feasible gaits; the paper's J is usually, not always, matched with these.
settings:
  starts: 2
  n_design: 32
  n_samples: 201
  maxiter: 100
  seed: 0
