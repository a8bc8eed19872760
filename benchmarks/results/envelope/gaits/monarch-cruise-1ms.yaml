# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1ms.yaml`.
f: 11.758404999999998
beta: -0.39269908169872414
phi_m: 0.5470173063377548
phi_K: 0.0010000000000094076
phi_0: 0.0872664625997146
theta_m: 0.4018188792832172
theta_C: 0.33419912472423324
theta_0: -0.09693655120162958
theta_a: 0.33845681753517165
psi_m: 0.01466325572712629
psi_N: 2
psi_a: -0.2233324598641211
psi_0: -0.07260320687159018
theta_Bm: 0.10136205868069191
theta_B0: 0.9524315326432673
theta_Ba: -1.5707963267948966
theta_Am: 0.06868659201895351
theta_A0: 0.6357840144641012
theta_Aa: -3.665191429188092
v0: [0.9030552347841305, 0.0, -0.24082078030635162]
x_f: [0.08504554826951446, 0.0, 0.0]
name: monarch-cruise-1ms
notes: 'flapgym envelope: least-J periodic gait at U = 1 m/s, climb angle 0 deg (x(T)
  - x(0) = U_vec T); flapgym optimize: monarch-cruise-1ms, seed 0, start 1; J = 0.148525
  re-simulated at rel 1e-10 on 1001 samples'
