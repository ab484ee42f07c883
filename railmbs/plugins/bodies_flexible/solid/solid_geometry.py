"""Parametric axisymmetric half cross-section of a wheelset for the solid FE model (§3.1).

The paper builds the BA 14 wheelset as a 3D solid by rotating a 2D mesh of the cross-section
described by geometric parameters (54 in Meinders' model). Here the section is a union of
axis-aligned rectangles in the ``(x, r)`` half plane (``x`` along the axle, ``r`` >= 0 the
radius), mirror-symmetric about ``x = 0``:

* axle: journals, dust-guard seats, wheel seats, body, optional central bore;
* wheels: hub (on the wheel seat), plane web, rim with tread and flange (flange on the
  track-inner side);
* brake discs (axle-mounted, two per side): hub on the axle body, web (neck), friction ring,
  either solid or two friction rings with the cooling gap between them; the radial cooling
  fins in the gap are smeared into an isotropic layer with the fin volume fraction as
  stiffness and density factor (a documented approximation of the ventilated disc).

Stepped shapes only (no fillets, no tapered or curved web, cylindrical tread): the
simplification is documented in ``docs/solid_fe.md`` and compensated by the calibration of
``solid_wheelset.py``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

from railmbs.core.errors import InputError


@dataclass(frozen=True)
class Region:
    """One rectangle of the half cross-section (metres) with its material factor.

    ``stiffness_factor`` and ``density_factor`` scale the steel values (smeared fins).
    ``part`` groups regions for classification (``axle``, ``wheel_hub``, ``wheel_web``,
    ``wheel_rim``, ``disc``).
    """

    name: str
    part: str
    x0_m: float
    x1_m: float
    r0_m: float
    r1_m: float
    stiffness_factor: float = 1.0
    density_factor: float = 1.0

    def contains(self, x: float, r: float) -> bool:
        return self.x0_m < x < self.x1_m and self.r0_m < r < self.r1_m


@dataclass(frozen=True)
class WheelsetSection:
    """Named parameters of the wheelset half cross-section [m]; x = 0 is the wheelset centre.

    Axle: ``axle_end_x_m`` (half length), ``journal_diameter_m`` from ``journal_inner_x_m``
    to the end, ``dust_guard_diameter_m`` between the wheel seat and the journal,
    ``seat_diameter_m`` over ``seat_length_m`` centred at the wheel hub, ``body_diameter_m``
    in between, ``bore_diameter_m`` (0: solid axle; revolved elements then collapse on the
    axis). ``journal_x_m``: axle-box (marker) position.

    Wheel (rim centre at ``wheel_x_m``): hub from the seat to ``hub_diameter_m`` over the seat
    length, its centre ``hub_offset_m`` outboard of the rim centre; plane web of
    ``web_thickness_m``, centre ``web_offset_m`` outboard of the rim centre, from the hub to
    ``rim_inner_diameter_m`` (a tapered web in two steps: ``web_inner_thickness_m`` > 0 from
    the hub to ``web_step_diameter_m``); rim to ``wheel_diameter_m`` (tread), ``rim_width_m`` wide;
    flange ``flange_height_m`` x ``flange_width_m`` on the track-inner side of the rim.

    Brake discs (centres ``disc_inner_x_m``, ``disc_outer_x_m``): hub on the axle (on a disc
    seat of ``disc_seat_diameter_m`` over the hub width; 0: on the body) to
    ``disc_hub_diameter_m`` over ``disc_hub_width_m``; web (neck) of
    ``disc_web_thickness_m`` up to ``disc_ring_inner_diameter_m``; friction ring to
    ``disc_diameter_m``, ``disc_width_m`` wide. ``disc_gap_m`` > 0 splits the ring into two
    friction rings with a cooling gap filled by fins of volume fraction
    ``disc_fin_fraction`` (smeared, see module docstring).

    Press fit of the wheel hub: a layer of ``press_fit_thickness_m`` (0: bonded) at the bore
    of the hub with the steel stiffness scaled by ``press_fit_stiffness_factor``, the
    contact compliance of the interference fit (the beam model's sources use an effective
    seat diameter for the same joint).
    """

    axle_end_x_m: float = 1.09
    journal_x_m: float = 1.0
    journal_inner_x_m: float = 0.92
    journal_diameter_m: float = 0.1408
    dust_guard_diameter_m: float = 0.190
    seat_diameter_m: float = 0.210
    seat_length_m: float = 0.1981
    body_diameter_m: float = 0.1725
    bore_diameter_m: float = 0.030
    wheel_x_m: float = 0.7475
    hub_offset_m: float = 0.0589
    hub_diameter_m: float = 0.3179
    web_offset_m: float = 0.0386
    web_thickness_m: float = 0.0268
    web_inner_thickness_m: float = 0.0279
    web_step_diameter_m: float = 0.5456
    rim_inner_diameter_m: float = 0.8214
    wheel_diameter_m: float = 0.920
    rim_width_m: float = 0.135
    flange_height_m: float = 0.028
    flange_width_m: float = 0.030
    disc_inner_x_m: float = 0.2184
    disc_outer_x_m: float = 0.5137
    disc_seat_diameter_m: float = 0.0
    disc_hub_diameter_m: float = 0.32
    disc_hub_width_m: float = 0.144
    disc_web_thickness_m: float = 0.0125
    disc_ring_inner_diameter_m: float = 0.4431
    disc_diameter_m: float = 0.640
    disc_width_m: float = 0.110
    disc_gap_m: float = 0.0767
    disc_fin_fraction: float = 0.25
    press_fit_thickness_m: float = 0.0
    press_fit_stiffness_factor: float = 1.0

    def replace(self, **kw: float) -> WheelsetSection:
        """Copy with some parameters changed (unknown names raise InputError)."""
        names = {f.name for f in fields(self)}
        bad = sorted(set(kw) - names)
        if bad:
            raise InputError(f"wheelset section: unknown parameter(s) {bad}")
        d = asdict(self)
        d.update({k: float(v) for k, v in kw.items()})
        return WheelsetSection(**d)

    # ------------------------------------------------------------------ checks
    def validate(self) -> None:
        """Raise InputError naming the first degenerate or inconsistent parameter."""
        p = asdict(self)
        for k, v in p.items():
            if not math.isfinite(v):
                raise InputError(f"wheelset section: {k} must be finite, got {v!r}")
            if k in ("hub_offset_m", "web_offset_m"):
                continue
            zero_ok = (
                "bore_diameter_m",
                "flange_height_m",
                "disc_gap_m",
                "disc_seat_diameter_m",
                "press_fit_thickness_m",
                "web_inner_thickness_m",
                "web_step_diameter_m",
            )
            if k in zero_ok and v == 0.0:
                continue
            if v <= 0.0:
                raise InputError(f"wheelset section: {k} must be > 0, got {v!r}")

        def need(cond: bool, name: str, what: str) -> None:
            if not cond:
                raise InputError(f"wheelset section: {name} = {p[name]!r} {what}")

        need(
            self.bore_diameter_m < self.journal_diameter_m,
            "bore_diameter_m",
            "must be below journal_diameter_m",
        )
        need(
            self.bore_diameter_m < self.body_diameter_m,
            "bore_diameter_m",
            "must be below body_diameter_m",
        )
        need(
            self.journal_diameter_m <= self.dust_guard_diameter_m,
            "journal_diameter_m",
            "must not exceed dust_guard_diameter_m",
        )
        need(
            self.dust_guard_diameter_m <= self.seat_diameter_m,
            "dust_guard_diameter_m",
            "must not exceed seat_diameter_m",
        )
        need(
            self.hub_diameter_m > self.seat_diameter_m,
            "hub_diameter_m",
            "must exceed seat_diameter_m",
        )
        need(
            0.0 < self.press_fit_stiffness_factor <= 1.0,
            "press_fit_stiffness_factor",
            "must be in (0, 1]",
        )
        need(
            self.seat_diameter_m + 2 * self.press_fit_thickness_m < self.hub_diameter_m,
            "press_fit_thickness_m",
            "leaves no hub above the press-fit layer",
        )
        need(
            self.rim_inner_diameter_m > self.hub_diameter_m,
            "rim_inner_diameter_m",
            "must exceed hub_diameter_m",
        )
        need(
            self.wheel_diameter_m > self.rim_inner_diameter_m,
            "wheel_diameter_m",
            "must exceed rim_inner_diameter_m",
        )
        need(
            self.web_thickness_m < self.rim_width_m,
            "web_thickness_m",
            f"must be below rim_width_m ({self.rim_width_m!r}): web thicker than the rim",
        )
        need(
            self.web_thickness_m < self.seat_length_m,
            "web_thickness_m",
            f"must be below seat_length_m ({self.seat_length_m!r}): web thicker than the hub",
        )
        if self.web_inner_thickness_m > 0:
            need(
                self.hub_diameter_m < self.web_step_diameter_m < self.rim_inner_diameter_m,
                "web_step_diameter_m",
                "must lie between hub_diameter_m and rim_inner_diameter_m",
            )
            need(
                self.web_inner_thickness_m < self.seat_length_m,
                "web_inner_thickness_m",
                "must be below seat_length_m",
            )
            need(
                self.web_inner_thickness_m < self.rim_width_m,
                "web_inner_thickness_m",
                "must be below rim_width_m",
            )
        need(self.flange_width_m < self.rim_width_m, "flange_width_m", "must be below rim_width_m")
        xw, xh = self.wheel_x_m, self.wheel_x_m + self.hub_offset_m
        xweb = self.wheel_x_m + self.web_offset_m
        need(
            abs(self.web_offset_m) + self.web_thickness_m / 2 <= self.rim_width_m / 2 + 1e-12,
            "web_offset_m",
            "puts the web outside the rim",
        )
        t_hub = max(self.web_thickness_m, self.web_inner_thickness_m)
        need(
            abs(xweb - xh) + t_hub / 2 <= self.seat_length_m / 2 + 1e-12,
            "hub_offset_m",
            "puts the web outside the hub",
        )
        seat0, seat1 = xh - self.seat_length_m / 2, xh + self.seat_length_m / 2
        need(
            seat1 < self.journal_inner_x_m,
            "journal_inner_x_m",
            f"must lie outboard of the wheel seat end x = {seat1:.4g} m",
        )
        need(
            self.journal_inner_x_m < self.journal_x_m < self.axle_end_x_m,
            "journal_x_m",
            "must lie between journal_inner_x_m and axle_end_x_m",
        )
        need(
            xw + self.rim_width_m / 2 < self.axle_end_x_m,
            "wheel_x_m",
            "puts the rim beyond the axle end",
        )
        if self.disc_seat_diameter_m > 0:
            need(
                self.disc_seat_diameter_m >= self.body_diameter_m,
                "disc_seat_diameter_m",
                "must not be below body_diameter_m",
            )
        need(
            self.disc_hub_diameter_m > max(self.body_diameter_m, self.disc_seat_diameter_m),
            "disc_hub_diameter_m",
            "must exceed body_diameter_m and disc_seat_diameter_m",
        )
        need(
            self.disc_ring_inner_diameter_m > self.disc_hub_diameter_m,
            "disc_ring_inner_diameter_m",
            "must exceed disc_hub_diameter_m",
        )
        need(
            self.disc_diameter_m > self.disc_ring_inner_diameter_m,
            "disc_diameter_m",
            "must exceed disc_ring_inner_diameter_m",
        )
        need(
            self.disc_web_thickness_m < min(self.disc_width_m, self.disc_hub_width_m),
            "disc_web_thickness_m",
            "must be below disc_width_m and disc_hub_width_m",
        )
        if self.disc_gap_m > 0:
            need(self.disc_gap_m < self.disc_width_m, "disc_gap_m", "must be below disc_width_m")
            need(0.0 < self.disc_fin_fraction <= 1.0, "disc_fin_fraction", "must be in (0, 1]")
        half = max(self.disc_width_m, self.disc_hub_width_m) / 2
        need(
            self.disc_inner_x_m - half > 0.0,
            "disc_inner_x_m",
            "makes the two inner brake discs overlap at the centre",
        )
        need(
            self.disc_outer_x_m - self.disc_inner_x_m > 2 * half,
            "disc_outer_x_m",
            "makes the inner and outer brake discs overlap",
        )
        need(
            self.disc_outer_x_m + half < seat0,
            "disc_outer_x_m",
            f"makes the outer brake disc overlap the wheel seat at x = {seat0:.4g} m",
        )
        wheel_in = min(seat0, xw - self.rim_width_m / 2)
        if self.disc_diameter_m > self.hub_diameter_m:
            need(
                self.disc_outer_x_m + self.disc_width_m / 2 < wheel_in,
                "disc_outer_x_m",
                "makes the outer brake disc overlap the wheel",
            )

    # --------------------------------------------------------------- regions
    def regions(self) -> list[Region]:
        """Rectangles of the whole (both sides) half cross-section, validated."""
        self.validate()
        s = self
        rb = s.bore_diameter_m / 2
        xh = s.wheel_x_m + s.hub_offset_m
        seat0, seat1 = xh - s.seat_length_m / 2, xh + s.seat_length_m / 2
        right: list[Region] = []
        d_in, d_out = s.disc_inner_x_m, s.disc_outer_x_m
        rbody = s.body_diameter_m / 2
        rseat = max(s.disc_seat_diameter_m / 2, rbody)
        hwd = s.disc_hub_width_m / 2
        cuts = [0.0, d_in - hwd, d_in + hwd, d_out - hwd, d_out + hwd, seat0]
        for k, (a, b) in enumerate(zip(cuts[:-1], cuts[1:], strict=True)):
            name = "axle_disc_seat" if k % 2 else "axle_body"
            right.append(Region(f"{name}_{k}", "axle", a, b, rb, rseat if k % 2 else rbody))
        right.append(Region("axle_seat", "axle", seat0, seat1, rb, s.seat_diameter_m / 2))
        right.append(
            Region(
                "axle_dust_guard",
                "axle",
                seat1,
                s.journal_inner_x_m,
                rb,
                s.dust_guard_diameter_m / 2,
            )
        )
        right.append(
            Region(
                "axle_journal",
                "axle",
                s.journal_inner_x_m,
                s.axle_end_x_m,
                rb,
                s.journal_diameter_m / 2,
            )
        )
        r_fit = s.seat_diameter_m / 2 + s.press_fit_thickness_m
        if s.press_fit_thickness_m > 0:
            # press-fit joint of hub and seat: a thin layer of reduced stiffness (contact
            # compliance of the interference fit), the hub's mass
            right.append(
                Region(
                    "wheel_press_fit",
                    "wheel_hub",
                    seat0,
                    seat1,
                    s.seat_diameter_m / 2,
                    r_fit,
                    s.press_fit_stiffness_factor,
                    1.0,
                )
            )
        right.append(Region("wheel_hub", "wheel_hub", seat0, seat1, r_fit, s.hub_diameter_m / 2))
        xweb = s.wheel_x_m + s.web_offset_m
        r_step = s.hub_diameter_m / 2
        if s.web_inner_thickness_m > 0:
            r_step = s.web_step_diameter_m / 2
            right.append(
                Region(
                    "wheel_web_inner",
                    "wheel_web",
                    xweb - s.web_inner_thickness_m / 2,
                    xweb + s.web_inner_thickness_m / 2,
                    s.hub_diameter_m / 2,
                    r_step,
                )
            )
        right.append(
            Region(
                "wheel_web",
                "wheel_web",
                xweb - s.web_thickness_m / 2,
                xweb + s.web_thickness_m / 2,
                r_step,
                s.rim_inner_diameter_m / 2,
            )
        )
        r0, r1 = s.rim_inner_diameter_m / 2, s.wheel_diameter_m / 2
        right.append(
            Region(
                "wheel_rim",
                "wheel_rim",
                s.wheel_x_m - s.rim_width_m / 2,
                s.wheel_x_m + s.rim_width_m / 2,
                r0,
                r1,
            )
        )
        if s.flange_height_m > 0:
            x0 = s.wheel_x_m - s.rim_width_m / 2
            right.append(
                Region(
                    "wheel_flange",
                    "wheel_rim",
                    x0,
                    x0 + s.flange_width_m,
                    r1,
                    r1 + s.flange_height_m,
                )
            )
        for tag, xc in (("inner", d_in), ("outer", d_out)):
            rh, rr, ro = (
                s.disc_hub_diameter_m / 2,
                s.disc_ring_inner_diameter_m / 2,
                s.disc_diameter_m / 2,
            )
            hw, w, tw = s.disc_hub_width_m / 2, s.disc_width_m / 2, s.disc_web_thickness_m / 2
            right.append(Region(f"disc_{tag}_hub", "disc", xc - hw, xc + hw, rseat, rh))
            right.append(Region(f"disc_{tag}_web", "disc", xc - tw, xc + tw, rh, rr))
            if s.disc_gap_m > 0:
                g = s.disc_gap_m / 2
                f = s.disc_fin_fraction
                right.append(Region(f"disc_{tag}_ring_a", "disc", xc - w, xc - g, rr, ro))
                right.append(Region(f"disc_{tag}_fins", "disc", xc - g, xc + g, rr, ro, f, f))
                right.append(Region(f"disc_{tag}_ring_b", "disc", xc + g, xc + w, rr, ro))
            else:
                right.append(Region(f"disc_{tag}_ring", "disc", xc - w, xc + w, rr, ro))
        out = []
        for reg in right:
            out.append(
                Region(
                    reg.name + "_right",
                    reg.part,
                    reg.x0_m,
                    reg.x1_m,
                    reg.r0_m,
                    reg.r1_m,
                    reg.stiffness_factor,
                    reg.density_factor,
                )
            )
            out.append(
                Region(
                    reg.name + "_left",
                    reg.part,
                    -reg.x1_m,
                    -reg.x0_m,
                    reg.r0_m,
                    reg.r1_m,
                    reg.stiffness_factor,
                    reg.density_factor,
                )
            )
        return out

    def marker_positions_m(self) -> dict[str, float]:
        """Axial positions of the centre-line markers (axle boxes, discs, wheel hubs, centre)."""
        s = self
        out = {"centre": 0.0}
        for side, sg in (("left", -1.0), ("right", 1.0)):
            out[f"journal_{side}"] = sg * s.journal_x_m
            out[f"wheel_{side}_hub"] = sg * (s.wheel_x_m + s.hub_offset_m)
            out[f"brake_outer_{side}"] = sg * s.disc_outer_x_m
            out[f"brake_inner_{side}"] = sg * s.disc_inner_x_m
            out[f"end_{side}"] = sg * s.axle_end_x_m
        return out


def cylinder_regions(length_m: float, diameter_m: float, bore_diameter_m: float = 0.0):
    """Regions of a plain (hollow) cylinder centred at x = 0 (validation model)."""
    if not (length_m > 0 and diameter_m > 0 and 0 <= bore_diameter_m < diameter_m):
        raise InputError(
            f"cylinder: need length_m > 0, diameter_m > bore_diameter_m >= 0, got "
            f"{length_m!r}, {diameter_m!r}, {bore_diameter_m!r}"
        )
    return [
        Region("cylinder", "axle", -length_m / 2, length_m / 2, bore_diameter_m / 2, diameter_m / 2)
    ]


def section_mass_properties(
    regions: list[Region], density_kg_m3: float
) -> tuple[float, float, float]:
    """Exact mass [kg], polar ``Ixx`` and diametral ``Iyy`` [kg m^2] (about the origin).

    Closed form for revolved rectangles (solid of revolution of a rectangle
    ``[x0, x1] x [r0, r1]``): ``m = rho pi (r1^2 - r0^2)(x1 - x0)``,
    ``Ixx = rho pi / 2 (r1^4 - r0^4)(x1 - x0)``,
    ``Iyy = rho [pi / 4 (r1^4 - r0^4)(x1 - x0) + pi / 3 (r1^2 - r0^2)(x1^3 - x0^3)]``.
    """
    m = ixx = iyy = 0.0
    for g in regions:
        rho = density_kg_m3 * g.density_factor
        a2, a4 = g.r1_m**2 - g.r0_m**2, g.r1_m**4 - g.r0_m**4
        ln, l3 = g.x1_m - g.x0_m, g.x1_m**3 - g.x0_m**3
        m += rho * math.pi * a2 * ln
        ixx += rho * math.pi / 2 * a4 * ln
        iyy += rho * (math.pi / 4 * a4 * ln + math.pi / 3 * a2 * l3)
    return m, ixx, iyy
