# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.25ms-fixed-abdomen.yaml`.
f: 11.758404999999996
beta: -0.036436364312602054
phi_m: 0.6110543835062348
phi_K: 0.001
phi_0: 0.08726646259971527
theta_m: 0.6981317007977318
theta_C: 0.9299032797589982
theta_0: 0.14338890073127686
theta_a: 0.1284979604270693
psi_m: 0.04125875668865149
psi_N: 2
psi_a: -0.7654909631008762
psi_0: -0.04600770591006498
theta_Bm: 0.11428425720651071
theta_B0: 1.0471975511965976
theta_Ba: -1.5707963267948952
theta_Am: 0.0
theta_A0: 0.516693393545353
theta_Aa: -3.141592653589793
v0: [0.0009051326013536614, 0.0, -0.12162963745580813]
x_f: [0.02126138706737862, 0.0, 0.0]
name: monarch-cruise-0.25ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 0.25 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.25ms-fixed-abdomen,
  seed 0, start 1; J = 0.0356792 re-simulated at rel 1e-10 on 1001 samples'
