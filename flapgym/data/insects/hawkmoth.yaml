# hawkmoth: scaled from the monarch by the paper's recipe (section 4.6, Table 2; docs/model.md, Other insects).
name: hawkmoth
kind: scaled
scaling: {M: 1.648e-3, M_w: 4.7e-5, R: 0.0519, mean_chord: 0.01826}   # kg, kg, m (wing length), m
length_unit: 0.01         # unit of the degree-6 chord fit
f_n: 26.3                   # Hz
aero: {kind: sinusoidal, C_T: 1.678, C_D0: 0.07, C_Dpi2: 3.06}
