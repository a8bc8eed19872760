# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-2.25ms-fixed-abdomen.yaml`.
f: 11.758404999995047
beta: -0.39269908167524814
phi_m: 0.9057054882037382
phi_K: 0.2839405912110756
phi_0: -0.4032914506418418
theta_m: 0.12804645592826105
theta_C: 2.9999999997732187
theta_0: -0.04873913552244635
theta_a: -1.570796326787418
psi_m: 1.0785270695428966e-12
psi_N: 2
psi_a: 2.1075822657656893
psi_0: -0.0872664625899613
theta_Bm: 0.2617993877908922
theta_B0: 0.7293112830108085
theta_Ba: -1.5707963267028744
theta_Am: 0.0
theta_A0: 0.7771703675247346
theta_Aa: -3.141592653589793
v0: [1.9999807608048037, 0.0, -0.6598528775615364]
x_f: [0.1913524836064881, 0.0, 0.0]
name: monarch-cruise-2.25ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 2.25 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-2.25ms-fixed-abdomen,
  seed 0, start 0; J = 0.755926 re-simulated at rel 1e-10 on 1001 samples'
