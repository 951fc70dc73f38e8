"""``passym bench walker --json``: the fields, and the two routes agree (speed is not tested)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from passym.cli.main import app


def test_bench_walker_json_fields_and_agreement() -> None:
    r = CliRunner().invoke(app, ["bench", "walker", "--seconds", "0.05", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    for key in (
        "kernel_steps_per_s",
        "kernel_steps_per_s_2cores",
        "solve_ivp_steps_per_s",
        "ratio",
        "rtol",
        "max_error_vs_reference",
        "c_reference_steps_per_s",
        "ratio_to_c",
    ):
        assert key in data
    if data["c_reference_steps_per_s"] is None:  # no gcc or no reference source here
        assert data["c_reference_skipped"] and data["ratio_to_c"] is None
    else:
        assert data["ratio_to_c"] == data["kernel_steps_per_s"] / data["c_reference_steps_per_s"]
    assert data["rtol"] == 1e-9
    # the compiled kernel and solve_ivp step the same walker with the same rule at rtol 1e-9
    assert data["max_error_vs_reference"] < 1e-9


@pytest.mark.slow
def test_bench_search_json_fields_and_identical_datasets() -> None:
    r = CliRunner().invoke(
        app,
        [
            *("bench", "search", "--budget", "32", "--chunk-size", "16", "--workers", "1"),
            *("--repeats", "2", "--json"),
        ],
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert set(data["runs"]) == {"in-process", "dask-1"}
    for run in data["runs"].values():  # the figures are those of the median (lower) run
        assert len(run["seconds_runs"]) == 2
        assert run["seconds"] == min(run["seconds_runs"])
    assert data["identical_datasets"] == {"in-process": True, "dask-1": True}
    assert 0.0 < data["kernel_fraction"] < 1.0
    assert sum(data["statuses"].values()) == 32
    if data["c_reference_steps_per_s"] is not None:
        assert data["goal_ratio"] == pytest.approx(
            data["candidates_per_s"] * 60 / data["c_reference_steps_per_s"]
        )


def test_bench_walker_kneed_json_fields_and_agreement() -> None:
    r = CliRunner().invoke(
        app, ["bench", "walker", "--model", "kneed", "--seconds", "0.05", "--json"]
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert data["model"] == "kneed" and data["rtol"] == 1e-9
    for key in (
        "kernel_steps_per_s",
        "solve_ivp_steps_per_s",
        "ratio",
        "python_orchestrated_steps_per_s",
    ):
        assert data[key] > 0
    # the compiled kneed walk and the solve_ivp route: same walker, same rule, rtol 1e-9
    assert data["max_error_vs_reference"] < 1e-9
    assert data["max_knee_strike_time_difference_s"] < 1e-9


def test_bench_walker_unknown_model_is_a_one_line_error() -> None:
    r = CliRunner().invoke(app, ["bench", "walker", "--model", "hopper"])
    assert r.exit_code == 2 and "--model" in r.output


@pytest.mark.parametrize("model", ["compass", "kneed"])
def test_bench_walker_round_feet_json_fields_and_agreement(model: str) -> None:
    r = CliRunner().invoke(
        app, ["bench", "walker", "--model", model, "--feet", "round", "--seconds", "0.05", "--json"]
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert data["model"] == model and data["feet"] == "round" and data["rtol"] == 1e-9
    for key in ("kernel_steps_per_s", "solve_ivp_steps_per_s", "ratio", "python_route_steps_per_s"):
        assert data[key] > 0
    # compiled vs solve_ivp: two integrator codes, same rule, rtol 1e-9
    assert data["max_error_vs_reference"] < 1e-9
    # compiled vs the library's Python route: the same integrator, rounding only
    assert data["max_error_vs_python_route"] <= 1e-12


def test_bench_walker_unknown_feet_is_a_one_line_error() -> None:
    r = CliRunner().invoke(app, ["bench", "walker", "--feet", "square"])
    assert r.exit_code == 2 and "--feet" in r.output
