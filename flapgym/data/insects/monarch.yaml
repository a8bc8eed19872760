# Monarch butterfly (Danaus plexippus): measured morphology, paper supplementary data (docs/model.md, Monarch morphology).
name: monarch
kind: chord_table
length_unit: 0.01          # chord table in centimetres
# columns: span r, whole chord c, leading-edge offset c_LE, trailing-edge offset c_TE
chord_table:
  - [0,      0.172,  0.0329, -0.1391]
  - [0.4475, 0.6961, 0.2329, -0.4632]
  - [0.895,  1.326,  0.3974, -0.9286]
  - [1.3425, 1.9723, 0.5329, -1.4394]
  - [1.79,   2.6186, 0.6595, -1.9591]
  - [2.2375, 3.2319, 0.765,  -2.4669]
  - [2.685,  3.6628, 0.8822, -2.7806]
  - [3.1325, 3.5136, 0.9702, -2.5434]
  - [3.58,   3.149,  1.0346, -2.1144]
  - [4.0275, 2.6849, 1.0727, -1.6122]
  - [4.475,  1.8895, 1.0815, -0.808]
  - [4.9225, 1.5414, 1.0845, -0.4569]
  - [5.37,   1.2762, 1.0933, -0.1829]
  - [5.8175, 0.746,  0.9614,  0.2154]
  - [6.0997, 0.3319, 0.7621,  0.4302]
masses: {m_B: 1.485e-4, m_A: 1.092e-4, m_R: 2.510e-5}       # kg
dimensions: {h_B: 1.463e-2, w_B: 5.680e-3, h_A: 1.738e-2, w_A: 3.710e-3}   # m
f_n: 10.2247                # Hz, natural flapping frequency (frequency bounds 0.85 f_n .. 1.15 f_n)
aero: {kind: monarch}       # paper eqs 9-10
