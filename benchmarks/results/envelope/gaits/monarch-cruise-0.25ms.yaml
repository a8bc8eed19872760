# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.25ms.yaml`.
f: 11.75840377766983
beta: 0.10384508567126088
phi_m: 0.5966534313554362
phi_K: 0.0010062515444841829
phi_0: 0.08726510381213992
theta_m: 0.6283061542298308
theta_C: 1.120328140055398
theta_0: 0.11364318637174642
theta_a: -0.04090625272201831
psi_m: 0.014781526453082616
psi_N: 2
psi_a: 1.8859266798146903
psi_0: 0.07248469309358525
theta_Bm: 0.26179921318662197
theta_B0: 0.9526839031973504
theta_Ba: -1.3089969779509074
theta_Am: 0.2617986799412576
theta_A0: 0.7297662353097043
theta_Aa: -3.665189624221846
v0: [-0.006543471625272156, 0.0, -0.13707579582206128]
x_f: [0.021261389277579534, 0.0, 0.0]
name: monarch-cruise-0.25ms
notes: 'flapgym envelope: least-J periodic gait at U = 0.25 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.25ms, seed 0, start
  0; J = 0.035238 re-simulated at rel 1e-10 on 1001 samples'
