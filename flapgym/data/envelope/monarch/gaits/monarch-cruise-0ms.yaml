# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0ms.yaml`.
f: 11.758405
beta: 0.22432560922003386
phi_m: 0.5984917435510089
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.6981317007977318
theta_C: 1.1670065526866202
theta_0: 0.14897556440377047
theta_a: -0.09359115233941107
psi_m: 0.0
psi_N: 2
psi_a: 1.831600425636001
psi_0: 0.0872664625997157
theta_Bm: 0.2617993877991491
theta_B0: 1.0471975511965976
theta_Ba: -1.3089969389957488
theta_Am: 0.26179938779914835
theta_A0: 0.6584738102405367
theta_Aa: -3.665191429188092
v0: [-0.2891969343688516, 0.0, -0.035937298180795066]
name: monarch-cruise-0ms
notes: 'flapgym envelope: least-J periodic gait at U = 0 m/s, climb angle 0 deg (x(T)
  - x(0) = U_vec T); flapgym optimize: monarch-cruise-0ms, seed 0, start 0; J = 0.028661
  re-simulated at rel 1e-10 on 1001 samples'
