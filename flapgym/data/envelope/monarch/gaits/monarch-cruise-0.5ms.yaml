# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.5ms.yaml`.
f: 11.758405
beta: -0.33813662242186243
phi_m: 0.5755768838153869
phi_K: 0.001
phi_0: 0.08726639490406485
theta_m: 0.6981317007977318
theta_C: 0.4864443270196139
theta_0: 0.1235656080729971
theta_a: 0.1737923364160774
psi_m: 0.05913646747336308
psi_N: 2
psi_a: -1.0103100876391622
psi_0: -0.02812999512535338
theta_Bm: 5.661938034407135e-08
theta_B0: 1.047196927320733
theta_Ba: -1.3302263559683443
theta_Am: 0.09211053013447647
theta_A0: 0.5824836507742495
theta_Aa: -3.1415926537131726
v0: [0.3560186038069547, 0.0, -0.19758772639825276]
x_f: [0.042522774134757226, 0.0, 0.0]
name: monarch-cruise-0.5ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.5 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.5ms, seed 0, start 1;
  J = 0.0552519 re-simulated at rel 1e-10 on 1001 samples'
