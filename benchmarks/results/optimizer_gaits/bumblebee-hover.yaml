# bumblebee gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect bumblebee --gait best_gait.yaml`.
f: 133.39999999999998
beta: 0.5144418455417136
phi_m: 1.1178150699905853
phi_K: 0.0010000000000003487
phi_0: 0.08726646259971638
theta_m: 0.6981317007977316
theta_C: 2.489472370389229
theta_0: 0.004864387487544808
theta_a: 0.04344565765519315
psi_m: 0.08726646259871625
psi_N: 2
psi_a: -1.503726464359125
psi_0: -2.220446049250313e-16
theta_Bm: 0.0022438837314820432
theta_B0: 1.0471975511965976
theta_Ba: -1.3089969389957472
theta_Am: 0.0
theta_A0: 0.5225844694464306
theta_Aa: -3.591720313819451
v0: [-0.029200454018046787, 0.0, -1.3765755547583642e-05]
name: bumblebee-hover-optimized
notes: 'flapgym optimize: bumblebee-hover, seed 0, start 5; J = 0.000252801 re-simulated
  at rel 1e-10 on 1001 samples'
