# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1.75ms.yaml`.
f: 11.75840499999999
beta: -0.3926990816987227
phi_m: 0.6124852547496117
phi_K: 0.001783403955620507
phi_0: 0.08726646259971615
theta_m: 0.16172466904397614
theta_C: 0.0011102451756836843
theta_0: -0.13670948450421705
theta_a: 0.7799110684837012
psi_m: 0.043211765422534715
psi_N: 2
psi_a: 1.4548137982466374
psi_0: -0.044054697176181754
theta_Bm: 0.2617993877991492
theta_B0: 0.7501508399497386
theta_Ba: -1.5707963267948966
theta_Am: 0.1028021198358554
theta_A0: 0.7853981633974483
theta_Aa: -3.6651914291880914
v0: [1.6229518815147645, 0.0, -0.3276872724401566]
x_f: [0.14882970947165042, 0.0, 0.0]
name: monarch-cruise-1.75ms
notes: 'flapgym envelope: least-J periodic gait at U = 1.75 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-1.75ms, seed 0, start
  0; J = 0.429122 re-simulated at rel 1e-10 on 1001 samples'
