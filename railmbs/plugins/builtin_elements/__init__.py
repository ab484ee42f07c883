"""Built-in force elements and observers, registered like any third-party plugin.

The classes live in the core (:mod:`railmbs.core.forces`, :mod:`railmbs.core.observers`); this
plugin only contributes them through the hooks, so that a user can disable or replace them
(``RAILMBS_DISABLE_PLUGINS=builtin_elements``): ``spring_damper``, ``point_spring``,
``external_force`` and the ``integral`` observer. The rigid body and gravity are the engine's
own (:mod:`railmbs.core.essentials`, plugin ``core``, not disableable).
"""

from __future__ import annotations

from railmbs.core.forces import builtin_force_element_types
from railmbs.core.hookspecs import hookimpl
from railmbs.core.observers import builtin_observer_types


@hookimpl
def railmbs_force_elements():
    types = builtin_force_element_types()
    types.pop("gravity")  # the engine's own (railmbs.core.essentials)
    return types


@hookimpl
def railmbs_observers():
    return builtin_observer_types()
