# Found by `flapgym optimize` (flapgym.baselines). Radians, Hz, m/s; load with `flapgym simulate --gait FILE`.
f: 11.758405
beta: 0.25110064360129813
phi_m: 0.6143968945587248
phi_K: 0.0020553762808868566
phi_0: 0.08726646259971615
theta_m: 0.6981317007977312
theta_C: 1.1606740507578184
theta_0: 0.1542475177202226
theta_a: -0.0856191809952751
psi_m: 0.0036771656702682953
psi_N: 2
psi_a: -3.141592653589793
psi_0: 0.08358929692844817
theta_Bm: 0.2617993877991494
theta_B0: 0.9918757765961455
theta_Ba: -1.3089969389957472
theta_Am: 0.0
theta_A0: 0.5677464819650979
theta_Aa: -3.141592653589793
v0: [-0.3161108147689239, 0.0, -0.0412632942952364]
name: monarch-hover-fixed-abdomen-optimized
notes: 'flapgym optimize: monarch-hover-fixed-abdomen, seed 0, start 0; J = 0.0299838
  re-simulated at rel 1e-10 on 1001 samples'
