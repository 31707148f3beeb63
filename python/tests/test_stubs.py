"""The type stubs (.pyi) describe the module as it is: mypy's stubtest finds no mismatch."""

import os
import pathlib
import subprocess
import sys

import pytest

import fleetform


def test_stubs_match_the_module(tmp_path):
    try:
        import mypy.stubtest  # noqa: F401
    except ImportError:
        pytest.skip("mypy is not installed (Debian: python3-mypy, in scripts/setup.sh)")
    package_dir = pathlib.Path(fleetform.__file__).resolve().parent
    env = dict(os.environ)
    # stubtest imports the package and has mypy read its stubs; both from where it was built.
    env["PYTHONPATH"] = os.pathsep.join([str(package_dir.parent), env.get("PYTHONPATH", "")])
    env["MYPYPATH"] = str(package_dir.parent)
    config = tmp_path / "mypy.ini"
    config.write_text("[mypy]\n")  # none of the user's settings
    # The package and every module under it: _fleetform (its .pyi), _helpers, _study.
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "--concise", "--mypy-config-file", str(config),
         "fleetform"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
