# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-hover-free-fixed-abdomen-optimized --body free` (it starts on its orbit).
f: 11.758404992046277
beta: -0.05685724557072219
phi_m: 0.6265629578729004
phi_K: 0.0034023482445482652
phi_0: 0.08726646175030561
theta_m: 0.698131699222621
theta_C: 1.1089295488002364
theta_0: 0.15753977169110434
theta_a: 0.23683040362038943
psi_m: 0.05245294202577641
psi_N: 2
psi_a: -0.4983965323314461
psi_0: -0.03481352048474573
theta_Bm: 0.0
theta_B0: 0.2617993877991494
theta_Ba: -1.5707963267948966
theta_Am: 0.0
theta_A0: 0.3747731899779689
theta_Aa: -3.141592653589793
v0: [-0.28085649734235285, 0.0, 0.006663208990315361]
name: monarch-hover-free-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-hover-free-fixed-abdomen, seed 0, start 0; J = 0.0312458
  re-simulated at rel 1e-10 on 1001 samples; free thorax: the thorax law (theta_B*)
  is unused, the wingbeat starts on the orbit (R0, omega0, v0) and returns to it'
orbit:
  R0:
  - [0.25881940804557263, 0.0, 0.9659257290386976]
  - [0.0, 1.0, 0.0]
  - [-0.9659257290386976, 0.0, 0.25881940804557263]
  omega0: [0.0, 2.8659433882892387, 0.0]
  thorax_row: paper
  body_rate_frame: paper
  pitch_0: 1.3089965632494318
