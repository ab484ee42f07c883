"""Layout of the contact-patch record: the one structure contact writes and wear reads.

A record is a row of a ``float64`` array; the integer constants below index its fields. All
quantities are SI. Kernels (``@njit``) read and write records by these indices, so the layout is
the contract between contact models, observers and wear laws.
"""

from __future__ import annotations

import numpy as np

NORMAL_FORCE_N = 0  #: normal force N [N] (>= 0; 0 for a lifted wheel)
FX_N = 1  #: longitudinal tangential force on the wheel in the contact frame [N]
FY_N = 2  #: lateral tangential force on the wheel in the contact frame [N]
MZ_NM = 3  #: spin (twisting) moment [N m]
XI = 4  #: longitudinal creepage [-]
ETA = 5  #: lateral creepage [-]
PHI_PER_M = 6  #: spin creepage [1/m]
SLIP_VELOCITY_M_S = 7  #: rigid slip velocity magnitude V0*sqrt(xi^2+eta^2) [m/s]
FRICTIONAL_POWER_W = 8  #: frictional power P_R [W] (definition chosen by the contact/wear model)
AREA_M2 = 9  #: contact area pi*a*b [m^2]
A_M = 10  #: semi-axis along rolling direction [m]
B_M = 11  #: semi-axis across rolling direction [m]
PMAX_PA = 12  #: maximum Hertz pressure [Pa]
SPEED_M_S = 13  #: rolling speed V0 [m/s]
WHEEL_ANGLE_RAD = 14  #: angular position of the patch on the wheel, phi in [0, 2 pi) [rad]
Y_WHEEL_M = 15  #: lateral position of the patch in the wheel-profile frame [m]
CONTACT_ANGLE_RAD = 16  #: contact angle [rad]
MU = 17  #: coefficient of friction [-]
FRICTIONAL_POWER_LOCAL_W = 18  #: FASTSIM-local sum of traction x slip velocity (spin incl.) [W]
SLIP_AREA_SHARE = 19  #: share of the patch area in slip [-]
ACTIVE = 20  #: 1.0 when the patch carries load, else 0.0

N_FIELDS = 21

FIELD_NAMES = [
    "normal_force_n",
    "fx_n",
    "fy_n",
    "mz_n_m",
    "xi",
    "eta",
    "phi_per_m",
    "slip_velocity_m_s",
    "frictional_power_w",
    "area_m2",
    "a_m",
    "b_m",
    "pmax_pa",
    "speed_m_s",
    "wheel_angle_rad",
    "y_wheel_m",
    "contact_angle_rad",
    "mu",
    "frictional_power_local_w",
    "slip_area_share",
    "active",
]
assert len(FIELD_NAMES) == N_FIELDS


def empty(n: int = 1) -> np.ndarray:
    """``n`` zeroed records, shape ``(n, N_FIELDS)``."""
    return np.zeros((n, N_FIELDS))


def make(**fields: float) -> np.ndarray:
    """One record from keyword fields named as in :data:`FIELD_NAMES`."""
    rec = np.zeros(N_FIELDS)
    for key, value in fields.items():
        try:
            rec[FIELD_NAMES.index(key)] = value
        except ValueError:
            raise KeyError(f"unknown contact-patch field '{key}'; valid: {FIELD_NAMES}") from None
    return rec
