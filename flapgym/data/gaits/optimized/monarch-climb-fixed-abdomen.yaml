# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 8.690995000000024
beta: -0.10791417689717797
phi_m: 1.0066981637266905
phi_K: 0.0010278701091503805
phi_0: 0.08726646259971638
theta_m: 0.3398501731931717
theta_C: 0.11967397319417179
theta_0: -0.08456619382661074
theta_a: 0.38410450939436447
psi_m: 5.068940610863937e-07
psi_N: 2
psi_a: -3.0978270758442394
psi_0: -0.08726595570465538
theta_Bm: 0.26179658751450663
theta_B0: 0.8420507594561364
theta_Ba: -1.5707963267948908
theta_Am: 0.0
theta_A0: 0.7193576636795918
theta_Aa: -3.141592653589793
v0: [1.1853687925619507, 0.0, -0.884681158824544]
x_f: [0.1654, 0.0, -0.0626]
name: monarch-climb-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-climb-fixed-abdomen, seed 0, start 2; J = 0.583118
  re-simulated at rel 1e-10 on 1001 samples'
