# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.25ms-fixed-abdomen.yaml`.
f: 11.758404999999998
beta: -0.3920371782959851
phi_m: 0.5487833143592048
phi_K: 0.0010250105121781124
phi_0: 0.08726646259971638
theta_m: 0.25438042495749696
theta_C: 0.001
theta_0: -0.14417884452719565
theta_a: 0.5429874391075109
psi_m: 0.023732088212556648
psi_N: 2
psi_a: 1.1793617971989292
psi_0: -0.06353437438615982
theta_Bm: 0.20088074160728134
theta_B0: 0.8915963161598921
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.6478460590105259
theta_Aa: -3.141592653589793
v0: [1.1230634160194086, 0.0, -0.25628365205008546]
x_f: [0.10630693533689309, 0.0, 0.0]
name: monarch-cruise-1.25ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 1.25 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.25ms-fixed-abdomen,
  seed 0, start 0; J = 0.223093 re-simulated at rel 1e-10 on 1001 samples'
