# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.625ms.yaml`.
f: 11.758405
beta: -0.37827139432942875
phi_m: 0.5855692817786101
phi_K: 0.001000000000000625
phi_0: 0.08726646259971593
theta_m: 0.16380450932645604
theta_C: 0.001
theta_0: -0.14586096317129993
theta_a: 0.788536813372291
psi_m: 0.042088561638444315
psi_N: 2
psi_a: 1.451188429168405
psi_0: -0.04517790096027215
theta_Bm: 0.26179938603803493
theta_B0: 0.7683112034178989
theta_Ba: -1.5707963267948966
theta_Am: 0.1054932583510361
theta_A0: 0.7853979024837989
theta_Aa: -3.665191429188092
v0: [1.4982385297063503, 0.0, -0.30658389981266365]
x_f: [0.138199015937961, 0.0, 0.0]
name: monarch-cruise-1.625ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.625 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.625ms, seed 0, start
  0; J = 0.370259 re-simulated at rel 1e-10 on 1001 samples'
