# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.75ms.yaml`.
f: 11.758405
beta: -0.39269908169872164
phi_m: 0.5534940977032932
phi_K: 0.0010156281378522376
phi_0: 0.08726646259971527
theta_m: 0.5988815568241131
theta_C: 0.12668146228337132
theta_0: -0.013833853890759085
theta_a: 0.2191658031037227
psi_m: 0.044651147738402265
psi_N: 2
psi_a: -1.02168067674965
psi_0: -0.042615314860314196
theta_Bm: 0.0
theta_B0: 1.0158783279542791
theta_Ba: -1.3302159183484996
theta_Am: 0.05940441257970451
theta_A0: 0.5889667882049148
theta_Aa: -3.1415926535897936
v0: [0.6575304593432303, 0.0, -0.2237706587786674]
x_f: [0.06378416120213584, 0.0, 0.0]
name: monarch-cruise-0.75ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.75 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.75ms, seed 0, start
  0; J = 0.0926012 re-simulated at rel 1e-10 on 1001 samples'
