# Found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s; load with `flapgym simulate --gait FILE`.
f: 11.758405
beta: 0.22214099919381136
phi_m: 0.5989673323697116
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.6981317007977318
theta_C: 1.1749111930935052
theta_0: 0.14997395119100698
theta_a: -0.10540985219571808
psi_m: 0.005712942452157699
psi_N: 2
psi_a: 2.7950653274972037
psi_0: 0.08155352014655877
theta_Bm: 0.2617993877991494
theta_B0: 1.0471965261863145
theta_Ba: -1.308996942916684
theta_Am: 0.2617993877991494
theta_A0: 0.6562629242614715
theta_Aa: -3.66519140447943
v0: [-0.28997384178601937, 0.0, -0.039013426452407254]
name: monarch-hover-optimized
notes: 'flapgym optimize: monarch-hover, seed 0, start 0; J = 0.0286516 re-simulated
  at rel 1e-10 on 1001 samples'
