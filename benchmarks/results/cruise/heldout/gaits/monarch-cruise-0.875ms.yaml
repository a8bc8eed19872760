# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.875ms.yaml`.
f: 11.758405
beta: -0.39269908169872414
phi_m: 0.5499424680917643
phi_K: 0.001000000000129997
phi_0: 0.08726646259971016
theta_m: 0.510650700643358
theta_C: 0.07288003015682974
theta_0: -0.05923365543712816
theta_a: 0.25863438974160524
psi_m: 0.03036551996549331
psi_N: 2
psi_a: -0.8748080934030713
psi_0: -0.05690094263322316
theta_Bm: 0.03585067473570423
theta_B0: 0.9769813507053453
theta_Ba: -1.57079632678736
theta_Am: 0.04316518538824952
theta_A0: 0.6151244298015621
theta_Aa: -3.541990489608213
v0: [0.7890580722293082, 0.0, -0.23262955526177145]
x_f: [0.07441485473582514, 0.0, 0.0]
name: monarch-cruise-0.875ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.875 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.875ms, seed 0, start
  1; J = 0.118296 re-simulated at rel 1e-10 on 1001 samples'
