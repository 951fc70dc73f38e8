"""The public face of passym.chains: the issue's snippet, every exported name, lazy loading."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import passym as ps
import passym.chains

ROOT = Path(__file__).resolve().parents[1]

SNIPPET = """
import passym as ps
chain = ps.chains.load_chain("examples/chains/table3_3_system2.toml")
kmc = ps.chains.kmc_values(chain)                      # dict, SI
twin = ps.chains.design_matched(chain, 2, count=1).designs[0].chain
ps.chains.compare_chains(chain, twin).matched          # True
traj = ps.chains.simulate(chain, [1.2, 0.0], duration=5.0, rate=50.0)
"""


def test_the_issue_snippet_runs_as_written_from_the_repo_root() -> None:
    check = (
        "\nassert isinstance(kmc, dict) and kmc['M2,2'] > 0"
        "\nassert ps.chains.compare_chains(chain, twin).matched is True"
        "\nassert traj.theta.shape == (251, 2) and traj.ok"
        "\nprint('ok')"
    )
    out = subprocess.run(
        [sys.executable, "-c", SNIPPET + check],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("ok")


def test_every_exported_name_resolves() -> None:
    assert len(passym.chains.__all__) > 40
    for name in passym.chains.__all__:
        assert getattr(passym.chains, name) is not None, name


def test_the_docstring_promises_exactly_the_exports() -> None:
    doc = passym.chains.__doc__ or ""
    promised = set(re.findall(r":(?:func|class):`(\w+)`|``([A-Z_]+)``", doc))
    names = {a or b for a, b in promised}
    assert names == set(passym.chains.__all__)


def test_importing_the_package_loads_no_compiled_kernel() -> None:
    code = "import passym.chains, sys; print('numba' in sys.modules, 'scipy' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    assert out.stdout.split() == ["False", "False"]


def test_bundled_example_path_loads() -> None:
    chain = ps.chains.load_chain(ps.examples.path("chains/table3_3_system2.toml"))
    assert chain.n == 2


def test_results_have_dicts_frames_and_short_reprs() -> None:
    chain = ps.chains.load_chain(ps.examples.path("chains/table3_3_system2.toml"))
    traj = ps.chains.simulate(chain, [1.2, 0.0], duration=1.0, rate=10.0)
    assert traj.status == ps.chains.SimulationStatus.OK == "ok"
    frame = traj.to_frame()
    assert list(frame.columns) == [
        "t_s",
        "theta1_rad",
        "theta2_rad",
        "omega1_rad_s",
        "omega2_rad_s",
        "energy_J",
    ]
    assert np.array_equal(frame["theta2_rad"].to_numpy(), traj.theta[:, 1])
    assert len(repr(traj)) < 200 and repr(traj).startswith("Trajectory(status=ok")
    cmp = ps.chains.compare_chains(chain, chain)
    assert cmp.to_dict()["matched"] is True and "Comparison(" in repr(cmp)
    summary = ps.chains.kmc_summary(chain)
    assert summary.to_dict()["independent"] == 5


@pytest.mark.parametrize("status", ["ok", "partial", "infeasible"])
def test_design_statuses_equal_their_strings(status: str) -> None:
    assert ps.chains.DesignStatus(status) == status


def test_the_table_3_3_typo_is_m11() -> None:
    tables = {t.key: t for t in ps.chains.load_printed_tables()}
    t33 = tables["table3_3"]
    diag = ps.chains.typo_diagnosis(t33.systems[0], t33.kmc)
    fix = diag.fixes[0]
    assert (fix.parameter, fix.printed, round(fix.value, 1)) == ("m11", 5.0, 35.0)
    corrected = diag.corrected(t33.systems[0])
    assert corrected is not None and corrected.links[0].masses[0].mass == pytest.approx(0.035)
    assert diag.to_dict()["fixes"][0]["unit"] == "g"


def test_tabular_results_give_frames() -> None:
    chain = ps.chains.load_chain(ps.examples.path("chains/table3_3_system2.toml"))
    cmp = ps.chains.compare_chains(chain, chain)
    frame = cmp.to_frame()
    assert list(frame["name"]) == [r.name for r in cmp.rows]
    assert frame["rel_diff"].max() == cmp.max_rel_diff
    result = ps.chains.design_matched(chain, 2, count=1)
    assert result.status == ps.chains.DesignStatus.OK
    assert result.to_frame()["max_residual"].iloc[0] == result.designs[0].max_residual
    assert "designs" in result.to_dict() and repr(result).startswith("DesignResult(status=ok")
