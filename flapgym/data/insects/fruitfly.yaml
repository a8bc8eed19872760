# fruitfly: scaled from the monarch by the paper's recipe (section 4.6, Table 2; docs/model.md, Other insects).
name: fruitfly
kind: scaled
scaling: {M: 7.2e-7, M_w: 8.6e-10, R: 0.00202, mean_chord: 0.00067}   # kg, kg, m (wing length), m
length_unit: 0.001         # unit of the degree-6 chord fit
f_n: 254                   # Hz
aero: {kind: sinusoidal, C_T: 1.833, C_D0: 0.21, C_Dpi2: 3.35}
