"""Plugin system: discovery, throw-away plugins, duplicates, misspelled hooks, blocking, CLI."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import types

import pytest

import railmbs
from railmbs.core import registry as reg_mod
from railmbs.core.errors import InputError, PluginError


def test_builtin_plugins_are_entry_points():
    from importlib.metadata import entry_points

    names = {ep.name for ep in entry_points(group="railmbs")}
    assert {"builtin_elements", "demo"} <= names
    r = railmbs.registry()
    assert r.owner("body_types", "rigid") == "core"
    assert r.owner("force_elements", "gravity") == "core"
    assert r.owner("force_elements", "spring_damper") == "builtin_elements"


def test_registry_mappings_are_read_only():
    r = railmbs.registry()
    with pytest.raises(TypeError):
        r.force_elements["x"] = object()  # type: ignore[index]


def test_throwaway_plugin_is_found_and_removed():
    mod = types.ModuleType("throwaway_plugin")

    @railmbs.hookimpl
    def railmbs_wear_laws():
        return {"throwaway-law": object}

    mod.railmbs_wear_laws = railmbs_wear_laws
    railmbs.register_plugin(mod, name="throwaway")
    try:
        r = railmbs.registry()
        assert r.wear_laws["throwaway-law"] is object
        assert r.owner("wear_laws", "throwaway-law") == "throwaway"
        assert "throwaway" in [p.name for p in r.plugins]
    finally:
        railmbs.unregister_plugin("throwaway")
    assert "throwaway-law" not in railmbs.registry().wear_laws


def test_duplicate_name_names_both_plugins():
    mod = types.ModuleType("dup_plugin")

    @railmbs.hookimpl
    def railmbs_force_elements():
        return {"spring_damper": object()}

    mod.railmbs_force_elements = railmbs_force_elements
    railmbs.register_plugin(mod, name="dup")
    try:
        with pytest.raises(PluginError) as exc:
            railmbs.registry()
        msg = str(exc.value)
        assert "spring_damper" in msg and "builtin_elements" in msg and "dup" in msg
    finally:
        railmbs.unregister_plugin("dup")
    railmbs.registry()


def test_misspelled_hook_is_reported():
    mod = types.ModuleType("typo_plugin")

    @railmbs.hookimpl
    def railmbs_wearlaws():  # missing underscore
        return {}

    mod.railmbs_wearlaws = railmbs_wearlaws
    with pytest.raises(PluginError, match="railmbs_wearlaws"):
        railmbs.register_plugin(mod, name="typo")
    assert "typo" not in [p.name for p in railmbs.registry().plugins]


def test_unknown_names_list_choices():
    with pytest.raises(InputError, match="valid choices: .*spring_damper"):
        railmbs.registry().get("force_elements", "sprng_damper")


def _cli(*args, env=None):
    return subprocess.run(
        [sys.executable, "-m", "railmbs.cli", *args],
        capture_output=True,
        text=True,
        env={**os.environ, **(env or {})},
        timeout=300,
    )


def test_cli_plugins_json_shape():
    out = _cli("plugins", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    entry = {p["name"]: p for p in data["plugins"]}
    assert "rigid" in entry["core"]["provides"]["body_types"]
    assert "spring_damper" in entry["builtin_elements"]["provides"]["force_elements"]
    for p in data["plugins"]:
        assert set(p) >= {"name", "version", "provides"}


def test_disable_plugins_env_blocks_by_name():
    out = _cli("plugins", "--json", env={"RAILMBS_DISABLE_PLUGINS": "demo"})
    assert out.returncode == 0, out.stderr
    names = [p["name"] for p in json.loads(out.stdout)["plugins"]]
    assert "demo" not in names and "builtin_elements" in names


def test_the_engine_keeps_rigid_bodies_and_gravity():
    out = _cli("plugins", "--json", env={"RAILMBS_DISABLE_PLUGINS": "builtin_elements"})
    assert out.returncode == 0, out.stderr
    entry = {p["name"]: p for p in json.loads(out.stdout)["plugins"]}
    assert "builtin_elements" not in entry
    assert entry["core"]["provides"] == {"body_types": ["rigid"], "force_elements": ["gravity"]}
    out = _cli("plugins", "--json", env={"RAILMBS_DISABLE_PLUGINS": "core"})
    assert out.returncode != 0
    assert "cannot be disabled" in out.stderr and "\n" not in out.stderr.strip()


def test_fresh_registry_after_reset():
    reg_mod.reset()
    assert "rigid" in railmbs.registry().body_types
