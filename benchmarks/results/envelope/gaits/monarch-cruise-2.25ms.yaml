# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-2.25ms.yaml`.
f: 11.758405
beta: -0.24677157990108195
phi_m: 1.009618693371428
phi_K: 0.016301540897215496
phi_0: -0.29937824562331916
theta_m: 0.45936604942643056
theta_C: 0.0010000000000056958
theta_0: -0.40166462446047957
theta_a: -0.5476022397551448
psi_m: 0.0
psi_N: 2
psi_a: 2.4278498011536254
psi_0: -0.08726646259971607
theta_Bm: 0.2617993877991494
theta_B0: 1.0471975511965976
theta_Ba: -1.5707963267948966
theta_Am: 0.2617993877991494
theta_A0: 0.7383476950548911
theta_Aa: -3.141592653589793
v0: [1.9999879869296409, 0.0, -0.28680230182531086]
x_f: [0.19135248360640753, 0.0, 0.0]
name: monarch-cruise-2.25ms
notes: 'flapgym envelope: least-J periodic gait at U = 2.25 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-2.25ms, seed 0, start
  1; J = 0.744088 re-simulated at rel 1e-10 on 1001 samples'
