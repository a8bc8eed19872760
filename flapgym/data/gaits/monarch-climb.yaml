# Table 1, forward climbing with abdomen undulation (J = 0.5870). Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: monarch-climb
notes: "Table 1, forward climbing with abdomen undulation (J = 0.5870)"
f: 8.6954
beta: 0.0492
phi_m: 1.0151
phi_K: 0.4013
phi_0: 0.0112
theta_m: 0.3154
theta_C: 1.4456
theta_0: -0.1078
theta_a: 0.2665
psi_m: 0.0043
psi_N: 2
psi_a: -0.9208
psi_0: -0.0064
theta_Bm: 0.2565
theta_B0: 0.709
theta_Ba: -1.4722
theta_Am: 0.1265
theta_A0: 0.6465
theta_Aa: -3.3923
v0: [1.1993, 0.0, -0.9058]
x_f: [0.1654, 0.0, -0.0626]
