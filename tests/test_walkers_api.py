"""The public face of passym.walkers: the stub's names resolve, the package imports no numba
by itself, and the notebook snippet runs as written."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import passym.walkers as pw


def test_every_exported_name_resolves() -> None:
    missing = [name for name in pw.__all__ if getattr(pw, name, None) is None]
    assert missing == []
    assert {"walk", "find_cycles", "sweep", "basin", "load_walker", "compare_walkers"} <= set(
        pw.__all__
    )


def test_functions_named_like_their_modules_stay_functions() -> None:
    import passym.walkers.basin  # noqa: F401 - importing the module must not shadow the function
    import passym.walkers.sweep  # noqa: F401

    assert callable(pw.sweep) and callable(pw.basin) and callable(pw.symmetrize)


def test_import_loads_no_numba() -> None:
    code = "import passym.walkers, sys; print('numba' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    assert out.stdout.strip() == "False"


def test_the_snippet_runs_as_written(monkeypatch) -> None:
    import passym as ps

    monkeypatch.chdir(Path(__file__).resolve().parents[1])  # the snippet's relative path

    walker = ps.walkers.load_walker("examples/walkers/classic.toml")
    cycles = ps.walkers.find_cycles(walker)  # stable and unstable gaits
    walk = ps.walkers.walk(walker, steps=10)  # starts on its stable gait by default
    assert [c.stable for c in cycles.cycles] == [True, False]
    assert list(cycles.to_frame()["stable"]) == [True, False]
    assert cycles.status == ps.walkers.CycleStatus.FOUND
    assert repr(cycles).startswith("CycleSearch(status=found") and len(repr(cycles)) < 300
    assert walk.start is not None and walk.start.source == "limit cycle"
    assert walk.status == ps.walkers.WalkStatus.COMPLETED == "completed"
    assert len(walk.to_frame()) == 10
    # the stable gait: its steps repeat (Goswami et al. 1998: 0.535 m)
    assert walk.steps[-1].length == pytest.approx(0.535, abs=1e-3)
    assert walk.to_dict()["steps"][0]["length"] == walk.steps[0].length
