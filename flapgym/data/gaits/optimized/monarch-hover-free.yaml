# monarch gait found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s.
# Fly it with `flapgym simulate --insect monarch --gait monarch-hover-free-optimized --body free` (it starts on its orbit).
f: 11.758404999999987
beta: 0.28552759188544996
phi_m: 0.620670633147782
phi_K: 0.0010000000000570926
phi_0: 0.08726646259971638
theta_m: 0.6981317007977191
theta_C: 1.1732040681429043
theta_0: 0.09148338815839296
theta_a: -0.05569161560739522
psi_m: 0.0011381463922430501
psi_N: 2
psi_a: -0.6902108331427117
psi_0: 0.08612831620647342
theta_Bm: 0.0
theta_B0: 0.2617993877991494
theta_Ba: -1.5707963267948966
theta_Am: 0.2617993877991007
theta_A0: 0.7853981633973985
theta_Aa: -3.6651914291880576
v0: [-0.24629944365301104, 0.0, -0.00110492413696206]
name: monarch-hover-free-optimized
notes: 'flapgym optimize: monarch-hover-free, seed 0, start 0; J = 0.0294804 re-simulated
  at rel 1e-10 on 1001 samples; free thorax: the thorax law (theta_B*) is unused,
  the wingbeat starts on the orbit (R0, omega0, v0) and returns to it'
orbit:
  R0:
  - [0.25881904510252096, 0.0, 0.9659258262890682]
  - [0.0, 1.0, 0.0]
  - [-0.9659258262890682, 0.0, 0.25881904510252096]
  omega0: [0.0, 7.010061680320202, 0.0]
  thorax_row: paper
  body_rate_frame: paper
  pitch_0: 1.308996938995747
