"""Compile the element kernels of a model before its drivers: shallow, and on two cores.

A model's generated driver (:mod:`railmbs.core.codegen`) links the kernels of its body,
force-element and observer types. Compiled from inside the driver's compilation, each kernel
would be compiled one after the other, deep in numba's recursion. Here each kernel is compiled
for the argument types of the model's arrays first, from a frame with a large data stack
(:mod:`railmbs.core.deep_stack`), and -- when none of them is cached yet and the machine has
two cores or more and this process runs a single thread -- split between this process and a
forked child, which writes its kernels into numba's cache and exits; the driver then loads them from there. ``RAILMBS_COMPILE_JOBS=1``
compiles everything in this process. Nothing here changes compiled code, only when and where
it is compiled.
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any

from railmbs.core.deep_stack import call_with_deep_stack

Job = tuple[Any, tuple]  # (dispatcher, example arguments)


def _signature(args: tuple) -> tuple:
    from numba import typeof

    return tuple(typeof(a) for a in args)


def _cached(disp: Any, sig: tuple) -> bool:
    """Load ``disp``'s overload for ``sig`` from numba's cache if it is there (then True)."""
    if sig in getattr(disp, "overloads", {}):
        return True
    cache = getattr(disp, "_cache", None)
    try:
        cres = cache.load_overload(sig, disp.targetctx) if cache is not None else None
    except Exception:  # a damaged or foreign cache entry: compile
        return False
    if cres is None or cres.objectmode:
        return False
    try:  # register it as numba's Dispatcher.compile does for a cache hit
        disp.targetctx.insert_user_function(cres.entry_point, cres.fndesc, [cres.library])
        disp.add_overload(cres)
    except Exception:
        return False
    return True


def _cost(disp: Any) -> int:
    """Size of the bytecode of a kernel and of every compiled function it calls (found by name
    in its globals, transitively): a rough measure of its compile time."""
    seen: set[int] = set()
    todo = [disp]
    total = 0
    while todo:
        d = todo.pop()
        func = getattr(d, "py_func", None)
        if func is None or id(d) in seen:
            continue
        seen.add(id(d))
        code = func.__code__
        total += len(code.co_code)
        names = set(code.co_names)
        for const in code.co_consts:  # nested code objects (comprehensions)
            if hasattr(const, "co_names"):
                names.update(const.co_names)
        glb = func.__globals__
        todo += [glb[n] for n in names if n in glb and hasattr(glb[n], "py_func")]
    return total


def _compile_all(jobs: Sequence[tuple[Any, tuple]]) -> None:
    for disp, sig in jobs:
        call_with_deep_stack(disp.compile, sig)


def compile_jobs() -> int:
    """Processes to compile in: ``RAILMBS_COMPILE_JOBS`` or min(2, CPUs)."""
    env = os.environ.get("RAILMBS_COMPILE_JOBS")
    if env:
        try:
            return max(1, int(env))
        except ValueError:
            return 1
    return min(2, os.cpu_count() or 1)


def precompile(jobs: Sequence[Job], log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Compile each ``(dispatcher, example_args)`` for the types of its example arguments.

    Returns what was done: ``{"cached": n, "here": n, "child": n, "child_ok": bool}``.
    """
    todo = []
    n_cached = 0
    for disp, args in jobs:
        if not hasattr(disp, "compile"):
            continue
        sig = _signature(args)
        if _cached(disp, sig):
            n_cached += 1
        else:
            todo.append((disp, sig))
    done = {"cached": n_cached, "here": 0, "child": 0, "child_ok": True}
    if not todo:
        return done
    mine, theirs = list(todo), []
    # fork only from a single-threaded process: a lock held by another thread (a Dask worker's,
    # say) would stay locked in the child
    can_fork = hasattr(os, "fork") and sys.platform != "win32" and threading.active_count() == 1
    if compile_jobs() >= 2 and len(todo) >= 2 and can_fork:
        # longest first, alternately to the child and here (greedy balance by bytecode size)
        order = sorted(todo, key=lambda j: -_cost(j[0]))
        load = [0, 0]
        mine, theirs = [], []
        for job in order:
            k = 0 if load[0] <= load[1] else 1
            (mine if k == 0 else theirs).append(job)
            load[k] += _cost(job[0])
    pid = -1
    if theirs:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # child: compile into the cache, leave without any cleanup of the parent's
            code = 0
            try:
                _compile_all(theirs)
            except BaseException:
                code = 1
            os._exit(code)
    _compile_all(mine)
    done["here"] = len(mine)
    if pid > 0:
        _, status = os.waitpid(pid, 0)
        ok = os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
        done["child"] = len(theirs)
        done["child_ok"] = ok
        if log and not ok:
            log("compilation in a second process failed; compiling its kernels here")
        # load the child's kernels from the cache (or compile them here if it failed)
        for disp, sig in theirs:
            if not _cached(disp, sig):
                call_with_deep_stack(disp.compile, sig)
    return done
