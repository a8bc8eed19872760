# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 11.758405
beta: 0.22242882912990558
phi_m: 0.5990113786200563
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.6981317007977318
theta_C: 1.1664034754092008
theta_0: 0.14971730228332436
theta_a: -0.10115320339343525
psi_m: 0.006507998821072476
psi_N: 2
psi_a: 2.7175771589379396
psi_0: 0.080758463777644
theta_Bm: 0.2617993877991494
theta_B0: 1.0471975511965976
theta_Ba: -1.3089969389957472
theta_Am: 0.2617993877991494
theta_A0: 0.6582508531459637
theta_Aa: -3.665191429188092
v0: [-0.2899731975078374, 0.0, -0.03897914698880225]
name: monarch-hover-optimized
notes: 'flapgym optimize: monarch-hover, seed 0, start 3; J = 0.0286503 re-simulated
  at rel 1e-10 on 1001 samples'
