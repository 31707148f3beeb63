"""The version comes from CMake's project(... VERSION ...), everywhere it is shown."""

import pathlib
import re
import subprocess

import pytest

import fleetform as ff
from conftest import _find_cli

CMAKELISTS = pathlib.Path(__file__).resolve().parents[2] / "CMakeLists.txt"


def project_version():
    match = re.search(r"project\(fleetform\s+VERSION\s+([0-9.]+)", CMAKELISTS.read_text())
    assert match, "no project(fleetform VERSION ...) in CMakeLists.txt"
    return match.group(1)


def test_python_version_is_the_project_version():
    assert ff.__version__ == project_version()
    assert ff._fleetform.__version__ == ff.__version__


def test_cli_version_is_the_project_version():
    cli = _find_cli()
    if cli is None:
        pytest.skip("the fleetform program is not built next to the package (set FLEETFORM_CLI)")
    out = subprocess.run([str(cli), "--version"], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == "fleetform " + project_version()


def test_no_other_hard_coded_version():
    # Only CMakeLists.txt writes the number: the sources take it from there.
    version = project_version()
    root = CMAKELISTS.parent
    pattern = re.compile(r"[\"' ]" + re.escape(version) + r"[\"']")
    found = []
    for folder in ("apps", "src", "include", "python/src", "python/fleetform"):
        for path in (root / folder).rglob("*"):
            if path.suffix in {".cpp", ".hpp", ".h", ".py", ".pyi"} and pattern.search(
                    path.read_text(errors="replace")):
                found.append(str(path.relative_to(root)))
    assert found == []
