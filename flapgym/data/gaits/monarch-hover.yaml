# Table 1, hovering with abdomen undulation (J = 0.0298). Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: monarch-hover
notes: "Table 1, hovering with abdomen undulation (J = 0.0298)"
f: 11.722
beta: 0.3057
phi_m: 0.6073
phi_K: 0.3077
phi_0: 0.078
theta_m: 0.6657
theta_C: 1.4382
theta_0: 0.1642
theta_a: -0.0896
psi_m: 0.0018
psi_N: 2
psi_a: -0.4165
psi_0: 0.0297
theta_Bm: 0.2582
theta_B0: 0.9212
theta_Ba: -1.3364
theta_Am: 0.1905
theta_A0: 0.6806
theta_Aa: -3.6186
v0: [-0.3069, 0.0, -0.0543]
