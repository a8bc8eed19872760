# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 8.690995000000001
beta: -0.1393294011032154
phi_m: 1.0022003943321958
phi_K: 0.004397608389412604
phi_0: 0.08726646259971638
theta_m: 0.3397355175112054
theta_C: 0.0053580705848722335
theta_0: -0.0768172825277122
theta_a: 0.38110189261508753
psi_m: 0.006372623494812464
psi_N: 2
psi_a: 1.0507273854566135
psi_0: -0.080893839103904
theta_Bm: 0.26179927866415875
theta_B0: 0.8677477987096835
theta_Ba: -1.570796326794896
theta_Am: 0.141435396891458
theta_A0: 0.7853981633974219
theta_Aa: -3.665071052850045
v0: [1.193719982470856, 0.0, -0.8880129095629397]
x_f: [0.1654, 0.0, -0.0626]
name: monarch-climb-optimized
notes: 'flapgym optimize: monarch-climb, seed 0, start 5; J = 0.58291 re-simulated
  at rel 1e-10 on 1001 samples'
