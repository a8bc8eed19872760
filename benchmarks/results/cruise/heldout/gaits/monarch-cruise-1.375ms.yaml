# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.375ms.yaml`.
f: 11.758405
beta: -0.3154186281230887
phi_m: 0.5454479284481232
phi_K: 0.0010000000000003834
phi_0: 0.08726646259971615
theta_m: 0.18312091580760553
theta_C: 0.012392269571362635
theta_0: -0.1618288043607365
theta_a: 0.7698201800508211
psi_m: 0.03915151292298087
psi_N: 2
psi_a: 1.4000471490439406
psi_0: -0.0481149496757356
theta_Bm: 0.2617993877991486
theta_B0: 0.7861922928072318
theta_Ba: -1.5707963267948966
theta_Am: 0.12066469017006545
theta_A0: 0.7853981633974483
theta_Aa: -3.665191429188092
v0: [1.2472182527632614, 0.0, -0.2738748733006522]
x_f: [0.11693762887058237, 0.0, 0.0]
name: monarch-cruise-1.375ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.375 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.375ms, seed 0, start
  0; J = 0.267109 re-simulated at rel 1e-10 on 1001 samples'
