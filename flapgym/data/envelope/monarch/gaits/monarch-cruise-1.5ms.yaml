# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.5ms.yaml`.
f: 11.758405
beta: -0.35332129956157526
phi_m: 0.563037961019609
phi_K: 0.0031155852891735026
phi_0: 0.08726646259971638
theta_m: 0.1718163372448553
theta_C: 0.0037629882915522026
theta_0: -0.15365547243068467
theta_a: 0.7799290828974361
psi_m: 0.04060271931384623
psi_N: 2
psi_a: 1.4526706566840364
psi_0: -0.04666374328487024
theta_Bm: 0.2617993877991494
theta_B0: 0.7806038151902264
theta_Ba: -1.5707963267948966
theta_Am: 0.11587938117377415
theta_A0: 0.7853981633974483
theta_Aa: -3.665191429188092
v0: [1.3737778898312027, 0.0, -0.28827224285716313]
x_f: [0.12756832240427168, 0.0, 0.0]
name: monarch-cruise-1.5ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.5 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.5ms, seed 0, start 1;
  J = 0.316233 re-simulated at rel 1e-10 on 1001 samples'
