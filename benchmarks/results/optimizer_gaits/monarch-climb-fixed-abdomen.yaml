# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 8.690995000000001
beta: -0.10288363477388862
phi_m: 1.0056248865299324
phi_K: 0.0010000000000022307
phi_0: 0.08726646259971638
theta_m: 0.3393392539896998
theta_C: 0.06862963584930662
theta_0: -0.08480849581342015
theta_a: 0.38882540102681795
psi_m: 0.005544862868801487
psi_N: 2
psi_a: 1.017673878033678
psi_0: -0.08172159972991498
theta_Bm: 0.2617993877991494
theta_B0: 0.8361720337260468
theta_Ba: -1.5707963267948961
theta_Am: 0.0
theta_A0: 0.7250617776000696
theta_Aa: -3.141592653589793
v0: [1.186045647659031, 0.0, -0.8863708811979141]
x_f: [0.1654, 0.0, -0.0626]
name: monarch-climb-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-climb-fixed-abdomen, seed 0, start 1; J = 0.583118
  re-simulated at rel 1e-10 on 1001 samples'
