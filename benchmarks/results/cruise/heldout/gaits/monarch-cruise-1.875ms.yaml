# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.875ms.yaml`.
f: 11.758404999999996
beta: -0.39269908169872336
phi_m: 0.6428565668203102
phi_K: 0.0018429875679445722
phi_0: 0.08726646259971638
theta_m: 0.16124376396056747
theta_C: 0.001
theta_0: -0.13007189049705004
theta_a: 0.7619902153417297
psi_m: 0.043341492198207356
psi_N: 2
psi_a: 1.4576140112477445
psi_0: -0.04392497040050911
theta_Bm: 0.2617993877991494
theta_B0: 0.7235607978056477
theta_Ba: -1.5707963267948946
theta_Am: 0.09372452969918652
theta_A0: 0.7853981633974483
theta_Aa: -3.6651914291880896
v0: [1.7463270529525612, 0.0, -0.3510204642579601]
x_f: [0.15946040300533965, 0.0, 0.0]
name: monarch-cruise-1.875ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.875 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.875ms, seed 0, start
  1; J = 0.492765 re-simulated at rel 1e-10 on 1001 samples'
