# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0ms-fixed-abdomen.yaml`.
f: 11.758404999999996
beta: 0.6197956798495807
phi_m: 0.5982468983678911
phi_K: 0.001
phi_0: -0.710750040626856
theta_m: 0.6981317007977318
theta_C: 1.3232986616988318
theta_0: -0.029689475148579947
theta_a: 0.03562130281772924
psi_m: 0.05451420930284087
psi_N: 2
psi_a: -1.114441198858406
psi_0: -0.03275225329587559
theta_Bm: 0.10916201849965651
theta_B0: 1.0471975511965976
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.525169916201778
theta_Aa: -3.141592653589793
v0: [-0.275578152663924, 0.0, 0.04786002566399503]
name: monarch-cruise-0ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 0 m/s, climb angle 0 deg (x(T)
  - x(0) = U_vec T); flapgym optimize: monarch-cruise-0ms-fixed-abdomen, seed 0, start
  0; J = 0.0298415 re-simulated at rel 1e-10 on 1001 samples'
