"""Shared fixtures: the `fleetform` program of the same build (for the parity tests)."""

import os
import pathlib
import shutil
import subprocess

import pytest

import fleetform


def _find_cli():
    env = os.environ.get("FLEETFORM_CLI")
    if env:
        return pathlib.Path(env)
    # <build>/python/fleetform/__init__.py -> <build>/fleetform
    candidate = pathlib.Path(fleetform.__file__).resolve().parents[2] / "fleetform"
    if candidate.is_file() and os.access(candidate, os.X_OK):
        return candidate
    found = shutil.which("fleetform")
    return pathlib.Path(found) if found else None


@pytest.fixture(scope="session")
def cli():
    """Runs `fleetform run NAME --duration D -q --no-figures -o DIR`; returns DIR."""
    path = _find_cli()
    if path is None:
        pytest.skip("the fleetform program is not built next to the package (set FLEETFORM_CLI)")

    def run(name, out_dir, duration=5.0, seed=None):
        args = [str(path), "run", name, "--duration", repr(float(duration)), "-q",
                "--no-figures", "-o", str(out_dir)]
        if seed is not None:
            args += ["--seed", str(seed)]
        subprocess.run(args, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        return pathlib.Path(out_dir)

    return run


def short(name, duration=5.0):
    """A built-in scenario with a shorter duration."""
    sc = fleetform.load(name)
    sc["duration"] = float(duration)
    return sc
