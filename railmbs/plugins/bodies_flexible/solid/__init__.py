"""Solid (3-D) FE of wheelsets (one module group of ``bodies_flexible``; needs scikit-fem,
the optional extra ``railmbs[solid]``).

:mod:`.solid_geometry` (the wheelset cross-section), :mod:`.solid_mesh` (revolved hexahedra),
:mod:`.solid_fe` (element matrices with scikit-fem), :mod:`.solid_modes`, :mod:`.solid_sid`
(SID of a solid model), :mod:`.solid_wheelset`, :mod:`.solid_calculix` (CalculiX export),
:mod:`.fe_import` (modal data of external FE codes) and the ``railmbs solid-*`` commands
(:mod:`.solid_cli`).
"""


def require_scikit_fem(where: str) -> None:
    """Raise :class:`railmbs.InputError` naming ``where`` when scikit-fem is not installed."""
    try:
        import skfem  # noqa: F401
    except ImportError:
        from railmbs.core.errors import InputError

        raise InputError(
            f"{where}: the solid FE needs scikit-fem; install it with pip install 'railmbs[solid]'"
        ) from None
