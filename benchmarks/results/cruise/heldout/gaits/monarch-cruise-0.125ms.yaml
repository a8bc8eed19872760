# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.125ms.yaml`.
f: 11.758404986066534
beta: 0.15936979017642472
phi_m: 0.5977149907857437
phi_K: 0.006926064955118832
phi_0: 0.08726646259971638
theta_m: 0.6825628712035656
theta_C: 1.1030695971298141
theta_0: 0.1317295418052311
theta_a: -0.07214685755238581
psi_m: 0.00469467327952483
psi_N: 2
psi_a: 2.275281132401118
psi_0: 0.08257178931919164
theta_Bm: 0.26179938779849643
theta_B0: 1.0097819603712004
theta_Ba: -1.3089969463281315
theta_Am: 0.261799387798863
theta_A0: 0.6970823175430672
theta_Aa: -3.6651914265438754
v0: [-0.1492416186746907, 0.0, -0.08644602900025898]
x_f: [0.010630693546286457, 0.0, 0.0]
name: monarch-cruise-0.125ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.125 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.125ms, seed 0, start
  0; J = 0.0299607 re-simulated at rel 1e-10 on 1001 samples'
