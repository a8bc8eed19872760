# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.375ms.yaml`.
f: 11.758405
beta: -0.25710731530952713
phi_m: 0.5922632871874726
phi_K: 0.0016562912265871983
phi_0: 0.08726646259971615
theta_m: 0.6981317007977317
theta_C: 0.866756609923599
theta_0: 0.16238700945201012
theta_a: 0.14050587807309567
psi_m: 0.060039215473107796
psi_N: 2
psi_a: -1.055860018281443
psi_0: -0.027227247125608672
theta_Bm: 0.0024125489443615022
theta_B0: 1.0471975511965976
theta_Ba: -1.5707963267948966
theta_Am: 0.10198449760932754
theta_A0: 0.5853592879729002
theta_Aa: -3.141592653589793
v0: [0.19322734918308243, 0.0, -0.17707000354464475]
x_f: [0.03189208060106792, 0.0, 0.0]
name: monarch-cruise-0.375ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.375 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.375ms, seed 0, start
  1; J = 0.0434599 re-simulated at rel 1e-10 on 1001 samples'
