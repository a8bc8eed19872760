# Table 3, bumblebee hover (J = 9.436e-4). Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: bumblebee-hover
notes: "Table 3, bumblebee hover (J = 9.436e-4)"
f: 126.7285
beta: 0.4137
phi_m: 1.2541
phi_K: 0.5209
phi_0: -0.0201
theta_m: 0.6731
theta_C: 2.7406
theta_0: 0.2314
theta_a: -0.3277
psi_m: 0.0273
psi_N: 2
psi_a: 0.5897
psi_0: 0.0
theta_Bm: 0.0381
theta_B0: 0.7324
theta_Ba: -1.4296
theta_Am: 0.0446
theta_A0: 0.6632
theta_Aa: -3.5243
v0: [-0.1169, 0.0, -0.071]
