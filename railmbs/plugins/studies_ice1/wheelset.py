"""The ICE 1 BA 14-like wheelset: the beam-level rotor model ``"ice1-ba14"`` of the study
(registered through ``railmbs_rotor_models``; the solid FE counterpart ``"ice1-ba14-solid"``).

No complete public drawing of the BA 14 wheelset exists; the dimensions are documented
assumptions within the ranges of public data (see ``data/README.md``), then a few of them were
tuned within those ranges so that the free-free eigenfrequencies of the paper (§3.2, Fig. 4)
are met. Body frame: x along the axle, origin at the wheelset centre, z vertical.

Fixed by public data
    wheel diameter 920 mm (new; radius 0.46 m), four axle-mounted brake discs, steel
    (E = 210 GPa, nu = 0.3, rho = 7850 kg/m^3, EN 13261 axle steel EA4T), wheel centres at
    +-0.7475 m (back-to-back 1360 mm + 135 mm rim width, EN 13715/UIC 510-2), journal centres
    at +-1.0 m (2000 mm, UIC outside-journal axles, EN 13103), brake-disc outer diameter
    640 mm (ICE 1 trailer bogie MD 530).
Chosen within plausible ranges (range in brackets), then calibrated
    axle-body diameter [180-215 mm], wheel-seat diameter [200-235 mm; the hub press fit
    stiffens the seat, which a beam sees as a larger diameter], journal diameter
    [130-150 mm], bore 30 mm, brake-disc positions, disc mass 115 kg [100-140 kg] and
    inertia (ring 640/240 mm, 110 mm wide), wheel 360 kg [340-420 kg], rim node (rim plus the
    outer web) 246 kg, web as an annular plate (hub radius 125 mm, rim inner radius 390 mm,
    thickness 30 mm) with stiffness factors [0.5-2] for the curved, tapered real web.
Calibration: ``scipy.optimize.least_squares`` on the log frequency errors of
:data:`PAPER_FREQUENCIES_HZ` weighted by their tolerances; all seven within 0.8 %.
"""

from __future__ import annotations

from railmbs.plugins.bodies_flexible.beam.rotor_geometry import (
    Disc,
    Material,
    RotorGeometry,
    Segment,
    Support,
    Web,
)
from railmbs.plugins.bodies_flexible.beam.web import (
    annular_plate_axial_stiffness,
    annular_plate_radial_stiffness,
    annular_plate_tilt_stiffness,
    annular_plate_torsional_stiffness,
)

#: Paper §3.2 free-free eigenfrequencies [Hz] (label -> (frequency, tolerance)).
PAPER_FREQUENCIES_HZ = {
    "1st anti-metric torsion": (82.5, 0.03),
    "1st symmetric bending": (84.6, 0.03),
    "1st anti-metric bending": (131.8, 0.03),
    "2nd symmetric bending": (188.5, 0.03),
    "1st symmetric umbrella": (235.0, 0.08),
    "1st symmetric torsion": (261.0, 0.08),
    "1st anti-metric umbrella": (296.1, 0.08),
}

# The paper's 7 selected modes (§3.2), the preprocessor's selection "paper"

STEEL = Material(2.1e11, 0.3, 7850.0)  # EN 13261 EA4T axle / ER7 wheel steel, nominal values

#: Calibrated parameters (see module docstring; tuned with scipy.optimize.least_squares).
ICE1_PARAMETERS = {
    "body_diameter_m": 0.1826,
    "seat_diameter_m": 0.235,
    "journal_diameter_m": 0.140,
    "bore_diameter_m": 0.030,
    "disc_inner_x_m": 0.1975,
    "disc_outer_x_m": 0.5126,
    "disc_mass_kg": 115.0,
    "disc_polar_kg_m2": 6.716,
    "disc_diametral_kg_m2": 3.474,
    "wheel_mass_kg": 360.0,
    "wheel_polar_kg_m2": 41.47,
    "wheel_diametral_kg_m2": 21.28,
    "rim_mass_kg": 246.1,
    "rim_polar_kg_m2": 36.91,
    "rim_diametral_kg_m2": 18.83,
    "web_thickness_m": 0.030,
    "web_axial_factor": 1.051,
    "web_tilt_factor": 0.842,
}

# Primary suspension per axle box (Manchester benchmark vehicle 1, Iwnicki 1998, as listed in
# data/README.md; their y = axle axis -> our x): kx = 3.884, ky = 31.391, kz = 1.22 MN/m.
AXLEBOX_STIFFNESS_N_M = (3.884e6, 31.391e6, 1.22e6)

WHEEL_X_M = 0.7475
JOURNAL_X_M = 1.0
HUB_RADIUS_M = 0.125
RIM_INNER_RADIUS_M = 0.390


def ice1_ba14_geometry(**overrides: float) -> RotorGeometry:
    """Geometry of the ICE 1 BA 14-like wheelset (parameters: :data:`ICE1_PARAMETERS`)."""
    p = dict(ICE1_PARAMETERS)
    unknown = set(overrides) - set(p)
    if unknown:
        from railmbs.core.errors import InputError

        raise InputError(f"ice1-ba14: unknown parameter(s) {sorted(unknown)}")
    p.update(overrides)
    bore = p["bore_diameter_m"]
    xw = WHEEL_X_M
    seat_half = 0.0775  # wheel seat length 155 mm
    right = [
        (0.0, xw - seat_half, p["body_diameter_m"]),
        (xw - seat_half, xw + seat_half, p["seat_diameter_m"]),
        (xw + seat_half, 0.92, 0.165),  # dust-guard seat
        (0.92, 1.09, p["journal_diameter_m"]),
    ]
    segs = []
    for a, b, d in reversed(right):
        segs.append(Segment(-b, -a, d, bore))
    for a, b, d in right:
        segs.append(Segment(a, b, d, bore))
    e, nu = STEEL.e_pa, STEEL.poisson
    g = e / (2 * (1 + nu))
    t = p["web_thickness_m"]
    b, a = HUB_RADIUS_M, RIM_INNER_RADIUS_M
    web = Web(
        p["rim_mass_kg"],
        p["rim_polar_kg_m2"],
        p["rim_diametral_kg_m2"],
        p["web_axial_factor"] * annular_plate_axial_stiffness(b, a, t, e, nu),
        p["web_tilt_factor"] * annular_plate_tilt_stiffness(b, a, t, e, nu),
        annular_plate_torsional_stiffness(b, a, t, g),
        annular_plate_radial_stiffness(b, a, t, g),
    )
    discs = []
    for side, sgn in (("left", -1.0), ("right", 1.0)):
        discs.append(
            Disc(
                f"wheel_{side}",
                sgn * xw,
                p["wheel_mass_kg"],
                p["wheel_polar_kg_m2"],
                p["wheel_diametral_kg_m2"],
                web,
            )
        )
    for side, sgn in (("left", -1.0), ("right", 1.0)):
        for pos in ("outer", "inner"):
            x = p[f"disc_{pos}_x_m"]
            discs.append(
                Disc(
                    f"brake_{pos}_{side}",
                    sgn * x,
                    p["disc_mass_kg"],
                    p["disc_polar_kg_m2"],
                    p["disc_diametral_kg_m2"],
                )
            )
    kx, ky, kz = AXLEBOX_STIFFNESS_N_M
    sups = [
        Support("journal_left", -JOURNAL_X_M, kx, ky, kz),
        Support("journal_right", JOURNAL_X_M, kx, ky, kz),
    ]
    return RotorGeometry(STEEL, segs, discs, sups, "ice1-ba14", 0.46, "ice1-ba14")


#: Built-in named models: name -> geometry factory.
BUILTIN_MODELS = {"ice1-ba14": ice1_ba14_geometry}
