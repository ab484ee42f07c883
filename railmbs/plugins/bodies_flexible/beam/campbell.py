"""Campbell diagram of a spinning beam-level rotor (paper §6.1, Fig. 11).

Eigenvalues of ``M q'' + Omega G q' + K q = 0`` (inertial frame, so the frequencies are those
seen from the non-rotating frame) over a speed range. Modes are followed from speed to speed
by the complex modal assurance criterion (MAC, Allemang & Brown 1982) with an optimal
one-to-one assignment (Hungarian method). At standstill the shapes are taken at a tiny speed
so that a degenerate bending pair starts as one backward and one forward whirl entry; their
frequency there is the exact standstill value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.beam.beam import RotorFEModel
from railmbs.plugins.bodies_flexible.modes import (
    PAPER_MODE_SET,
    modal_analysis,
    spin_basis,
    spinning_modes,
)

_TINY_SPEED_RAD_S = 1e-2


def kmh_to_rad_s(speed_kmh: np.ndarray, wheel_radius_m: float) -> np.ndarray:
    """Spin speed [rad/s] of a wheel of radius ``wheel_radius_m`` rolling at ``speed_kmh``."""
    return np.asarray(speed_kmh, dtype=float) / 3.6 / wheel_radius_m


def rpm_to_rad_s(rpm: np.ndarray) -> np.ndarray:
    """Revolutions per minute -> rad/s."""
    return np.asarray(rpm, dtype=float) * 2.0 * np.pi / 60.0


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Complex MAC matrix ``|a_i^H b_j|^2 / (|a_i|^2 |b_j|^2)`` of column sets a, b."""
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return num / den


@dataclass
class Track:
    """One mode followed over the speeds."""

    label: str
    kind: str
    symmetry: str
    whirl: str
    frequency_hz: list[float] = field(default_factory=list)
    shape: np.ndarray | None = None

    def as_dict(self) -> dict:
        return {
            "label": self.label,
            "kind": self.kind,
            "symmetry": self.symmetry,
            "whirl": self.whirl,
            "frequency_hz": [float(f) for f in self.frequency_hz],
        }


def campbell_diagram(
    fe: RotorFEModel,
    speeds_rad_s,
    supported: bool = False,
    mode_set: str = "paper",
    fmax_hz: float = 300.0,
) -> list[Track]:
    """Tracked whirl frequencies [Hz] over ``speeds_rad_s``.

    Parameters
    ----------
    fe : RotorFEModel
        Rotor model (with gyroscopic matrix).
    speeds_rad_s : array_like
        Spin speeds [rad/s], ascending.
    supported : bool
        Include the support springs.
    mode_set : {"paper", "all"}
        The paper's 7 modes (§3.2) where present, or every elastic mode below ``fmax_hz`` at
        the first speed.
    fmax_hz : float
        Upper frequency of the initial selection [Hz].
    """
    speeds = np.asarray(speeds_rad_s, dtype=float)
    if speeds.ndim != 1 or len(speeds) == 0 or np.any(~np.isfinite(speeds)):
        raise InputError(f"campbell: speeds must be a non-empty finite list, got {speeds!r}")
    if np.any(np.diff(speeds) < 0):
        raise InputError("campbell: speeds must be ascending")
    if mode_set not in ("paper", "all"):
        raise InputError(f"campbell: mode set must be 'paper' or 'all', got {mode_set!r}")
    modal = modal_analysis(fe, supported=supported)
    basis = spin_basis(modal)
    tracks: list[Track] = []
    for k, speed in enumerate(speeds):
        eff = speed if speed > 0 else _TINY_SPEED_RAD_S
        cand = spinning_modes(basis, eff)
        if speed == 0.0:
            for m in cand:  # exact standstill frequency of the mode's cluster
                m.frequency_hz = modal.modes[modal.clusters[m.cluster][0]].frequency_hz
        if k == 0:
            for m in cand:
                if m.kind == "rigid" or m.frequency_hz > fmax_hz:
                    continue
                if mode_set == "paper" and (m.kind, m.symmetry, m.order) not in PAPER_MODE_SET:
                    continue
                tracks.append(
                    Track(m.label, m.kind, m.symmetry, m.whirl, [m.frequency_hz], m.shape)
                )
            if not tracks and mode_set == "paper":
                return campbell_diagram(fe, speeds, supported, "all", fmax_hz)
            continue
        prev = np.column_stack([t.shape for t in tracks])
        cur = np.column_stack([m.shape for m in cand])
        cost = 1.0 - mac(prev, cur)
        rows, cols = linear_sum_assignment(cost)
        for r, c in zip(rows, cols, strict=True):
            tracks[r].frequency_hz.append(cand[c].frequency_hz)
            tracks[r].shape = cand[c].shape
    return tracks


def parse_range(text: str, what: str) -> np.ndarray:
    """'START:STOP:STEP' (inclusive STOP) or a comma list -> array."""
    try:
        if ":" in text:
            a, b, s = (float(v) for v in text.split(":"))
            if s <= 0 or b < a:
                raise ValueError
            n = int(np.floor((b - a) / s + 1e-9))
            return a + s * np.arange(n + 1)
        return np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise InputError(
            f"campbell: option '{what}' must be START:STOP:STEP with STEP > 0, got {text!r}"
        ) from None


def plot_campbell(result: dict, path: str, title: str = "Campbell diagram") -> None:
    """Write the Campbell diagram (frequency over speed, whirl styles, 1x line) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    v = np.asarray(result["speed_kmh"])
    rpm = np.asarray(result["speed_rpm"])
    fig, ax = plt.subplots(figsize=(10, 5.5))
    styles = {"forward": "-", "backward": "--", "none": ":"}
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    groups: dict[str, str] = {}
    for m in result["modes"]:
        base = m["label"].replace(" forward", "").replace(" backward", "")
        col = groups.setdefault(base, colors[len(groups) % len(colors)])
        ax.plot(
            v, m["frequency_hz"], styles.get(m["whirl"], "-"), color=col, lw=1.8, label=m["label"]
        )
    ax.plot(v, rpm / 60.0, "k-", lw=0.8, label="1x rotation")
    ax.set_xlabel("vehicle speed [km/h]")
    ax.set_ylabel("frequency (non-rotating frame) [Hz]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.set_xlim(v.min(), v.max())
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    if v.max() > 0 and rpm.max() > 0:
        ratio = rpm.max() / v.max()
        sec = ax.secondary_xaxis("top", functions=(lambda x: x * ratio, lambda r: r / ratio))
        sec.set_xlabel("wheelset speed [rpm]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
