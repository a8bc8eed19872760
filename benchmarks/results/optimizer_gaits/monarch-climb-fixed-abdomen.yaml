# Found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s; load with `flapgym simulate --gait FILE`.
f: 8.691003614924666
beta: -0.10772032850730306
phi_m: 1.005099902029273
phi_K: 0.001
phi_0: 0.08726635780730807
theta_m: 0.33601843749984744
theta_C: 0.001
theta_0: -0.08775532638047623
theta_a: 0.39180692337086387
psi_m: 0.0045051853753878485
psi_N: 2
psi_a: 1.0665007051800872
psi_0: -0.08276126057880737
theta_Bm: 0.2617992829196782
theta_B0: 0.8434983974147505
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.7175960052902275
theta_Aa: -3.141592653589793
v0: [1.18433439938343, 0.0, -0.8867340320785142]
x_f: [0.1654, 0.0, -0.0626]
name: monarch-climb-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-climb-fixed-abdomen, seed 0, start 5; J = 0.583124
  re-simulated at rel 1e-10 on 1001 samples'
