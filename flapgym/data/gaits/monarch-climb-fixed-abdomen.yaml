# Table 1, forward climbing without abdomen undulation (J = 0.5899); theta_Aa has no effect with theta_Am = 0. Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: monarch-climb-fixed-abdomen
notes: "Table 1, forward climbing without abdomen undulation (J = 0.5899); theta_Aa has no effect with theta_Am = 0"
f: 8.7149
beta: 0.142
phi_m: 1.0184
phi_K: 0.5747
phi_0: -0.0002
theta_m: 0.3073
theta_C: 1.2895
theta_0: -0.1207
theta_a: 0.3782
psi_m: 0.013
psi_N: 2
psi_a: -1.5263
psi_0: -0.0008
theta_Bm: 0.239
theta_B0: 0.6061
theta_Ba: -1.4775
theta_Am: 0.0
theta_A0: 0.5993
theta_Aa: -3.141592653589793
v0: [1.1928, 0.0, -0.9322]
x_f: [0.1654, 0.0, -0.0626]
