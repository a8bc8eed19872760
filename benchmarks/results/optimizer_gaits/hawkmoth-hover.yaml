# hawkmoth gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect hawkmoth --gait best_gait.yaml`.
f: 30.244999999999997
beta: 0.48022379906085044
phi_m: 0.8228891304593816
phi_K: 0.0010000000000044832
phi_0: 0.08726646259971638
theta_m: 0.6981317007977318
theta_C: 1.7308992156737801
theta_0: 0.019415355747589125
theta_a: 0.07341975776389509
psi_m: 0.07141881745049129
psi_N: 2
psi_a: -1.364870193387357
psi_0: 0.015847645148225176
theta_Bm: 0.03520970515474075
theta_B0: 1.0471975511965976
theta_Ba: -1.3089969389957479
theta_Am: 0.047799012040713434
theta_A0: 0.5553198936705412
theta_Aa: -3.665191429188092
v0: [-0.11992844773813967, 0.0, 0.003050220538227865]
name: hawkmoth-hover-optimized
notes: 'flapgym optimize: hawkmoth-hover, seed 0, start 4; J = 0.127573 re-simulated
  at rel 1e-10 on 1001 samples'
