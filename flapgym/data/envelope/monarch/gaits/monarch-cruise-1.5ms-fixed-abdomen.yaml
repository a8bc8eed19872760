# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.5ms-fixed-abdomen.yaml`.
f: 11.75840499999999
beta: -0.2973478184954097
phi_m: 0.5632384079552525
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.1679897784328627
theta_C: 0.001
theta_0: -0.1681961647441672
theta_a: 0.7995307345006508
psi_m: 0.04040941711973978
psi_N: 2
psi_a: 1.4503552515661315
psi_0: -0.04685704547897669
theta_Bm: 0.2617993877991494
theta_B0: 0.7329449469189129
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.7853981633974483
theta_Aa: -3.141592653589793
v0: [1.3641427877430963, 0.0, -0.28533151737810036]
x_f: [0.1275683224042718, 0.0, 0.0]
name: monarch-cruise-1.5ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 1.5 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.5ms-fixed-abdomen, seed
  0, start 0; J = 0.316407 re-simulated at rel 1e-10 on 1001 samples'
