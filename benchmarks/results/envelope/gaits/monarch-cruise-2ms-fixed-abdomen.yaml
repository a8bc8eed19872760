# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-2ms-fixed-abdomen.yaml`.
f: 11.758405
beta: -0.3790429206320809
phi_m: 0.6776639750704754
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.1618028749123395
theta_C: 0.001
theta_0: -0.1300324507038253
theta_a: 0.7355583445381377
psi_m: 0.0431749559626651
psi_N: 2
psi_a: 1.4702013913328154
psi_0: -0.04409150663605137
theta_Bm: 0.26179938779914935
theta_B0: 0.6928087674864065
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.7853981633974483
theta_Aa: -3.141592653589793
v0: [1.860391083008291, 0.0, -0.3717675383612947]
x_f: [0.1700910965390289, 0.0, 0.0]
name: monarch-cruise-2ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 2 m/s, climb angle 0 deg (x(T)
  - x(0) = U_vec T); flapgym optimize: monarch-cruise-2ms-fixed-abdomen, seed 0, start
  0; J = 0.561245 re-simulated at rel 1e-10 on 1001 samples'
