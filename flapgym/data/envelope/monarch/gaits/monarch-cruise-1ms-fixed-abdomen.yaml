# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-1ms-fixed-abdomen.yaml`.
f: 11.758404997384622
beta: -0.39269908169871576
phi_m: 0.5493626740604661
phi_K: 0.001608984018799216
phi_0: 0.08726646259971638
theta_m: 0.41372766835889774
theta_C: 0.1834746324277214
theta_0: -0.0994078058099056
theta_a: 0.32547207820278157
psi_m: 0.01581074394392787
psi_N: 2
psi_a: -0.4066709710531877
psi_0: -0.0714557186547886
theta_Bm: 0.09036373633255897
theta_B0: 0.9512004435510213
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.6065011582580133
theta_Aa: -3.141592653589793
v0: [0.9007964018878685, 0.0, -0.2395826345054469]
x_f: [0.0850455482884308, 0.0, 0.0]
name: monarch-cruise-1ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 1 m/s, climb angle 0 deg (x(T)
  - x(0) = U_vec T); flapgym optimize: monarch-cruise-1ms-fixed-abdomen, seed 0, start
  0; J = 0.148579 re-simulated at rel 1e-10 on 1001 samples'
