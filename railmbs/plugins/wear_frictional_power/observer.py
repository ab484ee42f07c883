"""Compiled wheel-wear observer: contact-patch records -> mass loss per wheel-surface segment.

Once per accepted time step (left-point rule, :mod:`railmbs.core.interfaces`) the observer reads
the contact-patch records (:mod:`railmbs.rail.contact_patch`) of one wheel, evaluates the wear
law's compiled kernel and deposits ``dm = rate * dt`` over the wheel-surface segments swept by
the patch (:func:`~railmbs.plugins.wear_frictional_power.deposit.deposit_patch`, paper
Fig. 9, eq. 15–18).

One observer type, ``wheel_wear``, serves every wear law: its kernel :func:`observe` calls the
law through the module global ``_law`` (Krause–Poll as written); an observer of another law
names that law's kernel as its callee (:meth:`WheelWearObserverType.callees`) and the core
compiles a copy of :func:`observe` with ``_law`` bound to it (:mod:`railmbs.core.specialise`) —
a law from any plugin runs in the compiled loop.

Packed rows (one per observed wheel)::

    oi = [aux index of the wheel's first record, number of patches N, obs offset,
          n_phi, n_y, number of law parameters, direction (+1 / -1)]
    of = [nominal radius r0 m, strip start y0 m, strip width dy m, law parameters ...]

Accumulators (``obs``, ``2 * n_phi * n_y`` floats): segment mass loss [kg] as ``(n_phi, n_y)``
row-major, followed by the mass per contact width ``sum dm / (2 b)`` [kg/m] in the same layout
(for the paper's radius change, eq. 17). A negative or non-finite rate from a law marks the
wheel's first accumulator NaN; the slow process then stops with an error naming the law.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numba import njit

from railmbs.core.errors import InputError
from railmbs.core.interfaces import ObserverType
from railmbs.core.layout import Layout
from railmbs.core.specialise import kernel_location
from railmbs.plugins.wear_frictional_power.deposit import deposit_patch
from railmbs.plugins.wear_frictional_power.krause_poll import kernel as _law
from railmbs.rail.contact_patch import N_FIELDS

#: Name of the observer type.
TYPE_NAME = "wheel_wear"

#: integer row of one observed wheel
INT_ROW = Layout(
    "wheel_wear integer row",
    [
        ("aux", 1, "aux index of the wheel's first record"),
        ("npatch", 1, "number of consecutive records (patches)"),
        ("obs", 1, "offset of the accumulators"),
        ("nphi", 1, "segments around the wheel"),
        ("ny", 1, "strips across the wheel"),
        ("npar", 1, "number of law parameters"),
        ("dir", 1, "+1 / -1: sense of the patch over the wheel angle"),
    ],
)
#: float row head of one observed wheel (the law's parameters follow)
FLOAT_HEAD = Layout(
    "wheel_wear float row",
    [
        ("radius", 1, "nominal radius r0 [m]"),
        ("y0", 1, "start of the strips [m]"),
        ("dy", 1, "strip width [m]"),
    ],
)
OI_AUX, OI_NPATCH, OI_OBS = INT_ROW.aux, INT_ROW.npatch, INT_ROW.obs
OI_NPHI, OI_NY, OI_NPAR, OI_DIR = INT_ROW.nphi, INT_ROW.ny, INT_ROW.npar, INT_ROW.dir
N_OI = INT_ROW.width
OF_RADIUS, OF_Y0, OF_DY = FLOAT_HEAD.radius, FLOAT_HEAD.y0, FLOAT_HEAD.dy
OF_PAR = FLOAT_HEAD.width


@njit(cache=True)
def observe(t, dt, oi, of, aux, slow, obs):
    """Wear mass of each wheel's patches deposited on its segments (one accepted step)."""
    for n in range(oi.shape[0]):
        a0 = oi[n, OI_AUX]
        n_patch = oi[n, OI_NPATCH]
        o = oi[n, OI_OBS]
        n_phi = oi[n, OI_NPHI]
        n_y = oi[n, OI_NY]
        n_par = oi[n, OI_NPAR]
        direction = oi[n, OI_DIR]
        m = n_phi * n_y
        seg_mass = obs[o : o + m].reshape((n_phi, n_y))
        seg_mpw = obs[o + m : o + 2 * m].reshape((n_phi, n_y))
        par = of[n, OF_PAR : OF_PAR + n_par]
        radius = of[n, OF_RADIUS]
        y0 = of[n, OF_Y0]
        dy = of[n, OF_DY]
        for p in range(n_patch):
            s = a0 + p * N_FIELDS
            rec = aux[s : s + N_FIELDS]
            rate = _law(rec, par)
            if rate > 0.0:
                deposit_patch(rate * dt, rec, dt, radius, direction, y0, dy, seg_mass, seg_mpw)
            elif not (rate == 0.0):
                seg_mass[0, 0] = np.nan  # negative or NaN rate: reported by the slow process


def law_kernel(law: Any, law_name: str) -> Any:
    """The compiled kernel of a wear law (instance or class), checked to be a module-level
    ``@njit`` function (generated modules import it by module and name)."""
    kern = getattr(type(law) if not isinstance(law, type) else law, "kernel", None)
    if kern is None:
        raise InputError(f"wear law '{law_name}': field 'kernel' is missing (a module-level @njit)")
    kernel_location(kern, f"wear law '{law_name}'")
    return kern


def n_accumulators(n_phi: int, n_y: int) -> int:
    """Length of one wheel's accumulator block: mass and mass per width, ``2 n_phi n_y``."""
    return 2 * int(n_phi) * int(n_y)


class WheelWearObserverType(ObserverType):
    """Observer type ``wheel_wear``: wear mass per wheel-surface segment of one wheel.

    Parameters of an observer instance (set by
    :func:`~railmbs.plugins.wear_frictional_power.process.add_wheel_wear`):

    ``law`` (str) and ``law_kernel`` (compiled function)
        The wear law's name and its kernel (:class:`railmbs.rail.contracts.WearLaw`).
    ``n_phi``, ``n_y`` (int)
        Segments around and strips across the wheel.
    ``radius_m`` (float)
        Nominal rolling radius [m] (patch length -> angle).
    ``y0_m``, ``dy_m`` (float)
        Lateral start and width of the strips [m].
    ``law_parameters`` (float array)
        The law's packed parameters (``law.parameters()``).
    ``first_patch`` (int), ``n_patches`` (int)
        Index of the wheel's first record in the source element's auxiliary outputs and the
        number of consecutive records (patches) of the wheel.
    ``direction`` (+1 or -1)
        Sense in which the patch moves over the wheel angle (+1: increasing angle).
    """

    name = TYPE_NAME
    kernel = observe

    def callees(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """The wear law's kernel, bound to ``_law``."""
        return {"_law": params["law_kernel"]}

    def n_obs(self, params: Mapping[str, Any]) -> int:
        return n_accumulators(params["n_phi"], params["n_y"])

    def pack(
        self,
        params: Mapping[str, Any],
        aux_offsets: Sequence[int],
        obs_offset: int,
        slow_offsets: Mapping[str, int],
    ) -> tuple[np.ndarray, np.ndarray]:
        item = f"observer type '{self.name}'"
        if len(aux_offsets) != 1:
            raise InputError(f"{item}: field 'sources' needs exactly one contact element")
        if aux_offsets[0] < 0:
            raise InputError(f"{item}: field 'sources' element writes no auxiliary outputs")
        par = np.asarray(params["law_parameters"], dtype=float).reshape(-1)
        ints = INT_ROW.pack(
            np.int64,
            aux=aux_offsets[0] + int(params["first_patch"]) * N_FIELDS,
            npatch=int(params["n_patches"]),
            obs=obs_offset,
            nphi=int(params["n_phi"]),
            ny=int(params["n_y"]),
            npar=par.size,
            dir=1 if params.get("direction", 1) >= 0 else -1,
        )
        head = FLOAT_HEAD.pack(radius=params["radius_m"], y0=params["y0_m"], dy=params["dy_m"])
        floats = np.concatenate((head, par))
        return ints, floats


def builtin_observer_types() -> dict[str, WheelWearObserverType]:
    """The observer type of this plugin (for the ``railmbs_observers`` hook)."""
    return {TYPE_NAME: WheelWearObserverType()}
