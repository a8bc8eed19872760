# Table 1, hovering without abdomen undulation (J = 0.0313); theta_Aa has no effect with theta_Am = 0. Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: monarch-hover-fixed-abdomen
notes: "Table 1, hovering without abdomen undulation (J = 0.0313); theta_Aa has no effect with theta_Am = 0"
f: 11.6431
beta: 0.324
phi_m: 0.6217
phi_K: 0.3073
phi_0: 0.0566
theta_m: 0.6617
theta_C: 1.5745
theta_0: 0.1437
theta_a: 0.0621
psi_m: 0.0233
psi_N: 2
psi_a: 0.197
psi_0: 0.0
theta_Bm: 0.2371
theta_B0: 0.935
theta_Ba: -1.4701
theta_Am: 0.0
theta_A0: 0.6182
theta_Aa: -3.141592653589793
v0: [-0.3256, 0.0, -0.0359]
