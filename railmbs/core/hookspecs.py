"""Hook specifications of railmbs (pluggy project name and entry-point group ``railmbs``).

Every hook returns a mapping ``name -> factory or class``. The registry merges the mappings of
all registered plugins; a name contributed by two plugins is an error that names both. Built-in
plugins (``railmbs.plugins.*``) are registered through the same entry points as third-party
packages, so the core never imports a plugin.

Example
-------
A plugin module::

    import railmbs

    @railmbs.hookimpl
    def railmbs_force_elements():
        return {"cubic_spring": CubicSpringType}
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pluggy

PROJECT_NAME = "railmbs"
hookspec = pluggy.HookspecMarker(PROJECT_NAME)
hookimpl = pluggy.HookimplMarker(PROJECT_NAME)


@hookspec
def railmbs_profiles() -> Mapping[str, Any]:
    """Wheel and rail profiles.

    Returns
    -------
    Mapping[str, callable]
        ``name -> factory()``; the factory returns a profile object (lateral coordinate and
        height in metres, see :mod:`railmbs.core.interfaces`). Names are case sensitive,
        e.g. ``"S1002"``, ``"UIC60"``.
    """


@hookspec
def railmbs_body_types() -> Mapping[str, Any]:
    """Body types (rigid, flexible from SID, ...).

    Returns
    -------
    Mapping[str, BodyType]
        ``name -> BodyType`` subclass or instance (:class:`railmbs.core.interfaces.BodyType`),
        which packs its parameters into arrays and names module-level ``@njit`` kernels for
        marker kinematics and equations of motion.
    """


@hookspec
def railmbs_force_elements() -> Mapping[str, Any]:
    """Force elements acting between markers.

    Returns
    -------
    Mapping[str, ForceElementType]
        ``name -> ForceElementType`` (:class:`railmbs.core.interfaces.ForceElementType`) with a
        module-level ``@njit`` group kernel that adds marker loads.
    """


@hookspec
def railmbs_observers() -> Mapping[str, Any]:
    """Observer types: compiled accumulators run once per accepted time step.

    Returns
    -------
    Mapping[str, ObserverType]
        ``name -> ObserverType`` (:class:`railmbs.core.interfaces.ObserverType`), e.g. an
        accumulator of frictional work per wheel-surface segment.
    """


@hookspec
def railmbs_contact_models() -> Mapping[str, Any]:
    """Contact models (normal and tangential wheel-rail contact).

    Returns
    -------
    Mapping[str, object]
        ``name -> model class``; tangential models follow
        :class:`railmbs.rail.contracts.TangentialContactModel`.
    """


@hookspec
def railmbs_wear_laws() -> Mapping[str, Any]:
    """Wear laws mapping contact-patch quantities to a mass-loss rate [kg/s].

    Returns
    -------
    Mapping[str, WearLaw]
        ``name -> WearLaw`` class (:class:`railmbs.rail.contracts.WearLaw`), e.g.
        ``"krause-poll"``.
    """


@hookspec
def railmbs_scenarios() -> Mapping[str, Any]:
    """Named scenarios that ``railmbs run NAME`` can run.

    Returns
    -------
    Mapping[str, callable]
        ``name -> factory(**parameters) -> Scenario`` (:class:`railmbs.core.scenario.Scenario`).
    """


@hookspec
def railmbs_cli_commands() -> Mapping[str, Any]:
    """Sub-commands of the ``railmbs`` command line.

    Returns
    -------
    Mapping[str, Command]
        ``name -> Command`` (:class:`railmbs.core.interfaces.Command`): a help line, a function
        that adds arguments to an :class:`argparse.ArgumentParser`, and a function that runs
        with the parsed namespace and returns the exit code.
    """


@hookspec
def railmbs_result_metrics() -> Mapping[str, Any]:
    """Functions that read figures from a result file (summaries of sweeps and studies).

    Returns
    -------
    Mapping[str, callable]
        ``name -> metrics(result) -> dict``: ``result`` a :class:`railmbs.core.results.Result`,
        the dict maps metric names (with their unit, e.g. ``"wheel_right.mean_radius_loss_mm"``)
        to numbers or lists of numbers; an empty dict where the result holds nothing the
        function knows.
    """


@hookspec
def railmbs_studies() -> Mapping[str, Any]:
    """Built-in studies that ``railmbs sweep NAME`` runs.

    Returns
    -------
    Mapping[str, path or mapping]
        ``name -> study file (TOML path)`` or the parsed tables of one
        (:mod:`railmbs.core.sweep`).
    """


@hookspec
def railmbs_builders() -> Mapping[str, Any]:
    """Builders of composite parts, called by :meth:`railmbs.Vehicle.add`.

    Returns
    -------
    Mapping[str, callable]
        ``name -> builder(vehicle, *args, **kwargs)``: adds bodies, markers, force elements,
        observers, slow states and slow processes (:meth:`railmbs.Vehicle.add_process`) to the
        vehicle and returns the part the user works with, e.g. ``"flexible_body"`` (returns the
        body), ``"wheel_wear"`` (returns the wear process). Bad input raises
        :class:`railmbs.InputError` naming the builder and the field.
    """


@hookspec
def railmbs_rotor_models() -> Mapping[str, Any]:
    """Named rotor (wheelset) models for flexible bodies, e.g. ``"ice1-ba14"``.

    Returns
    -------
    Mapping[str, callable]
        ``name -> factory()`` returning a beam-level rotor geometry (turned into an SID by the
        flexible-body plugin's FE and preprocessor, ``v.add("flexible_body", name,
        rotor=...)``) or an SID directly.
    """
