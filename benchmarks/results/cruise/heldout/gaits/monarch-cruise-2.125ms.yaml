# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-2.125ms.yaml`.
f: 11.758405
beta: -0.3922667451902201
phi_m: 0.7120653354133253
phi_K: 0.001
phi_0: 0.08726646259971305
theta_m: 0.16531296300286596
theta_C: 0.005542801944653236
theta_0: -0.11856601213181567
theta_a: 0.7065571872691914
psi_m: 0.04106379738915382
psi_N: 2
psi_a: 1.4429116889930471
psi_0: -0.04620266520956265
theta_Bm: 0.261799387707227
theta_B0: 0.6824378243779412
theta_Ba: -1.5707963267948963
theta_Am: 0.07841243253705638
theta_A0: 0.7853981593654709
theta_Aa: -3.6651914291880914
v0: [1.989931056182377, 0.0, -0.40180051036551745]
x_f: [0.1807217900727182, 0.0, 0.0]
name: monarch-cruise-2.125ms
notes: 'flapgym envelope: least-J periodic gait at U = 2.125 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-2.125ms, seed 0, start
  0; J = 0.634261 re-simulated at rel 1e-10 on 1001 samples'
