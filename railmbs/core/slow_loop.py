"""The slow-time-scale loop (paper §5.2, Fig. 10).

Alternates windows of fast dynamics (one compiled call each) with slow processes that read what
the observers accumulated during the window and update slow states (e.g. a wheel's radius map
Δr(φ)); the next window runs with the updated states. The core knows nothing about wear: wear
is one slow process. Slow processes must keep their state in slow states (not in Python
attributes), so that a run resumed from a file continues bit for bit.
"""

from __future__ import annotations

import signal
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from railmbs.core.compile import CompiledModel
from railmbs.core.errors import NumericalInstabilityError
from railmbs.core.results import ResultWriter
from railmbs.core.scenario import Scenario


@dataclass
class LoopState:
    """Where a slow loop stands: the next window to run and the state to start it from."""

    window: int
    x: np.ndarray
    next_step_s: float


class SlowLoop:
    """Runs ``scenario`` on ``model`` window by window, writing each to ``writer``."""

    def __init__(
        self, scenario: Scenario, model: CompiledModel, writer: ResultWriter | None = None
    ):
        self.scenario = scenario
        self.model = model
        self.writer = writer
        self.stop_requested = False

    def _integrate_window(self, k: int, x: np.ndarray, h: float):
        sc = self.scenario
        t0 = k * sc.window_s
        t1 = (k + 1) * sc.window_s
        integ = dict(sc.integrator)
        method = integ.pop("method", "rk4")
        return self.model.integrate(
            t0,
            t1,
            x,
            method=method,
            output_dt_s=sc.output_dt_s,
            step0_s=h if method in ("dopri5", "ros2") and h > 0 else None,
            **integ,
        )

    def settle(self, x: np.ndarray) -> tuple[np.ndarray, float]:
        """Integrate from ``-settle_s`` to 0 (no slow processes); returns the state and step."""
        sc = self.scenario
        if sc.equilibrium is not None:
            from railmbs.core.statics import static_equilibrium

            x[:] = static_equilibrium(self.model, x, **sc.equilibrium)
        if sc.settle_s <= 0:
            return x, 0.0
        integ = dict(sc.integrator)
        method = integ.pop("method", "rk4")
        if method == "rk4":
            dt = integ["dt_s"]
            span = round(sc.settle_s / dt) * dt
        else:
            span = sc.settle_s
        out = self.model.integrate(-span, 0.0, x, method=method, **integ)
        if out.status != 0:
            self.model.raise_for_status(out, last_good_window=-1)
        self.model.obs[:] = 0.0
        return x, out.next_step_s if method == "dopri5" else 0.0

    def run(
        self,
        state: LoopState,
        until_window: int,
        progress: Callable[[int, dict[str, float], float], None] | None = None,
    ) -> LoopState:
        """Run windows ``state.window .. until_window - 1``; returns the new loop state.

        Ctrl-C (SIGINT) finishes the current window, writes it and returns.
        """
        model = self.model
        previous = None
        try:
            previous = signal.signal(signal.SIGINT, self._on_sigint)
        except ValueError:  # not in the main thread
            previous = None
        try:
            x = state.x.copy()
            h = state.next_step_s
            for k in range(state.window, until_window):
                model.obs[:] = 0.0
                wall0 = time.perf_counter()
                out = self._integrate_window(k, x, h)
                if out.status != 0:
                    model.raise_for_status(out, last_good_window=k - 1)
                diag: dict[str, float] = {}
                context = {
                    "window": k,
                    "t_end_s": out.t_s,
                    "window_s": self.scenario.window_s,
                    "speed_m_s": model.speed_m_s,
                    "state": x,
                }
                observers = model.observers()
                slow = model.slow_states()
                for proc in self.scenario.processes:
                    d = proc.update(k, observers, slow, context) or {}
                    diag.update({f"{proc.name}.{key}": float(v) for key, v in d.items()})
                for name, arr in slow.items():
                    if not np.all(np.isfinite(arr)):
                        raise NumericalInstabilityError(
                            f"slow state '{name}' became non-finite after window {k}; last good window: {k - 1}",
                            time_s=out.t_s,
                            components=[name],
                            last_good_window=k - 1,
                        )
                wall = time.perf_counter() - wall0
                h = out.next_step_s
                if self.writer is not None:
                    self.writer.write_window(
                        k,
                        t_end_s=out.t_s,
                        state=x,
                        next_step_s=h,
                        steps=out.steps,
                        wall_s=wall,
                        out_t=out.out_t_s,
                        out_x=out.out_x,
                        slow=slow,
                        observers=observers,
                        diagnostics=diag,
                    )
                if progress is not None:
                    progress(k, diag, wall)
                state = LoopState(k + 1, x.copy(), h)
                if self.stop_requested:
                    break
            return state
        finally:
            if self.writer is not None:
                self.writer.flush()  # every finished window is on disk before we return/raise
            if previous is not None:
                signal.signal(signal.SIGINT, previous)

    def _on_sigint(self, signum, frame):  # pragma: no cover - exercised through the CLI
        if self.stop_requested:
            raise KeyboardInterrupt
        self.stop_requested = True
