# Table 3, hawkmoth hover (J = 0.1282). Radians, Hz, m/s (paper: K. C., Sridhar, Kang and Lee, "Effects of Abdomen Undulation in Energy Consumption and Stability for Monarch Butterfly").
name: hawkmoth-hover
notes: "Table 3, hawkmoth hover (J = 0.1282)"
f: 30.2343
beta: 0.497
phi_m: 0.8268
phi_K: 0.2029
phi_0: -0.066
theta_m: 0.6977
theta_C: 1.7008
theta_0: 0.0141
theta_a: 0.0851
psi_m: 0.0742
psi_N: 2
psi_a: -1.3047
psi_0: 0.0
theta_Bm: 0.0289
theta_B0: 1.044
theta_Ba: -1.39
theta_Am: 0.0384
theta_A0: 0.5495
theta_Aa: -3.6148
v0: [-0.1198, 0.0, 0.0061]
