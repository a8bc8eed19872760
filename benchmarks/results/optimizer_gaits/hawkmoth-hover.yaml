# hawkmoth gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect hawkmoth --gait best_gait.yaml`.
f: 30.244999999999994
beta: 0.48022379062539233
phi_m: 0.8228891289739935
phi_K: 0.0010000000000009379
phi_0: 0.08726646259971638
theta_m: 0.6981317007977315
theta_C: 1.730899272173585
theta_0: 0.019415362138551773
theta_a: 0.07341976758849444
psi_m: 0.07141882180974353
psi_N: 2
psi_a: -1.3648701716784482
psi_0: 0.01584764078897294
theta_Bm: 0.03520970351354964
theta_B0: 1.0471975511965974
theta_Ba: -1.3089969389957474
theta_Am: 0.04779900992554788
theta_A0: 0.5553199077923825
theta_Aa: -3.665191429188092
v0: [-0.11992844609449346, 0.0, 0.0030502222695500954]
name: hawkmoth-hover-optimized
notes: 'flapgym optimize: hawkmoth-hover, seed 0, start 4; J = 0.127573 re-simulated
  at rel 1e-10 on 1001 samples'
