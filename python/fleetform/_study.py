"""Studies: many runs of one scenario over parameter values and seeds (``fleetform sweep``)."""

from __future__ import annotations

import csv
import os
import shutil
import tempfile
import typing
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _fleetform

StudyLike = Union[str, "os.PathLike[str]", typing.Mapping[str, Any]]


def sweep(study: StudyLike, jobs: int = 0,
          output_dir: Optional[Union[str, "os.PathLike[str]"]] = None, *,
          resume: bool = False, frame: bool = True) -> Any:
    """Runs a study and returns its results.csv: one row per run.

    ``study`` is a study file, a built-in study name (``fleetform.builtin_studies()``) or a dict
    with the keys of a study file (docs/studies.md)::

        df = fleetform.sweep("nn-vs-pd", jobs=2)
        df.groupby(["control.dynamic.type", "robot.mass"])["tracking.rms_m"].mean()

    The runs go on ``jobs`` threads (0: every core) with the GIL released; the results do not
    depend on ``jobs``. With ``output_dir`` the study's files (study.yaml, results.csv,
    summary.csv, summary.json; no figures) are kept there and ``resume=True`` finishes an
    interrupted study; without it they go to a temporary folder that is removed.

    Returns a pandas DataFrame (columns: run, seed, the parameter key paths, status (a
    :class:`fleetform.RunStatus`: ok, diverged, failed, stopped), message,
    the metrics flattened with dots, wall_time_s), or a dict of NumPy arrays when pandas is not
    installed or ``frame=False``. ``df.attrs`` holds the study's name, counts and output_dir.
    Raises ScenarioError for an invalid study (every problem, placed in the study file), and
    KeyboardInterrupt on Ctrl-C, after the finished runs are written.
    """
    temporary = output_dir is None
    if output_dir is None:
        folder = tempfile.mkdtemp(prefix="fleetform-sweep-")
    elif isinstance(output_dir, (str, os.PathLike)):
        folder = os.fspath(output_dir)
    else:
        raise TypeError("sweep: output_dir must be a path (str or os.PathLike) or None, got "
                        f"{output_dir!r} ({type(output_dir).__name__})")
    try:
        info = _fleetform._sweep(study, folder, jobs, resume)
        results = os.path.join(folder, "results.csv")
        table = _read_results(results, frame)
    finally:
        if temporary:
            shutil.rmtree(folder, ignore_errors=True)
    if temporary:
        info["output_dir"] = None
    if hasattr(table, "attrs"):
        table.attrs.update(info)
    return table


def _run_statuses(cells: Any) -> np.ndarray:
    """results.csv's status column as RunStatus members (a str enum: == "ok" still holds)."""
    return np.array([_fleetform.RunStatus(str(c)) for c in cells], dtype=object)


def _read_results(path: str, frame: bool) -> Any:
    if frame:
        try:
            import pandas  # type: ignore[import]  # (Debian's pandas has no stubs)
        except ImportError:
            pandas = None
        if pandas is not None:
            # Parameter values and messages stay text where they are not numbers.
            table = pandas.read_csv(path, keep_default_na=False, na_values=[""])
            table["status"] = _run_statuses(table["status"])
            return table
    arrays = _read_csv_arrays(path)
    arrays["status"] = _run_statuses(arrays["status"])
    return arrays


def _read_csv_arrays(path: str) -> Dict[str, np.ndarray]:
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    out: Dict[str, np.ndarray] = {}
    for c, name in enumerate(header):
        cells = [r[c] if c < len(r) else "" for r in rows]
        out[name] = _column(cells)
    return out


def _column(cells: list) -> np.ndarray:
    try:
        ints = [int(x) for x in cells]
        return np.array(ints, dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(x) if x != "" else np.nan for x in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=str)
