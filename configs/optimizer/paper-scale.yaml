# Closer to the paper's MultiStart setup (25 start points), for a machine with more cores
# or a Ray cluster: `flapgym optimize --config configs/optimizer/paper-scale.yaml --backend ray ...`
settings:
  starts: 25
  n_design: 256
  n_samples: 201
  maxiter: 300
  seed: 0
