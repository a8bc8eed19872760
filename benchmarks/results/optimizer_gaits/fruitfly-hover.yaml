# fruitfly gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect fruitfly --gait best_gait.yaml`.
f: 292.09999999999997
beta: 0.6283185307179586
phi_m: 1.226668529865722
phi_K: 0.001
phi_0: 0.08232840912902506
theta_m: 0.6981317007977318
theta_C: 2.9999999999999973
theta_0: 0.26750254294226694
theta_a: 0.08292820560120884
psi_m: 0.0200854521896556
psi_N: 2
psi_a: -0.6372605648454326
psi_0: 0.06718101040906087
theta_Bm: 0.0010711549956457435
theta_B0: 0.5445189086746535
theta_Ba: -1.3089969389957663
theta_Am: 0.0
theta_A0: -0.2617993877991494
theta_Aa: -3.507633339975966
v0: [-0.00854594459523197, 0.0, -0.0035852203783989646]
name: fruitfly-hover-optimized
notes: 'flapgym optimize: fruitfly-hover, seed 0, start 4; J = 4.2108e-08 re-simulated
  at rel 1e-10 on 1001 samples'
