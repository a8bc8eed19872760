# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-cruise-0.75ms-fixed-abdomen.yaml`.
f: 11.758404999999993
beta: -0.39269908169872364
phi_m: 0.5562021077413752
phi_K: 0.001
phi_0: 0.08726646259971638
theta_m: 0.5985482362072271
theta_C: 0.25267403350422313
theta_0: -0.017760959313825708
theta_a: 0.21888215584965764
psi_m: 0.04449995004121083
psi_N: 2
psi_a: -1.0379330170449834
psi_0: -0.042766512557505645
theta_Bm: 0.0
theta_B0: 1.020714371028063
theta_Ba: -1.5707963245979046
theta_Am: 0.0
theta_A0: 0.5512619239933609
theta_Aa: -3.141592653589793
v0: [0.658224495928176, 0.0, -0.22337314156649724]
x_f: [0.06378416120213587, 0.0, 0.0]
name: monarch-cruise-0.75ms-fixed-abdomen
notes: 'flapgym envelope: least-J periodic gait at U = 0.75 m/s, climb angle 0 deg
  (x(T) - x(0) = U_vec T); flapgym optimize: monarch-cruise-0.75ms-fixed-abdomen,
  seed 0, start 0; J = 0.0926403 re-simulated at rel 1e-10 on 1001 samples'
