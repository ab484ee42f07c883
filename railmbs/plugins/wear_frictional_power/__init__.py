"""railmbs plugin 'wear_frictional_power': the Krause–Poll frictional-power wear law
(``krause-poll``, paper §5.1), the wheel-surface discretisation (Fig. 9, eq. 15–18), the
compiled wheel-wear observer and the wear feedback on the slow time scale (§5.2, Fig. 10), the
out-of-roundness analysis, the frequency-domain wear stability and the ``railmbs wear-rate``,
``railmbs report`` and ``railmbs wear-stability`` commands.

Python API: :func:`~railmbs.plugins.wear_frictional_power.process.add_wheel_wear` adds a wheel's
radius map, observer and slow process to a vehicle in one call.
"""

from __future__ import annotations

from railmbs.core.hookspecs import hookimpl
from railmbs.core.interfaces import Command


def __getattr__(name: str):
    # lazy: importing the plugin for its hooks stays light
    if name in ("add_wheel_wear", "WheelWearProcess", "wear_window_s"):
        from railmbs.plugins.wear_frictional_power import process

        return getattr(process, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@hookimpl
def railmbs_wear_laws():
    from railmbs.plugins.wear_frictional_power.krause_poll import KrausePoll

    return {"krause-poll": KrausePoll}


@hookimpl
def railmbs_builders():
    from railmbs.plugins.wear_frictional_power.process import wheel_wear_builder

    return {"wheel_wear": wheel_wear_builder}


@hookimpl
def railmbs_observers():
    from railmbs.plugins.wear_frictional_power.observer import builtin_observer_types

    return builtin_observer_types()


@hookimpl
def railmbs_result_metrics():
    from railmbs.plugins.wear_frictional_power.report import result_metrics

    return {"wheel_wear": result_metrics}


@hookimpl
def railmbs_cli_commands():
    from railmbs.plugins.wear_frictional_power import cli, report, stability_cli

    return {
        "wear-stability": Command(
            help="frequency-domain wear stability: growth rate of every out-of-roundness order",
            configure=stability_cli.configure,
            run=stability_cli.run,
        ),
        "wear-rate": Command(
            help="mass-loss rate of a wear law at one operating point",
            configure=cli.configure,
            run=cli.run,
        ),
        "report": Command(
            help="wheel out-of-roundness and wear summary of a result file",
            configure=report.configure,
            run=report.run,
        ),
    }
