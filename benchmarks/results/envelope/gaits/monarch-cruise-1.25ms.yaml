# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.25ms.yaml`.
f: 11.758405
beta: -0.3007348267240266
phi_m: 0.5384012257218851
phi_K: 0.0010000000000005228
phi_0: 0.08726646259971638
theta_m: 0.21770109746242639
theta_C: 0.01059182062189774
theta_0: -0.15585219150092539
theta_a: 0.6554163421298553
psi_m: 0.03323874617442299
psi_N: 2
psi_a: 1.3171636523955046
psi_0: -0.05402771642429348
theta_Bm: 0.24134525601573256
theta_B0: 0.8110001327958734
theta_Ba: -1.5707963267948966
theta_Am: 0.12197460086226222
theta_A0: 0.7853981633974483
theta_Aa: -3.665191429188092
v0: [1.1246435866108953, 0.0, -0.26100689957356626]
x_f: [0.10630693533689306, 0.0, 0.0]
name: monarch-cruise-1.25ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.25 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.25ms, seed 0, start
  0; J = 0.222914 re-simulated at rel 1e-10 on 1001 samples'
