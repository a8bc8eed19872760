# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-2.5ms-fixed-abdomen.yaml`.
f: 11.758405
beta: -0.39269908169872414
phi_m: 1.2472120066914394
phi_K: 0.9989999999999997
phi_0: 0.06178493230330773
theta_m: 0.37067818433315874
theta_C: 0.0010016861587703587
theta_0: 0.2617047968782974
theta_a: 1.5707963267947473
psi_m: 0.0872663126771934
psi_N: 2
psi_a: -0.8244239273992453
psi_0: 1.4992152307102824e-07
theta_Bm: 0.2617993877991494
theta_B0: 0.3152572531169476
theta_Ba: -1.3090547979887666
theta_Am: 0.0
theta_A0: 0.7853978891514648
theta_Aa: -3.141592653589793
v0: [1.9999910502829399, 0.0, -1.019021099651387]
x_f: [0.21261387067378612, 0.0, 0.0]
name: monarch-cruise-2.5ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 2.5 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-2.5ms-fixed-abdomen, seed
  0, start 1; J = 1.01801 re-simulated at rel 1e-10 on 1001 samples'
