# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.625ms.yaml`.
f: 11.758405
beta: -0.392699081698724
phi_m: 0.5628844861006183
phi_K: 0.0017974074262531517
phi_0: 0.08726646259971638
theta_m: 0.6662816943741032
theta_C: 0.00700981148963459
theta_0: 0.06519246009239388
theta_a: 0.19291788787450725
psi_m: 0.053064220305561446
psi_N: 2
psi_a: -1.014127896465526
psi_0: -0.034202242293155015
theta_Bm: 0.0
theta_B0: 1.0471975511965974
theta_Ba: -1.3897959141847838
theta_Am: 0.0769736185989978
theta_A0: 0.5686823479475205
theta_Aa: -3.141592653589793
v0: [0.5106675466671521, 0.0, -0.2120984138769527]
x_f: [0.05315346766844653, 0.0, 0.0]
name: monarch-cruise-0.625ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.625 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.625ms, seed 0, start
  1; J = 0.0715949 re-simulated at rel 1e-10 on 1001 samples'
