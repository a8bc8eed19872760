"""Flat float64 layouts that carry an insect and a set of kinematics into compiled code.

Compiled kernels take two 1-D arrays: ``ins`` (morphology, aerodynamic model, model
options, blade stations) and ``kin`` (kinematics). Keeping them flat makes a batch of
N gaits a plain (N, KIN_LEN) array. Index names below are the only place the layout
is written down; everything else uses these names.
"""

from __future__ import annotations

import numpy as np

# ---- ins --------------------------------------------------------------------------
I_RHO, I_G, I_M, I_MB, I_MR, I_ML, I_MA = range(7)
I_JB, I_JR, I_JL, I_JA = 7, 16, 25, 34  # 3x3 row-major each
I_NUR, I_NUL, I_NUA, I_MUR, I_MUL, I_MUA = 43, 46, 49, 52, 55, 58
I_AERO, I_CT, I_CD0, I_CDPI2 = 61, 62, 63, 64
I_BODYRATE = 65  # 0: paper eq 14 (Q_R W), 1: frame-consistent (Q_R^T W)
I_L = 66
I_NST = 67
I_LSCALE = 68  # wing length relative to the monarch's, for scaled tolerances
#: free thorax only (docs/model.md, Free thorax), bit flags: 1 the W row carries the wings' root
#: moments (``thorax_row="virtual-work"``; 0 the row as the paper's f_a prints it), 2 (test-facing)
#: an external thorax moment that holds the thorax on the gait's thorax law
I_FREE_FLAGS = 69
FREE_ROOT_MOMENTS, FREE_HELD = 1, 2
I_ST = 70  # stations: r_k (n), then c_k dr (n)

AERO_MONARCH, AERO_SINUSOIDAL = 0, 1

# ---- kin --------------------------------------------------------------------------
K_KIND, K_F, K_BETA = 0, 1, 2
KIND_PARAMETRIC, KIND_FOURIER = 0, 1
# parametric (paper eqs 4-8)
(K_PHI_M, K_PHI_K, K_PHI_0, K_THETA_M, K_THETA_C, K_THETA_0, K_THETA_A, K_PSI_M, K_PSI_N,
 K_PSI_A, K_PSI_0, K_THB_M, K_THB_0, K_THB_A, K_THA_M, K_THA_0, K_THA_A) = range(3, 20)
# Fourier: angle j (phi, theta, psi, theta_B, theta_A) at base 3 + 13 j:
# [frequency multiple, number of harmonics (<= 5), A0, AN_1..AN_5, BN_1..BN_5]
FOURIER_BASE, FOURIER_STRIDE, FOURIER_MAXH = 3, 13, 5
# left-right differences of a parametric gait (docs/model.md, Kinematics): the right wing flies
# value + d/2, the left value - d/2 of phi_m, phi_0, theta_0, psi_0; all zero in a symmetric gait
K_DPHI_M, K_DPHI_0, K_DTHETA_0, K_DPSI_0 = 68, 69, 70, 71
KIN_LEN = 72


def empty_kin() -> np.ndarray:
    return np.zeros(KIN_LEN)

# ---- sampled outputs (one row per sample time) ---------------------------------------
O_XDD = 0      # xddot (3), m/s^2, inertial
O_TAUR = 3     # tau_R (3), N m, body frame
O_TAUL = 6     # tau_L (3)
O_TAUA = 9     # tau_A (3)
O_E = 12       # total energy eq 20, J
O_PR, O_PL, O_PA = 13, 14, 15  # joint powers tau_i . Q_i W_i, W
O_FR = 16      # F_R (3), N, right-wing frame
O_FL = 19      # F_L (3), left-wing frame
O_MR = 22      # M_R (3), N m, about the root, wing frame
O_ML = 25      # M_L (3)
O_TAUB = 28    # body-holding torque (3), N m, body frame (not part of tau)
O_PAERO = 31   # power of the aerodynamic forces and moments, W
O_KE = 32      # kinetic energy, J
O_LEN = 33

# ---- passive abdomen (parametric kinematics only: slots unused by that kind) --------
K_SPRING_K, K_SPRING_C, K_SPRING_T0 = 64, 65, 66  # N m/rad, N m s/rad, N m
