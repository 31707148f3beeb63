"""The example scripts of examples/python run (shortened)."""

import os
import pathlib
import subprocess
import sys

import fleetform

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def run_example(name, *args, cwd):
    env = dict(os.environ)
    package_root = str(pathlib.Path(fleetform.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
    env["MPLBACKEND"] = "Agg"
    return subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=cwd, env=env,
                          check=True, stdout=subprocess.PIPE, text=True).stdout


def test_nn_vs_pd_writes_its_figure(tmp_path):
    out = run_example("nn_vs_pd.py", "--duration", "4", "-o", str(tmp_path / "f.png"),
                      cwd=tmp_path)
    assert "nn_velocity" in out and "pd" in out
    assert (tmp_path / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_python_pd_follower(tmp_path):
    out = run_example("python_pd_follower.py", "--duration", "4", cwd=tmp_path)
    assert "python_pd" in out and "400 Python controller calls" in out
    assert list(tmp_path.iterdir()) == []  # writes nothing
