# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.125ms.yaml`.
f: 11.758405
beta: -0.3926990816987114
phi_m: 0.5446485681023011
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.3193734304230535
theta_C: 0.06356826821698837
theta_0: -0.1226578639945824
theta_a: 0.4330515354428326
psi_m: 0.01504004753213256
psi_N: 2
psi_a: 0.7403365588615207
psi_0: -0.07222641506658391
theta_Bm: 0.15746469004336486
theta_B0: 0.9212600344604458
theta_Ba: -1.5707963267948966
theta_Am: 0.08989697926602641
theta_A0: 0.6766272572864858
theta_Aa: -3.6651914291880785
v0: [1.0170951784204183, 0.0, -0.24871229605070558]
x_f: [0.09567624180320376, 0.0, 0.0]
name: monarch-cruise-1.125ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.125 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.125ms, seed 0, start
  0; J = 0.183391 re-simulated at rel 1e-10 on 1001 samples'
