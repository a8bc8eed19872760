# bumblebee gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect bumblebee --gait best_gait.yaml`.
f: 133.39999999999998
beta: 0.5144417167661316
phi_m: 1.1178150453341265
phi_K: 0.001000000000005431
phi_0: 0.0872664625996773
theta_m: 0.6981317007977317
theta_C: 2.489479063877753
theta_0: 0.00486446896101822
theta_a: 0.04344669810391011
psi_m: 0.08726646259871639
psi_N: 2
psi_a: -1.5037251208985731
psi_0: -8.326672684688674e-17
theta_Bm: 0.002243878989767159
theta_B0: 1.047197551196597
theta_Ba: -1.3089969389957488
theta_Am: 1.4214905924987186e-17
theta_A0: 0.522583688335795
theta_Aa: -3.5917203130857756
v0: [-0.029200431456387753, 0.0, -1.3770004967097228e-05]
name: bumblebee-hover-optimized
notes: 'flapgym optimize: bumblebee-hover, seed 0, start 5; J = 0.000252801 re-simulated
  at rel 1e-10 on 1001 samples'
