# fruitfly gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect fruitfly --gait best_gait.yaml`.
f: 292.0999999999998
beta: 0.6283185307179533
phi_m: 1.226697821369671
phi_K: 0.001
phi_0: 0.08229911762507602
theta_m: 0.6981317007977318
theta_C: 3.0
theta_0: 0.2674886265555474
theta_a: 0.08375588983014826
psi_m: 0.02006499490946348
psi_N: 2
psi_a: -0.635276714203235
psi_0: 0.06720146768925299
theta_Bm: 0.0010711410133625967
theta_B0: 0.5445387937187177
theta_Ba: -1.3089969389957472
theta_Am: 9.005484590375442e-18
theta_A0: -0.2617993877991494
theta_Aa: -3.295762481105543
v0: [-0.00854669084880215, 0.0, -0.0035847530892190267]
name: fruitfly-hover-optimized
notes: 'flapgym optimize: fruitfly-hover, seed 0, start 1; J = 4.21081e-08 re-simulated
  at rel 1e-10 on 1001 samples'
