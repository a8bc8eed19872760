# bumblebee: scaled from the monarch by the paper's recipe (section 4.6, Table 2; docs/model.md, Other insects).
name: bumblebee
kind: scaled
scaling: {M: 1.75e-4, M_w: 4.6e-7, R: 0.0132, mean_chord: 0.00402}   # kg, kg, m (wing length), m
length_unit: 0.01         # unit of the degree-6 chord fit
f_n: 116                   # Hz
aero: {kind: sinusoidal, C_T: 1.341, C_D0: 0, C_Dpi2: 2.93}
