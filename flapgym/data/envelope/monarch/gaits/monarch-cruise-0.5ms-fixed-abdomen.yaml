# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.5ms-fixed-abdomen.yaml`.
f: 11.758405
beta: -0.33422076217620195
phi_m: 0.5803189757051433
phi_K: 0.001
phi_0: 0.08726646259971615
theta_m: 0.6981317007977318
theta_C: 0.4844683398946152
theta_0: 0.1188254998167263
theta_a: 0.17516670239225762
psi_m: 0.05912699587302761
psi_N: 2
psi_a: -1.0137526647307236
psi_0: -0.028139466725688858
theta_Bm: 3.4958770587382423e-16
theta_B0: 1.047197551196597
theta_Ba: -1.5707963245979046
theta_Am: 0.0
theta_A0: 0.5282124023434029
theta_Aa: -3.141592653589793
v0: [0.35710760598556973, 0.0, -0.1975916316667603]
x_f: [0.042522774134757226, 0.0, 0.0]
name: monarch-cruise-0.5ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 0.5 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.5ms-fixed-abdomen, seed
  0, start 0; J = 0.0553576 re-simulated at rel 1e-10 on 1001 samples'
