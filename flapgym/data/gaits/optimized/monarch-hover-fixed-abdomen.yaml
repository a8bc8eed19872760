# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 11.758405
beta: 0.619795687813236
phi_m: 0.5982468928037327
phi_K: 0.0010000000000225423
phi_0: -0.7107500461910145
theta_m: 0.6981317007977274
theta_C: 1.3232985320991955
theta_0: -0.029689481499004577
theta_a: 0.03562128545941312
psi_m: 0.054514207821715566
psi_N: 2
psi_a: -1.1144411414237205
psi_0: -0.0327522547770009
theta_Bm: 0.1091620618019835
theta_B0: 1.0471975511965976
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.5251699611332108
theta_Aa: -3.141592653589793
v0: [-0.2755781597410017, 0.0, 0.047860019479301956]
name: monarch-hover-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-hover-fixed-abdomen, seed 0, start 2; J = 0.0298415
  re-simulated at rel 1e-10 on 1001 samples'
