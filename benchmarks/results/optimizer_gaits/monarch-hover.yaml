# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 11.758404999999998
beta: 0.22257946341318258
phi_m: 0.5990166587253926
phi_K: 0.004452675668905906
phi_0: 0.08726646259971571
theta_m: 0.6981317007977317
theta_C: 1.1696082545597029
theta_0: 0.14962757184766973
theta_a: -0.09962653224350304
psi_m: 0.006465304235702297
psi_N: 2
psi_a: 2.6679002332295196
psi_0: 0.08080115836301417
theta_Bm: 0.2617993877991493
theta_B0: 1.0471975511965976
theta_Ba: -1.3089969389957472
theta_Am: 0.26179938779914913
theta_A0: 0.6570885146222036
theta_Aa: -3.665191429188092
v0: [-0.2899297571138354, 0.0, -0.03899678039754535]
name: monarch-hover-optimized
notes: 'flapgym optimize: monarch-hover, seed 0, start 0; J = 0.0286507 re-simulated
  at rel 1e-10 on 1001 samples'
