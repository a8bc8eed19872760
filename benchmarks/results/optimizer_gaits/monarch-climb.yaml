# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 8.690995000000001
beta: -0.13065316870953292
phi_m: 1.0020204000049189
phi_K: 0.0010000000000005371
phi_0: 0.08726646259971527
theta_m: 0.34048973852312164
theta_C: 0.0010000000000383342
theta_0: -0.07682175923430107
theta_a: 0.38172931686036615
psi_m: 0.006343371447129473
psi_N: 2
psi_a: 1.0407616749351405
psi_0: -0.080923091151587
theta_Bm: 0.2617993877991493
theta_B0: 0.8583794073872242
theta_Ba: -1.5707963267948961
theta_Am: 0.1404253208831537
theta_A0: 0.7853981633974483
theta_Aa: -3.665191429188092
v0: [1.19456019716338, 0.0, -0.8884270785138293]
x_f: [0.1654, 0.0, -0.0626]
name: monarch-climb-optimized
notes: 'flapgym optimize: monarch-climb, seed 0, start 2; J = 0.582917 re-simulated
  at rel 1e-10 on 1001 samples'
