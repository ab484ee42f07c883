"""Results in HDF5: written incrementally, flushed per window, readable after a kill.

Layout::

    /meta                 attrs: railmbs_version, created_utc, scenario (JSON), model (JSON),
                          plugins (JSON), integrator (JSON), window_s, n_windows_planned
    /timeseries/t_s       (n,)            output times [s]
    /timeseries/x         (n, n_state)    states; attr state_names
    /windows/t_end_s      (k,)            end time of each finished window [s]
    /windows/state        (k, n_state)    state at the end of each window (resume point)
    /windows/next_step_s  (k,)            integrator step size to continue with [s]
    /windows/steps        (k,)            accepted steps per window
    /windows/wall_s       (k,)            wall time per window [s]
    /slow/<name>          (k + 1, size)   slow states; row 0 = initial, row i = after window i-1
    /observers/<name>     (k, size)       observer accumulators of each window
    /diagnostics/<key>    (k,)            scalars returned by slow processes

    /settled/state        (n_state,)      state after the settle phase (start of window 0)
    /settled/next_step_s  ()              integrator step size to start window 0 with [s]

``/windows`` attr ``complete`` (written last in each window) is the number of finished windows.

Crash safety (write, then rename): every change of the file is made on a copy
(``<file>.partial``) that replaces the file only once it is complete, flushed and synced
(``os.replace``, atomic on POSIX and Windows). A run killed at any moment, also in the middle
of an HDF5 write, leaves the last complete file; a stale ``.partial`` is ignored and replaced.
Finished windows are committed in batches (at most every ``flush_interval_s``, default 2 s of
wall time, and always at the end, on Ctrl-C and before an error is raised), so the copy costs
one file copy per batch instead of one per window, whose cost grows with the file (quadratic
in the number of windows). A kill loses at most the windows of the last interval, which
``resume`` computes again, bit for bit.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import time
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from railmbs.core.errors import InputError


def _append(group: h5py.Group, name: str, row: np.ndarray, index: int) -> None:
    _append_rows(group, name, np.asarray(row, dtype=float)[None], index)


def _append_rows(group: h5py.Group, name: str, rows: np.ndarray, index: int) -> None:
    """Write ``rows`` (first axis: rows) at ``index, index + 1, ...`` of dataset ``name``
    (created extensible along its first axis), with one resize and one write."""
    rows = np.asarray(rows, dtype=float)
    shape = rows.shape[1:]
    if name not in group:
        size = int(np.prod(shape)) if shape else 1
        group.create_dataset(
            name,
            shape=(0,) + shape,
            maxshape=(None,) + shape,
            dtype="f8",
            chunks=(max(1, min(1024, 2**20 // max(1, size * 8))),) + shape,
        )
    ds = group[name]
    end = index + rows.shape[0]
    if ds.shape[0] < end:
        ds.resize(end, axis=0)
    ds[index:end] = rows


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_h5(path: Path, mode: str) -> Iterator[h5py.File]:
    """Open a copy of ``path`` (``mode`` "w": a new file) and atomically replace ``path`` with
    it when the block ends without error; on error or kill ``path`` is left as it was."""
    tmp = path.with_name(path.name + ".partial")
    if mode == "a":
        shutil.copyfile(path, tmp)
    elif mode != "w":
        raise ValueError(f"atomic_h5: mode must be 'a' or 'w', got {mode!r}")
    try:
        with h5py.File(tmp, mode) as f:
            yield f
            f.flush()
        _fsync(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


#: What h5py raises on a damaged file (RuntimeError: e.g. a wrong B-tree signature).
_H5_ERRORS = (OSError, KeyError, ValueError, TypeError, RuntimeError)


class ResultWriter:
    """Writes one run into an HDF5 file, one finished window at a time.

    Every write goes to a copy that atomically replaces the file (:func:`atomic_h5`), so an
    interrupted run leaves a complete, readable file with every finished window.
    """

    def __init__(self, path: str | Path, flush_interval_s: float | None = None):
        self.path = Path(path)
        if flush_interval_s is None:
            flush_interval_s = float(os.environ.get("RAILMBS_FLUSH_INTERVAL_S", "2.0"))
        self.flush_interval_s = float(flush_interval_s)
        self._pending: list[dict[str, Any]] = []
        self._last_flush = time.monotonic()

    # ------------------------------------------------------------------ creation
    def create(
        self,
        *,
        scenario: Mapping[str, Any],
        model: Mapping[str, Any],
        plugins: Mapping[str, str],
        integrator: Mapping[str, Any],
        window_s: float,
        n_windows: int,
        state_names: list[str],
        slow0: Mapping[str, np.ndarray],
        overwrite: bool = False,
        extra: Mapping[str, Any] | None = None,
    ) -> None:
        from railmbs import __version__

        if self.path.exists() and not overwrite:
            raise InputError(
                f"result file '{self.path}' exists; use --overwrite or 'railmbs resume {self.path}'"
            )
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_h5(self.path, "w") as f:
            meta = f.create_group("meta")
            meta.attrs["railmbs_version"] = __version__
            meta.attrs["created_utc"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
            meta.attrs["scenario"] = json.dumps(scenario)
            meta.attrs["model"] = json.dumps(model)
            meta.attrs["plugins"] = json.dumps(dict(plugins))
            meta.attrs["integrator"] = json.dumps(dict(integrator))
            meta.attrs["window_s"] = float(window_s)
            meta.attrs["n_windows_planned"] = int(n_windows)
            for key, value in (extra or {}).items():
                meta.attrs[key] = json.dumps(value)
            ts = f.create_group("timeseries")
            ts.attrs["state_names"] = json.dumps(state_names)
            w = f.create_group("windows")
            w.attrs["complete"] = 0
            slow = f.create_group("slow")
            for name, arr in slow0.items():
                _append(slow, name, arr, 0)
            f.create_group("observers")
            f.create_group("diagnostics")

    # ------------------------------------------------------------------ windows
    def write_window(
        self,
        index: int,
        *,
        t_end_s: float,
        state: np.ndarray,
        next_step_s: float,
        steps: int,
        wall_s: float,
        out_t: np.ndarray,
        out_x: np.ndarray,
        slow: Mapping[str, np.ndarray],
        observers: Mapping[str, np.ndarray],
        diagnostics: Mapping[str, float],
    ) -> None:
        """Queue window ``index``; committed atomically with its batch (:meth:`flush`)."""
        self._pending.append(
            {
                "index": index,
                "t_end_s": float(t_end_s),
                "state": np.array(state, dtype=float),
                "next_step_s": float(next_step_s),
                "steps": int(steps),
                "wall_s": float(wall_s),
                "out_t": np.array(out_t, dtype=float),
                "out_x": np.array(out_x, dtype=float),
                "slow": {k: np.array(v) for k, v in slow.items()},
                "observers": {k: np.array(v) for k, v in observers.items()},
                "diagnostics": dict(diagnostics),
            }
        )
        if time.monotonic() - self._last_flush >= self.flush_interval_s:
            self.flush()

    def flush(self) -> None:
        """Commit the queued windows in one atomic replacement of the file."""
        if not self._pending:
            return
        pending, self._pending = self._pending, []
        with atomic_h5(self.path, "a") as f:
            if not self._write_windows(f, pending):
                for rec in pending:
                    self._write_window(f, **rec)
        self._last_flush = time.monotonic()

    def _write_windows(self, f, pending: list[dict]) -> bool:
        """Write a batch of consecutive windows dataset by dataset (one resize and write each);
        False, with nothing written, when their slow states, observers or diagnostics do not
        have the same names (then they are written one by one)."""
        first = pending[0]
        for rec in pending[1:]:
            for key in ("slow", "observers", "diagnostics"):
                if rec[key].keys() != first[key].keys():
                    return False
        w = f["windows"]
        start = int(w.attrs["complete"])
        indices = [rec["index"] for rec in pending]
        if indices != list(range(start, start + len(pending))):
            raise InputError(
                f"result file '{self.path}': expected windows from {start}, got {indices[0]}"
            )
        for key in ("t_end_s", "state", "next_step_s", "steps", "wall_s"):
            _append_rows(
                w, key, np.array([np.asarray(r[key], dtype=float) for r in pending]), start
            )
        for group, key, offset in (("slow", "slow", 1), ("observers", "observers", 0)):
            for name in first[key]:
                rows = np.array([r[key][name] for r in pending], dtype=float)
                _append_rows(f[group], name, rows, start + offset)
        for name in first["diagnostics"]:
            rows = np.array([float(r["diagnostics"][name]) for r in pending])
            _append_rows(f["diagnostics"], name, rows, start)
        ts = f["timeseries"]
        n0 = int(ts.attrs.get("n_complete", 0))
        last_t = ts["t_s"][n0 - 1] if n0 > 0 and "t_s" in ts else None
        t_rows: list[float] = []
        x_rows: list[np.ndarray] = []
        for rec in pending:
            out_t, out_x = rec["out_t"], rec["out_x"]
            if not len(out_t):
                continue
            # skip the first output of a window when it repeats the previous window's last
            k0 = 1 if last_t is not None and last_t == out_t[0] else 0
            t_rows += [float(v) for v in out_t[k0:]]
            x_rows += [row for row in out_x[k0:]]
            last_t = out_t[-1]
        if t_rows:
            _append_rows(ts, "t_s", np.array(t_rows), n0)
            _append_rows(ts, "x", np.array(x_rows), n0)
        ts.attrs["n_complete"] = n0 + len(t_rows)
        w.attrs["complete"] = start + len(pending)
        return True

    def _write_window(
        self,
        f,
        index,
        *,
        t_end_s,
        state,
        next_step_s,
        steps,
        wall_s,
        out_t,
        out_x,
        slow,
        observers,
        diagnostics,
    ) -> None:
        w = f["windows"]
        if int(w.attrs["complete"]) != index:
            raise InputError(
                f"result file '{self.path}': expected window {int(w.attrs['complete'])}, got {index}"
            )
        _append(w, "t_end_s", np.array(t_end_s), index)
        _append(w, "state", state, index)
        _append(w, "next_step_s", np.array(next_step_s), index)
        _append(w, "steps", np.array(float(steps)), index)
        _append(w, "wall_s", np.array(wall_s), index)
        for name, arr in slow.items():
            _append(f["slow"], name, arr, index + 1)
        for name, arr in observers.items():
            _append(f["observers"], name, arr, index)
        for name, val in diagnostics.items():
            _append(f["diagnostics"], name, np.array(float(val)), index)
        ts = f["timeseries"]
        n0 = int(ts.attrs.get("n_complete", 0))
        if len(out_t):
            # skip the first output of a window when it repeats the previous window's last
            start = 1 if n0 > 0 and "t_s" in ts and ts["t_s"][n0 - 1] == out_t[0] else 0
            for k in range(start, len(out_t)):
                _append(ts, "t_s", np.array(out_t[k]), n0)
                _append(ts, "x", out_x[k], n0)
                n0 += 1
        ts.attrs["n_complete"] = n0
        w.attrs["complete"] = index + 1

    def write_settled(self, state: np.ndarray, next_step_s: float) -> None:
        """Store the state after the settle phase (so that resume need not settle again)."""
        with atomic_h5(self.path, "a") as f:
            if "settled" in f:
                del f["settled"]
            g = f.create_group("settled")
            g.create_dataset("state", data=np.asarray(state, dtype=float))
            g.create_dataset("next_step_s", data=float(next_step_s))


class Result:
    """Read access to a result file (only complete windows)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.exists():
            raise InputError(f"result file '{self.path}' does not exist")
        try:
            with h5py.File(self.path, "r") as f:
                for group in ("meta", "windows", "timeseries", "slow"):
                    if group not in f:
                        raise InputError(
                            f"result file '{self.path}' is not a complete railmbs result: "
                            f"group '/{group}' is missing"
                        )
                self.meta = {k: f["meta"].attrs[k] for k in f["meta"].attrs}
                for key in ("scenario", "model", "integrator"):
                    if key not in self.meta:
                        raise InputError(
                            f"result file '{self.path}' is not a complete railmbs result: "
                            f"attribute 'meta/{key}' is missing"
                        )
                    json.loads(self.meta[key])
                if "complete" not in f["windows"].attrs:
                    raise InputError(
                        f"result file '{self.path}' is not a complete railmbs result: "
                        "attribute 'windows/complete' is missing"
                    )
                self.n_windows = int(f["windows"].attrs["complete"])
                self.state_names = json.loads(f["timeseries"].attrs["state_names"])
                self.settled = (
                    (np.array(f["settled/state"]), float(f["settled/next_step_s"][()]))
                    if "settled" in f
                    else None
                )
        except InputError:
            raise
        except _H5_ERRORS as exc:
            kind = "truncated or corrupted" if self.path.stat().st_size else "empty"
            raise InputError(
                f"result file '{self.path}' is not a readable railmbs result ({kind}: "
                f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
            ) from None

    @property
    def scenario(self) -> dict[str, Any]:
        return json.loads(self.meta["scenario"])

    @property
    def integrator(self) -> dict[str, Any]:
        return json.loads(self.meta["integrator"])

    @property
    def model(self) -> dict[str, Any]:
        return json.loads(self.meta["model"])

    @contextlib.contextmanager
    def _open(self, what: str) -> Iterator[h5py.File]:
        """The file for reading; damage found while reading ``what`` is one InputError."""
        try:
            with h5py.File(self.path, "r") as f:
                yield f
        except InputError:
            raise
        except _H5_ERRORS as exc:
            raise InputError(
                f"result file '{self.path}': '{what}' is not readable (truncated or corrupted: "
                f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
            ) from None

    def _read(self, group: str, name: str, rows: int) -> np.ndarray:
        with self._open(f"{group}/{name}") as f:
            if name not in f[group]:
                raise InputError(f"result file '{self.path}': no dataset '{group}/{name}'")
            return f[group][name][:rows]

    def slow(self, name: str) -> np.ndarray:
        """History of slow state ``name``: shape (windows + 1, size)."""
        return self._read("slow", name, self.n_windows + 1)

    def slow_names(self) -> list[str]:
        with self._open("slow") as f:
            return list(f["slow"].keys())

    def observer(self, name: str) -> np.ndarray:
        return self._read("observers", name, self.n_windows)

    def diagnostics(self) -> dict[str, np.ndarray]:
        with self._open("diagnostics") as f:
            return {k: f["diagnostics"][k][: self.n_windows] for k in f["diagnostics"]}

    def window(self, name: str) -> np.ndarray:
        return self._read("windows", name, self.n_windows)

    def timeseries(self) -> tuple[np.ndarray, np.ndarray]:
        with self._open("timeseries") as f:
            n = int(f["timeseries"].attrs.get("n_complete", 0))
            if n == 0:
                return np.zeros(0), np.zeros((0, len(self.state_names)))
            return f["timeseries/t_s"][:n], f["timeseries/x"][:n]
