"""The chapter-4 study pipeline: manifest checks, mirroring, eq. 3.29, ANOVA finds a known
effect and not a null one, outputs and figures, CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from passym.cli.main import app
from passym.core.errors import InputError
from passym.core.symmetry import asymmetry as core_asymmetry
from passym.gait.protocol import plan_frame, session_plan
from passym.gait.study import outcomes_from_trial, read_manifest, run_study, to_dominance
from passym.plots.study import write_figures

runner = CliRunner()

#: True step-length asymmetry (%) per leg-length level; weight has no effect on it.
LEG_EFFECT = {"none": 0.0, "small": 4.0, "large": 9.0}
#: True step-time asymmetry (%) per weight level.
WEIGHT_EFFECT = {"none": 0.0, "small": -2.0, "large": -5.0}


def _pair(mean: float, asym_pct: float) -> tuple[float, float]:
    """(non-dominant, dominant) with eq. 3.29 asymmetry exactly ``asym_pct``."""
    return mean * (1 + asym_pct / 200), mean * (1 - asym_pct / 200)


def write_summary_study(folder, seed: int = 1, subjects: int = 3, left_dominant=(3,)):
    """A Table 4.1 study of trial summary CSVs with known effects; returns the manifest."""
    rng = np.random.default_rng(seed)
    plan = plan_frame(session_plan(subjects, seed))
    offsets = rng.normal(0, 1.0, subjects + 1)
    files, sides, masses = [], [], []
    for rec in plan.itertuples():
        side = "left" if rec.subject in left_dominant else "right"
        sl = _pair(0.65, LEG_EFFECT[rec.leg_length] + offsets[rec.subject] + rng.normal(0, 1.0))
        st = _pair(0.55, WEIGHT_EFFECT[rec.weight] + rng.normal(0, 1.0))
        forces = {
            m: _pair(base, rng.normal(0, 3.0))
            for m, base in (("vertical", 820.0), ("push_off", 180.0), ("braking", 160.0))
        }
        values = {"step_length": sl, "step_time": st, **forces}
        lines = ["measure,left,right,unit"]
        for m, (nd, d) in values.items():
            left, right = (nd, d) if side == "right" else (d, nd)  # left-dominant: mirrored
            unit = {"step_length": "m", "step_time": "s"}.get(m, "N")
            lines.append(f"{m},{float(left)!r},{float(right)!r},{unit}")
        name = f"s{rec.subject}_session{rec.session:02d}.csv"
        (folder / name).write_text("\n".join(lines) + "\n")
        files.append(name)
        sides.append(side)
        masses.append(f"{70 + 5 * rec.subject} kg")
    manifest = plan.assign(file=files, dominant_side=sides, body_mass=masses)
    path = folder / "manifest.csv"
    manifest.to_csv(path, index=False)
    return path


@pytest.fixture(scope="module")
def summary_study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("study")
    manifest = write_summary_study(folder)
    return manifest, run_study(manifest, folder / "out", figures=write_figures)


# ----------------------------------------------------------------------------- pieces


def asymmetry(nondominant: float, dominant: float) -> float:
    """The study's eq. 3.29, as :func:`passym.gait.study.tabulate` calls it."""
    return core_asymmetry(nondominant, dominant, percent=True, zero_when_equal=False)


def test_asymmetry_is_eq_3_29_in_percent() -> None:
    # (L − R) / ((L + R) 0.5): L = 0.66, R = 0.60 -> 0.06 / 0.63
    assert asymmetry(0.66, 0.60) == pytest.approx(100 * 0.06 / 0.63, rel=1e-12)
    assert asymmetry(1.0, 1.0) == 0.0
    assert math.isnan(asymmetry(0.0, 0.0))


def test_left_dominant_subjects_are_mirrored() -> None:
    raw = {"step_length_left": 0.7, "step_length_right": 0.6, "note": "x"}
    assert to_dominance(raw, "right") == {
        "step_length_nondominant": 0.7,
        "step_length_dominant": 0.6,
        "note": "x",
    }
    assert to_dominance(raw, "left") == {
        "step_length_nondominant": 0.6,
        "step_length_dominant": 0.7,
        "note": "x",
    }


def test_trial_summary_units_are_converted(tmp_path) -> None:
    p = tmp_path / "t.csv"
    p.write_text(
        "measure,left,right,unit\nstep_length,66,60,cm\nstep_time,550,560,ms\n"
        "vertical,800,810,N\npush_off,0.18,0.17,kN\nbraking,-150,-160,N\n"
    )
    out = outcomes_from_trial(p, 80.0, "right")
    assert out["step_length_nondominant"] == pytest.approx(0.66)
    assert out["step_time_dominant"] == pytest.approx(0.56)
    assert out["push_off_nondominant"] == pytest.approx(180.0)
    assert out["braking_dominant"] == pytest.approx(160.0)  # magnitudes
    p.write_text("measure,left,right,unit\nstep_length,66,60,kg\n")
    with pytest.raises(InputError, match="row 1, column unit"):
        outcomes_from_trial(p, 80.0, "right")


# ----------------------------------------------------------------------------- manifest


def _manifest(tmp_path, **changes):
    (tmp_path / "t.csv").write_text("measure,left,right,unit\n")
    rows = [
        {
            "subject": "A",
            "session": 1,
            "leg_length": "none",
            "weight": "none",
            "distraction": "none",
            "file": "t.csv",
            "dominant_side": "right",
            "body_mass": "80 kg",
        },
        {
            "subject": "A",
            "session": 2,
            "leg_length": "27 mm",
            "weight": "4.6 kg",
            "distraction": "yes",
            "file": "t.csv",
            "dominant_side": "R",
            "body_mass": "80",
        },
    ]
    for key, value in changes.items():
        rows[1][key] = value
    frame = pd.DataFrame(rows)
    if changes.get("drop"):
        frame = frame.drop(columns=[changes["drop"]])
    path = tmp_path / "m.csv"
    frame.to_csv(path, index=False)
    return path


def test_manifest_levels_from_quantities(tmp_path) -> None:
    rows = read_manifest(_manifest(tmp_path))
    assert (rows[1].leg_length, rows[1].weight, rows[1].distraction) == (
        "small",
        "large",
        "included",
    )
    assert rows[1].body_mass == 80.0 and rows[1].file == tmp_path / "t.csv"


@pytest.mark.parametrize(
    "changes, where",
    [
        ({"leg_length": "medium"}, "row 2, column leg_length"),
        ({"leg_length": "4 cm"}, "row 2, column leg_length"),
        ({"weight": "2.3 m"}, "row 2, column weight"),
        ({"distraction": "maybe"}, "row 2, column distraction"),
        ({"file": "missing.c3d"}, "row 2, column file"),
        ({"session": 1}, "row 2, column session"),
        ({"session": "two"}, "row 2, column session"),
        ({"dominant_side": "left"}, "row 2, column dominant_side"),
        ({"body_mass": "81 kg"}, "row 2, column body_mass"),
        ({"body_mass": "-3 kg"}, "row 2, column body_mass"),
        ({"drop": "weight"}, "m.csv: weight: required column"),
    ],
)
def test_manifest_errors_name_row_and_column(tmp_path, changes, where) -> None:
    with pytest.raises(InputError) as exc:
        read_manifest(_manifest(tmp_path, **changes))
    assert where in str(exc.value) and "\n" not in str(exc.value)


def test_manifest_combination_must_match_table_4_1(tmp_path) -> None:
    path = _manifest(tmp_path)
    frame = pd.read_csv(path).assign(combination=[1, 3])
    frame.to_csv(path, index=False)
    with pytest.raises(
        InputError, match="row 2, column combination: combination 3 is none/small/none"
    ):
        read_manifest(path)


# ----------------------------------------------------------------------------- the study


def test_anova_finds_the_leg_length_effect_and_not_weight(summary_study) -> None:
    _, result = summary_study
    sl = result.anovas["step_length_asym"]
    assert [r.source for r in sl.rows] == [
        "leg_length",
        "weight",
        "distraction",
        "subject",
        "Error",
        "Total",
    ]
    # appendix C's layout for 3 subjects x 14 sessions: 2, 2, 1, 2 and 42 − 1 − 7 error d.f.
    assert [r.df for r in sl.rows] == [2, 2, 1, 2, 34, 41]
    assert sl.row("leg_length").p < 0.01
    assert sl.row("weight").p > 0.05
    st = result.anovas["step_time_asym"]
    assert st.row("weight").p < 0.01 and st.row("leg_length").p > 0.05
    # post hoc: none vs large leg length differs, by about the built-in 9 %
    ph = {p.factors: p for p in result.posthocs["step_length_asym"]}[("leg_length",)]
    comp = {(c.group1, c.group2): c for c in ph.comparisons}[("none", "large")]
    assert comp.p < 0.01 and comp.diff == pytest.approx(-9.0, abs=2.0)


def test_mirroring_makes_the_left_dominant_subject_agree(summary_study) -> None:
    _, result = summary_study
    t = result.outcomes
    large = t[(t.leg_length == "large") & (t.distraction == "none")]
    by_subject = large.groupby("subject").step_length_asym.mean()
    assert (by_subject > 4).all()  # positive for the mirrored subject 3 as for 1 and 2
    assert t[t.subject == 3].mirrored.all() and not t[t.subject == 1].mirrored.any()


def test_outputs_written(summary_study) -> None:
    manifest, result = summary_study
    out = manifest.parent / "out"
    names = {p.name for p in result.files}
    assert {
        "outcomes.csv",
        "anova.txt",
        "summary.json",
        "anova_step_length_asym.csv",
        "posthoc_braking_asym.csv",
        "combinations.png",
        "distraction.png",
        "leg_weight_3d.png",
    } <= names
    assert all((out / n).exists() for n in names)
    table = pd.read_csv(out / "outcomes.csv")
    assert len(table) == 42 and {"step_length_asym", "braking_diff", "combination"} <= set(table)
    assert "Constrained (Type III) sums of squares." in (out / "anova.txt").read_text()
    head = pd.read_csv(out / "anova_vertical_asym.csv").columns.tolist()
    assert head == ["Source", "Sum Sq.", "d.f.", "Mean Sq.", "F", "Prob>F"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["sessions"] == 42 and summary["subjects"] == 3
    assert (out / "combinations.png").read_bytes()[:4] == b"\x89PNG"


def test_appendix_c_degrees_of_freedom_for_ten_subjects() -> None:
    """Appendix C: 10 subjects x 14 sessions give d.f. 2, 2, 1, 9, Error 125, Total 139."""
    from passym.gait.study import analyse

    rng = np.random.default_rng(0)
    table = plan_frame(session_plan(10, 1))
    for col in ("step_length", "step_time", "vertical", "push_off", "braking"):
        table[f"{col}_asym"] = rng.normal(size=len(table))
    anovas, _, used, notes = analyse(table, posthoc_factors=())
    assert used == ("leg_length", "weight", "distraction", "subject") and not notes
    for a in anovas.values():
        assert [r.df for r in a.rows] == [2, 2, 1, 9, 125, 139]


def test_a_refused_trial_names_its_manifest_row(tmp_path) -> None:
    manifest = write_summary_study(tmp_path, seed=2, subjects=1, left_dominant=())
    (tmp_path / "s1_session05.csv").write_text("measure,left,right,unit\nstep_length,a,1,m\n")
    with pytest.raises(InputError, match=r"manifest.csv: row 5, column file: .*s1_session05"):
        run_study(manifest, tmp_path / "o")


def test_cli_study_json(tmp_path) -> None:
    manifest = write_summary_study(tmp_path, seed=4, subjects=2, left_dominant=())
    res = runner.invoke(
        app,
        ["gait", "study", str(manifest), "--out", str(tmp_path / "o"), "--no-figures", "--json"],
    )
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert data["sessions"] == 28
    assert data["anova"]["step_length_asym"]["table"][0]["source"] == "leg_length"
    text = runner.invoke(
        app, ["gait", "study", str(manifest), "--out", str(tmp_path / "o"), "--no-figures"]
    )
    assert text.exit_code == 0 and "step length" in text.output
    bad = runner.invoke(
        app, ["gait", "study", str(tmp_path / "nope.csv"), "--out", str(tmp_path / "o")]
    )
    assert bad.exit_code == 2 and "no such file" in bad.output


# ----------------------------------------------------------------------------- with C3D


def write_c3d_study(folder, seed: int = 7, subjects: int = 3, left_dominant=(2,)):
    """3 subjects x 14 Table 4.1 sessions of synthetic treadmill C3D trials (4 s each) whose
    step-length asymmetry follows :data:`LEG_EFFECT` and step-time asymmetry
    :data:`WEIGHT_EFFECT`, with subject offsets and per-step variability."""
    from passym.gait.synthetic import TrialTruth, write_synthetic_trial

    rng = np.random.default_rng(seed)
    plan = plan_frame(session_plan(subjects, seed))
    offsets = rng.normal(0, 1.0, subjects + 1)
    files, sides = [], []
    for rec in plan.itertuples():
        side = "left" if rec.subject in left_dominant else "right"
        sl = _pair(0.65, LEG_EFFECT[rec.leg_length] + offsets[rec.subject] + rng.normal(0, 1.0))
        st = _pair(0.55, WEIGHT_EFFECT[rec.weight] + rng.normal(0, 1.0))
        pv = _pair(850.0, rng.normal(0, 2.0))

        def lr(pair, side=side):  # (non-dominant, dominant) -> (left, right)
            return pair if side == "right" else pair[::-1]

        truth = TrialTruth(
            step_length=lr(sl),
            step_time=lr(st),
            peak_vertical=lr(pv),
            duration=4.0,
            point_rate=100.0,
            analog_rate=500.0,
            step_variability=0.01,
            body_mass=75.0,
        )
        name = f"s{rec.subject}_{rec.session:02d}.c3d"
        write_synthetic_trial(folder / name, truth, rng)
        files.append(name)
        sides.append(side)
    manifest = plan.assign(file=files, dominant_side=sides, body_mass="75 kg")
    path = folder / "manifest.csv"
    manifest.to_csv(path, index=False)
    return path


def test_synthetic_c3d_study(tmp_path) -> None:
    """The whole pipeline on C3D files: trial analysis, mirroring, ANOVA, figures."""
    pytest.importorskip("passym.gait.trial")
    pytest.importorskip("passym.gait.synthetic")
    manifest = write_c3d_study(tmp_path)
    result = run_study(manifest, tmp_path / "out", window="all")
    sl = result.anovas["step_length_asym"]
    assert [r.df for r in sl.rows] == [2, 2, 1, 2, 34, 41]
    assert sl.row("leg_length").p < 0.01  # the built-in effect is found
    assert sl.row("weight").p > 0.05  # weight has no effect on step length here
    assert result.anovas["step_time_asym"].row("weight").p < 0.01
    t = result.outcomes
    large = t[(t.leg_length == "large") & (t.distraction == "none")]
    assert (large.groupby("subject").step_length_asym.mean() > 4).all()  # mirrored subject 2
    # Fig 4.8 from the trials' stance curves (the other figures are drawn in test_outputs)
    from passym.plots.chains import to_png
    from passym.plots.study import force_curves

    assert len(result.curves) == 42 and result.curves[0]["dominant"].shape == (101,)
    fig = force_curves(result.outcomes, result.curves)
    assert len(fig.axes[0].lines) == 13  # one line per distinct setting of Table 4.1
    assert to_png(fig, dpi=40)[:4] == b"\x89PNG"


REAL_TREADMILL = "/work/shared/data/gait/gaitalytics_treadmill_no_events.c3d"


def test_c3d_rows_use_the_trial_analysis(tmp_path) -> None:
    """A real split-belt treadmill trial (shared data README: gaitalytics, 12 s), listed for
    a left-dominant subject: the table holds analyse_trial's per-side means, mirrored, and
    the mean stance curves of the vertical force."""
    trial = pytest.importorskip("passym.gait.trial")
    import os
    import shutil

    from passym.gait.study import ManifestRow, outcomes_from_trial, tabulate

    if not os.path.exists(REAL_TREADMILL):
        pytest.skip("shared gait data not available")
    path = tmp_path / "t.c3d"
    shutil.copy(REAL_TREADMILL, path)
    rows = [ManifestRow(1, "B", 1, "none", "none", "none", path, "left", 70.0)]
    table, curves = tabulate(rows, outcomes_from_trial)
    ref = trial.analyse_trial(
        path, window="last 30 s", body_mass=70.0, allow_short_window=True
    ).report["summary"]
    b = table.iloc[0]
    # left-dominant: the right side is the non-dominant one
    assert b.step_length_nondominant == pytest.approx(ref["right"]["step_length"]["mean"])
    assert b.step_time_dominant == pytest.approx(ref["left"]["step_time"]["mean"])
    assert b.braking_dominant == pytest.approx(ref["left"]["peak_braking"]["mean"])
    assert b.push_off_nondominant == pytest.approx(ref["right"]["peak_propulsive"]["mean"])
    assert b.steps_nondominant == ref["right"]["step_length"]["n"]
    assert "short_window" in b["flags"]  # a 12 s file under the 30 s window is used whole
    assert set(curves) == {0} and curves[0]["dominant"].shape == (101,)
    # the mean stance curve peaks near the mean of the per-contact peaks
    assert curves[0]["dominant"].max() == pytest.approx(b.vertical_dominant, rel=0.1)


def test_study_result_face(summary_study) -> None:
    manifest, result = summary_study
    assert result.to_frame() is result.outcomes and len(result.to_frame()) == 42
    assert repr(result).startswith("StudyResult(sessions=42, subjects=3, outcomes=5, notes=")
    data = result.to_dict()
    assert json.loads(json.dumps(data))["sessions"] == 42
    assert set(data["anova"]) == {
        f"{m}_asym" for m in ("step_length", "step_time", "vertical", "push_off", "braking")
    }
