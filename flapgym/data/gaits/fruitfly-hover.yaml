# Table 3, fruit fly hover (J = 1.018e-6). Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: fruitfly-hover
notes: "Table 3, fruit fly hover (J = 1.018e-6)"
f: 285.2398
beta: 0.4684
phi_m: 1.1613
phi_K: 0.3545
phi_0: -0.0049
theta_m: 0.6389
theta_C: 2.1721
theta_0: 0.1191
theta_a: -0.228
psi_m: 0.0239
psi_N: 2
psi_a: 2.3759
psi_0: -0.0005
theta_Bm: 0.1424
theta_B0: 0.9019
theta_Ba: -1.4481
theta_Am: 0.178
theta_A0: 0.5951
theta_Aa: -3.4294
v0: [-0.1589, 0.0, -0.0775]
