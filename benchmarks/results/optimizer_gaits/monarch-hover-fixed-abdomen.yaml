# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait best_gait.yaml`.
f: 11.758405
beta: 0.6200718768156048
phi_m: 0.5982767549188794
phi_K: 0.0010000000000270747
phi_0: -0.7107201840758677
theta_m: 0.6981317007977276
theta_C: 1.3220144031341325
theta_0: -0.02973779542088789
theta_a: 0.034879813752952016
psi_m: 0.05469836455236866
psi_N: 2
psi_a: -1.1150085389352844
psi_0: -0.03256809804634781
theta_Bm: 0.10875585795970348
theta_B0: 1.0471975511965976
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.5245634843185683
theta_Aa: -3.141592653589793
v0: [-0.275499816974194, 0.0, 0.047948841733997744]
name: monarch-hover-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-hover-fixed-abdomen, seed 0, start 2; J = 0.0298417
  re-simulated at rel 1e-10 on 1001 samples'
