# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.75ms-fixed-abdomen.yaml`.
f: 11.758405
beta: -0.34985311601398383
phi_m: 0.6131552027304531
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.16126595362071872
theta_C: 0.0010000000000001447
theta_0: -0.14727625360311086
theta_a: 0.7925147285572005
psi_m: 0.040792101829992336
psi_N: 2
psi_a: 1.4630832028984235
psi_0: -0.04647436076872413
theta_Bm: 0.2617993877991494
theta_B0: 0.7140519026773509
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.7853981633974472
theta_Aa: -3.141592653589793
v0: [1.6136559818445042, 0.0, -0.32378900945471417]
x_f: [0.14882970947165028, 0.0, 0.0]
name: monarch-cruise-1.75ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 1.75 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.75ms-fixed-abdomen,
  seed 0, start 0; J = 0.429246 re-simulated at rel 1e-10 on 1001 samples'
