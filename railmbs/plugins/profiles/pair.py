"""A wheel profile on a rail profile with the track/wheelset parameters that are not part of
either profile: rail inclination, gauge, flange-back spacing, nominal rolling radius.

Frames
------
Profile frames: see :class:`~railmbs.plugins.profiles.spline.SplineProfile` (right wheel/rail,
y towards the field side; rail z up; wheel z = radius increase).

Track frame (used here): x along the track, **y to the left**, z up, origin on the track centre
line in the plane through both rail tops. The right rail lies at negative y, the left rail is
the mirror image y -> -y of the right one. The wheelset frame of the centred wheelset is the
track frame lifted by the nominal rolling radius (axle at z = r0).

Placement of the rails: each rail profile is canted inwards by the inclination (gauge side
down), then shifted so that its highest point lies at z = 0 and its gauge point (``gauge_depth_m``
below that top, EN 13848-1) lies at y = -gauge/2 (right) or +gauge/2 (left).
Placement of the wheels: the flange back (``meta['flange_back_y_m']`` in the wheel frame,
-70 mm for EN 13715 profiles) lies at y = -flange_back/2 (right) or +flange_back/2 (left); a
wheel point (y_w, z_w) lies at height r0 - (r0 + z_w) = -z_w above the track plane when the axle
is at z = r0.

Each placement is an affine map ``p_track = A @ p_profile + b`` (A 2x2, b 2-vector) that the
contact geometry can apply in compiled code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from railmbs.core.errors import InputError, require_finite
from railmbs.rail.contracts import Profile

#: Measured head tilt [rad] below which a rail profile counts as drawn upright (1:200).
TILT_NOISE_RAD = 5.0e-3


class RailTiltWarning(UserWarning):
    """A rail profile drawn in the inclined position is inclined again by the pair."""


INCLINATION_1_40 = math.atan(1.0 / 40.0)  #: rail inclination 1:40 (e.g. DB, Manchester bench.)
INCLINATION_1_20 = math.atan(1.0 / 20.0)  #: rail inclination 1:20 (e.g. SNCF, RENFE)
GAUGE_STANDARD_M = 1.435  #: standard gauge, measured 14 mm below the rail top (EN 13848-1)
FLANGE_BACK_STANDARD_M = 1.360  #: flange-back spacing of standard-gauge wheelsets (EN 13715)
NOMINAL_RADIUS_M = 0.460  #: nominal rolling radius of the Manchester benchmark wheelset
GAUGE_DEPTH_M = 0.014  #: gauge measured 14 mm below the rail top (EN 13848-1)
SIDES = ("right", "left")


def _dense(profile: Profile) -> np.ndarray:
    """(n, 2) dense curve of a profile: spline over its range plus source points beyond."""
    from railmbs.plugins.profiles.dimensions import _curve

    y, z = _curve(profile)
    return np.column_stack([y, z])


@dataclass(frozen=True)
class WheelRailPair:
    """Wheel and rail profiles with the parameters of the wheelset and the track.

    Parameters
    ----------
    wheel : Profile
        Wheel profile (kind ``"wheel"``), right wheel frame.
    rail : Profile
        Rail profile (kind ``"rail"``), *upright*, right rail frame.
    inclination_rad : float
        Rail inclination towards the track centre [rad], 0 <= . <= 0.1 (1:40 = 0.024995).
    gauge_m : float
        Track gauge measured ``gauge_depth_m`` below the rail top [m].
    flange_back_m : float
        Distance between the flange backs of the wheelset [m].
    nominal_radius_m : float
        Rolling radius at the taping line (y = 0 in the wheel frame) [m].
    gauge_depth_m : float
        Depth of the gauge measuring point below the rail top [m] (EN 13848-1: 0.014).
    """

    wheel: Profile
    rail: Profile
    inclination_rad: float = INCLINATION_1_40
    gauge_m: float = GAUGE_STANDARD_M
    flange_back_m: float = FLANGE_BACK_STANDARD_M
    nominal_radius_m: float = NOMINAL_RADIUS_M
    gauge_depth_m: float = GAUGE_DEPTH_M
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        where = "wheel-rail pair"
        if getattr(self.wheel, "kind", None) != "wheel":
            raise InputError(
                f"{where}: field 'wheel' must be a wheel profile, got kind "
                f"{getattr(self.wheel, 'kind', None)!r}"
            )
        if getattr(self.rail, "kind", None) != "rail":
            raise InputError(
                f"{where}: field 'rail' must be a rail profile, got kind "
                f"{getattr(self.rail, 'kind', None)!r}"
            )
        for name in (
            "inclination_rad",
            "gauge_m",
            "flange_back_m",
            "nominal_radius_m",
            "gauge_depth_m",
        ):
            require_finite(where, name, getattr(self, name))
        if not 0.0 <= self.inclination_rad <= 0.1:
            raise InputError(
                f"{where}: field 'inclination_rad' must lie in [0, 0.1] (1:40 = "
                f"{INCLINATION_1_40:.6f}), got {self.inclination_rad!r}"
            )
        if not 0.5 <= self.gauge_m <= 2.0:
            raise InputError(
                f"{where}: field 'gauge_m' must lie in [0.5, 2.0] m, got {self.gauge_m!r}"
            )
        if not 0.3 < self.flange_back_m < self.gauge_m:
            raise InputError(
                f"{where}: field 'flange_back_m' must lie in (0.3, gauge_m = "
                f"{self.gauge_m}) m, got {self.flange_back_m!r}"
            )
        if not 0.1 <= self.nominal_radius_m <= 1.0:
            raise InputError(
                f"{where}: field 'nominal_radius_m' must lie in [0.1, 1.0] m, got "
                f"{self.nominal_radius_m!r}"
            )
        if not 0.0 < self.gauge_depth_m <= 0.03:
            raise InputError(
                f"{where}: field 'gauge_depth_m' must lie in (0, 0.03] m, got "
                f"{self.gauge_depth_m!r}"
            )
        clearance = self.flangeway_clearance_m()
        if clearance is not None and clearance < 0.0:
            raise InputError(
                f"{where}: field 'flange_back_m' = {self.flange_back_m!r} with flange thickness "
                f"{self._flange_thickness():.4f} m does not fit gauge {self.gauge_m!r} m "
                f"(clearance {clearance * 1e3:.2f} mm)"
            )
        self._check_rail_tilt()

    def _check_rail_tilt(self) -> None:
        """Warn when the rail profile is already drawn inclined and an inclination is applied."""
        if self.inclination_rad <= 0.0 or not hasattr(self.rail, "sample"):
            return
        import warnings

        from railmbs.plugins.profiles.tilt import head_tilt_rad

        try:
            tilt = head_tilt_rad(self.rail)
        except Exception:  # a profile without a recognisable head: nothing to compare
            return
        # a profile drawn inclined is tilted by 1:80 or more; below 1:200 the measured tilt is
        # the head's own asymmetry and round-off (not a cant applied twice)
        if tilt > max(0.5 * self.inclination_rad, TILT_NOISE_RAD):
            src = getattr(self.rail, "source", "") or getattr(self.rail, "name", "rail")
            warnings.warn(
                f"rail profile '{src}': its head axis is already tilted by {tilt:.4f} rad "
                f"(1:{1 / tilt:.0f}); with inclination_rad = {self.inclination_rad:.4f} the cant "
                "is applied twice (use inclination 0 for a profile drawn inclined)",
                RailTiltWarning,
                stacklevel=3,
            )

    # -- derived quantities -------------------------------------------------------------------

    def _flange_thickness(self) -> float | None:
        from railmbs.plugins.profiles.dimensions import flange_dimensions

        try:
            sd = flange_dimensions(self.wheel)["flange_thickness_m"]
        except InputError:
            return None
        return sd if np.isfinite(sd) else None

    def flangeway_clearance_m(self) -> float | None:
        """Gauge minus the wheelset's flange-flank distance (flange back + 2 Sd) [m]; the total
        lateral play of the centred wheelset before flange contact, approximately."""
        sd = self._flange_thickness()
        return None if sd is None else self.gauge_m - (self.flange_back_m + 2.0 * sd)

    def flange_back_y_wheel_m(self) -> float:
        """Flange-back position in the wheel frame [m] (default -0.070)."""
        return float(getattr(self.wheel, "meta", {}).get("flange_back_y_m", -0.070))

    # -- placement ----------------------------------------------------------------------------

    def rail_transform(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """Affine map (A, b) from the rail profile frame to the track frame for ``side``."""
        if side not in SIDES:
            raise InputError(
                f"wheel-rail pair: field 'side' must be 'right' or 'left', got {side!r}"
            )
        key = f"rail_{side}"
        if key not in self._cache:
            th = self.inclination_rad
            c, s = math.cos(th), math.sin(th)
            # cant inwards: the gauge side (y < 0 in the profile frame) goes down
            rot = np.array([[c, -s], [s, c]])
            pts = _dense(self.rail) @ rot.T
            k = int(np.argmax(pts[:, 1]))
            top = pts[k, 1]
            level = top - self.gauge_depth_m
            g = pts[: k + 1][::-1]
            below = np.nonzero(g[:, 1] < level)[0]
            if below.size == 0:
                raise InputError(
                    f"rail profile '{self.rail.name}': field 'points' does not "
                    f"reach {self.gauge_depth_m * 1e3:g} mm below the top on the "
                    f"gauge side; cannot place the gauge point"
                )
            j = int(below[0])
            f = (g[j - 1, 1] - level) / (g[j - 1, 1] - g[j, 1])
            y_g = g[j - 1, 0] + f * (g[j, 0] - g[j - 1, 0])
            # right rail: track y = -gauge/2 + (y_g - y'); left rail: mirror
            sign = 1.0 if side == "right" else -1.0
            mirror = np.array([[-sign, 0.0], [0.0, 1.0]])
            a = mirror @ rot
            b = np.array([sign * (y_g - 0.0) - sign * self.gauge_m / 2.0, -top])
            # check: the gauge point maps to (-+gauge/2, -depth)
            self._cache[key] = (a, b)
        a, b = self._cache[key]
        return a.copy(), b.copy()

    def wheel_transform(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """Affine map (A, b) from the wheel profile frame to the frame of the centred wheelset
        (track frame with the axle at z = r0): z = r0 - (r0 + z_w) = -z_w."""
        if side not in SIDES:
            raise InputError(
                f"wheel-rail pair: field 'side' must be 'right' or 'left', got {side!r}"
            )
        sign = 1.0 if side == "right" else -1.0
        fb = self.flange_back_y_wheel_m()
        a = np.array([[-sign, 0.0], [0.0, -1.0]])
        b = np.array([-sign * (self.flange_back_m / 2.0 - fb), 0.0])
        return a, b

    def taping_line_y_m(self, side: str) -> float:
        """Lateral track position of the taping line of the centred wheelset [m]."""
        a, b = self.wheel_transform(side)
        return float(b[0])

    def place(self, which: str, side: str) -> np.ndarray:
        """Dense (n, 2) polyline of the wheel or rail of ``side`` in the track frame [m]."""
        prof = self.wheel if which == "wheel" else self.rail
        a, b = self.wheel_transform(side) if which == "wheel" else self.rail_transform(side)
        return _dense(prof) @ a.T + b

    def summary(self) -> dict[str, Any]:
        """Parameters and derived values (JSON-ready, SI)."""
        clr = self.flangeway_clearance_m()
        return {
            "wheel": self.wheel.name,
            "rail": self.rail.name,
            "inclination_rad": self.inclination_rad,
            "gauge_m": self.gauge_m,
            "flange_back_m": self.flange_back_m,
            "nominal_radius_m": self.nominal_radius_m,
            "gauge_depth_m": self.gauge_depth_m,
            "flangeway_clearance_m": clr,
            "taping_line_distance_m": 2.0 * abs(self.taping_line_y_m("right")),
        }

    def plot(self, ax=None, path: str | None = None):
        """Draw both rails and the centred wheelset's wheels in the track frame [mm]."""
        import matplotlib

        if ax is None and path is not None:
            matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        fig = None
        if ax is None:
            fig, ax = plt.subplots(1, 2, figsize=(10, 4.5))
        axes = np.atleast_1d(ax)
        for axi, side in zip(axes, ("right", "left")):
            for which, col in (("rail", "C0"), ("wheel", "C3")):
                p = self.place(which, side) * 1e3
                axi.plot(p[:, 0], p[:, 1], color=col, lw=1.2, label=f"{which}")
            gy = -self.gauge_m / 2.0 if side == "right" else self.gauge_m / 2.0
            axi.plot([gy * 1e3], [-self.gauge_depth_m * 1e3], "k+", ms=10, label="gauge point")
            axi.set_aspect("equal", adjustable="datalim")
            axi.grid(True, lw=0.3)
            axi.set_title(f"{side} (track y to the left)")
            axi.set_xlabel("track y [mm]")
            axi.set_ylabel("z [mm]")
            axi.legend(fontsize=8)
        if path is not None:
            f = fig or axes[0].figure
            f.tight_layout()
            f.savefig(path, dpi=110)
            if fig is not None:
                plt.close(fig)
        return ax
