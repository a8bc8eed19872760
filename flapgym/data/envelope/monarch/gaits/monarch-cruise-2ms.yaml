# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-2ms.yaml`.
f: 11.758404999999977
beta: -0.39269908169871776
phi_m: 0.6760503019310794
phi_K: 0.001260920424003513
phi_0: 0.08726646259971638
theta_m: 0.16339891936958642
theta_C: 0.0011423739112656679
theta_0: -0.12299012982620539
theta_a: 0.7422775596056699
psi_m: 0.042223507906248195
psi_N: 2
psi_a: 1.4550717177843504
psi_0: -0.04504295469246827
theta_Bm: 0.2617993877991493
theta_B0: 0.7003801793579615
theta_Ba: -1.5707963267948966
theta_Am: 0.08666322167500783
theta_A0: 0.7853981633974483
theta_Aa: -3.665191429188092
v0: [1.8687234509364956, 0.0, -0.3760540747398309]
x_f: [0.17009109653902924, 0.0, 0.0]
name: monarch-cruise-2ms
notes: 'flapgym envelope: least-J periodic gait at U = 2 m/s, climb angle 0 deg (x(T)
  - x(0) = U_vec T); flapgym optimize: monarch-cruise-2ms, seed 0, start 0; J = 0.561156
  re-simulated at rel 1e-10 on 1001 samples'
