"""Gait trials: C3D reading, events, steps, forces and symmetry (thesis ch. 4).

Synthetic treadmill trials check every number against a known truth; the real public
trials in ``shared/data/gait`` (read in place, never copied) check the readers and the
detectors on real data and are skipped when that folder is absent.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from passym.cli.main import app
from passym.core.errors import InputError
from passym.gait.c3d import G0, read_trial
from passym.gait.markers import fill_gaps, load_marker_map, lowpass
from passym.gait.synthetic import TrialTruth, write_synthetic_trial
from passym.gait.trial import STEP_KEY, analyse_trial, parse_window, symmetry_metrics

runner = CliRunner()


def _data_dir() -> Path | None:
    here = Path(__file__).resolve()
    for cand in (
        here.parents[2] / "shared" / "data" / "gait",
        here.parents[1].parent / "shared" / "data" / "gait",
        here.parents[3] / "shared" / "data" / "gait",  # a worktree under /work/wt
    ):
        if cand.is_dir():
            return cand
    return None


DATA = _data_dir()


def real(name: str) -> Path:
    if DATA is None or not (DATA / name).is_file():
        pytest.skip(f"shared gait data not present ({name})")
    return DATA / name


TREADMILL = "gaitalytics_treadmill_no_events.c3d"
WALKING5 = "opensim_walking5.c3d"
SMALL = "gaitalytics_test_small.c3d"
BTK = "btkdata_Gait.c3d"

# ----------------------------------------------------------------------------- synthetic

ASYM = TrialTruth(
    step_length=(0.70, 0.62),
    step_time=(0.58, 0.52),
    stance_fraction=(0.62, 0.65),
    peak_vertical=(850.0, 780.0),
    peak_braking=(140.0, 120.0),
    peak_propulsive=(160.0, 190.0),
    body_mass=75.0,
    duration=20.0,
    first_frame=37,
    marker_noise=0.0005,
    force_noise=1.5,
)
FRAME = 1.0 / ASYM.point_rate


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    path = tmp_path_factory.mktemp("syn") / "asym.c3d"
    truth = write_synthetic_trial(path, ASYM, np.random.default_rng(7))
    return truth, analyse_trial(path)


def _nearest(steps, side, t):
    return min((s for s in steps if s["side"] == side), key=lambda s: abs(s["heel_strike"] - t))


def test_synthetic_events_within_one_frame(synthetic) -> None:
    truth, res = synthetic
    rep = res.report
    assert rep["clock"]["t0"] == pytest.approx(37 / 120)
    assert rep["environment"] == "treadmill" and rep["axes"]["walking_direction"] == "-Y"
    for side, plate in (("left", 1), ("right", 2)):
        assert rep["plates"][plate - 1]["side"] == side
        for kind, true in (("heel_strike", truth.heel_strikes), ("toe_off", truth.toe_offs)):
            got = np.array(rep["events"][side][kind])
            assert len(got) == len(true[side]) > 10
            assert np.abs(got - true[side]).max() < FRAME
            assert set(rep["sources"][side][kind]) == {"force"}
    # both detectors ran; Zeni's disagreement is reported per event, in seconds
    dis = rep["sources"]["disagreement"]["left"]["heel_strike"]
    assert len(dis) == len(truth.heel_strikes["left"])
    assert all(abs(d["difference"]) < 0.05 for d in dis)


def test_synthetic_steps_match_truth(synthetic) -> None:
    truth, res = synthetic
    rep = res.report
    tol = {
        "length": 0.003,
        "time": 0.002,
        "stride_time": 0.002,
        "stance_time": FRAME,
        "swing_time": FRAME,
    }
    n_checked = 0
    for step in rep["steps"]:
        ref = _nearest(truth.steps, step["side"], step["heel_strike"])
        for key, eps in tol.items():
            if ref[key] is not None and step[key] is not None:
                assert step[key] == pytest.approx(ref[key], abs=eps), key
                n_checked += 1
        for key in ("peak_vertical", "peak_braking", "peak_propulsive"):
            if ref[key] is not None and step[key] is not None:
                assert step[key] == pytest.approx(ref[key], rel=0.01), key
                assert step[key + "_bw"] == pytest.approx(step[key] / (75.0 * G0), rel=1e-12)
    assert n_checked > 150
    for side in ("left", "right"):
        summ = rep["summary"][side]
        assert summ["step_length"]["mean"] == pytest.approx(truth.mean("length", side), abs=0.002)
        assert summ["step_time"]["mean"] == pytest.approx(truth.mean("time", side), abs=0.001)
        assert summ["peak_vertical"]["mean"] == pytest.approx(
            truth.mean("peak_vertical", side), rel=0.005
        )
        assert summ["step_length"]["n"] == len(truth.values("length", side))
    assert rep["speed"]["value"] == pytest.approx(truth.belt_speed, rel=0.01)


def test_synthetic_symmetry_is_the_formulas(synthetic) -> None:
    truth, res = synthetic
    sym = res.report["symmetry"]
    for _key, entry in sym.items():
        # exactly the stated formulas applied to the reported means
        assert entry == pytest.approx(
            {
                "left": entry["left"],
                "right": entry["right"],
                **symmetry_metrics(entry["left"], entry["right"]),
            },
            rel=1e-12,
            abs=1e-12,
        )
    for key, tkey, eps in (
        ("step_length", "length", 0.6),
        ("step_time", "time", 0.4),
        ("peak_vertical", "peak_vertical", 0.6),
        ("peak_propulsive", "peak_propulsive", 1.5),
    ):
        want = symmetry_metrics(truth.mean(tkey, "left"), truth.mean(tkey, "right"))
        for metric in ("percent_asymmetry", "robinson_si", "gait_asymmetry", "symmetry_angle"):
            assert sym[key][metric] == pytest.approx(want[metric], abs=eps), (key, metric)
        assert sym[key]["symmetry_ratio"] == pytest.approx(want["symmetry_ratio"], abs=eps / 100)
    # step lengths 0.70 vs 0.62: thesis eq. 3.29 = 100*0.08/0.66 = 12.1 %
    assert sym["step_length"]["percent_asymmetry"] == pytest.approx(100 * 0.08 / 0.66, abs=0.6)
    assert set(res.report["symmetry_definitions"]) == set(symmetry_metrics(1.0, 1.0))


def test_symmetry_formulas_by_hand() -> None:
    m = symmetry_metrics(0.7, 0.6)
    assert m["percent_asymmetry"] == pytest.approx(100 * 0.1 / 0.65)
    assert m["robinson_si"] == pytest.approx(-100 * 0.1 / 0.65)
    assert m["symmetry_ratio"] == pytest.approx(7 / 6)
    assert m["gait_asymmetry"] == pytest.approx(100 * math.log(7 / 6))
    assert m["symmetry_angle"] == pytest.approx((45 - math.degrees(math.atan(7 / 6))) / 90 * 100)
    assert symmetry_metrics(1.0, 1.0) == pytest.approx(
        {
            "percent_asymmetry": 0,
            "robinson_si": 0,
            "symmetry_ratio": 1,
            "gait_asymmetry": 0,
            "symmetry_angle": 0,
        }
    )
    bad = symmetry_metrics(0.5, -0.5)
    assert bad["gait_asymmetry"] is None and bad["percent_asymmetry"] is None
    assert symmetry_metrics(None, 1.0)["percent_asymmetry"] is None


def test_dead_plate_flagged_and_markers_fill_in(tmp_path) -> None:
    tt = TrialTruth(
        step_length=(0.68, 0.64), step_time=(0.56, 0.54), duration=8.0, dead_plate="right"
    )
    truth = write_synthetic_trial(tmp_path / "dead.c3d", tt, np.random.default_rng(3))
    rep = analyse_trial(tmp_path / "dead.c3d").report
    codes = [f["code"] for f in rep["flags"]]
    assert "dead_plate" in codes and "one_sided" in codes
    assert rep["plates"][1]["status"] == "dead"
    assert rep["summary"]["right"]["peak_vertical"]["n"] == 0
    assert rep["symmetry"]["peak_vertical"]["percent_asymmetry"] is None
    assert rep["summary"]["left"]["peak_vertical"]["n"] > 5
    srcs = set(rep["sources"]["right"]["heel_strike"])
    assert srcs == {"markers (offset from the other side)"}
    got = np.array(rep["events"]["right"]["heel_strike"])
    assert np.abs(got - truth.heel_strikes["right"]).max() < 0.02
    assert rep["symmetry"]["step_length"]["percent_asymmetry"] is not None


def test_plates_assigned_from_data_and_no_markers_needs_map(tmp_path) -> None:
    swapped = TrialTruth(duration=6.0, plate_sides=("right", "left"), walking_direction="+X")
    write_synthetic_trial(tmp_path / "sw.c3d", swapped, np.random.default_rng(4))
    rep = analyse_trial(tmp_path / "sw.c3d").report
    assert [(p["plate"], p["side"]) for p in rep["plates"]] == [(1, "right"), (2, "left")]
    assert rep["axes"]["walking_direction"] == "+X"

    bare = TrialTruth(duration=6.0, markers=False)
    write_synthetic_trial(tmp_path / "bare.c3d", bare, np.random.default_rng(5))
    with pytest.raises(InputError, match=r"\[plates\]"):
        analyse_trial(tmp_path / "bare.c3d")
    mp = tmp_path / "map.toml"
    mp.write_text('[plates]\n1 = "left"\n2 = "right"\n')
    rep = analyse_trial(tmp_path / "bare.c3d", markers=mp).report
    assert "no_markers" in [f["code"] for f in rep["flags"]]
    assert rep["summary"]["left"]["step_length"]["n"] == 0
    assert rep["summary"]["left"]["step_time"]["mean"] == pytest.approx(0.55, abs=0.002)


def test_markers_only_trial(tmp_path) -> None:
    tt = TrialTruth(step_length=(0.66, 0.60), duration=8.0, plates=False)
    truth = write_synthetic_trial(tmp_path / "mk.c3d", tt, np.random.default_rng(6))
    rep = analyse_trial(tmp_path / "mk.c3d").report
    assert rep["sources"]["detectors"].startswith("markers")
    assert "no_plates" in [f["code"] for f in rep["flags"]]
    for side in ("left", "right"):
        got = np.array(rep["events"][side]["heel_strike"])
        true = truth.heel_strikes[side]
        inner = true[(true > truth.t0 + 0.2) & (true < truth.t0 + truth.duration - 0.2)]
        assert len(inner) <= len(got) <= len(true)  # none missed away from the ends
        assert max(np.abs(true - t).min() for t in got) < 0.03  # Zeni: within a few frames
    assert rep["summary"]["left"]["step_length"]["mean"] == pytest.approx(0.66, abs=0.01)


def test_marker_map_toml(tmp_path) -> None:
    tt = TrialTruth(duration=5.0)
    write_synthetic_trial(tmp_path / "t.c3d", tt, np.random.default_rng(8))
    mp = tmp_path / "m.toml"
    mp.write_text(
        '[markers]\nLHEE = "NOPE"\n[processing]\nmax_gap = "50 ms"\ncontact_on = "60 N"\n'
    )
    mm = load_marker_map(mp)
    assert mm.settings.max_gap == pytest.approx(0.05) and mm.settings.contact_on == 60.0
    rep = analyse_trial(tmp_path / "t.c3d", markers=mm).report
    assert any(f["code"] == "missing_marker" and "left heel" in f["message"] for f in rep["flags"])
    assert rep["summary"]["left"]["step_length"]["n"] == 0
    assert rep["summary"]["left"]["peak_vertical"]["n"] > 0
    bad = tmp_path / "bad.toml"
    bad.write_text('[processing]\ncontact_on = "60 kg"\n')
    with pytest.raises(InputError, match="processing.contact_on"):
        load_marker_map(bad)


def test_windows(synthetic) -> None:
    truth, _ = synthetic
    assert parse_window("last 5 s", 20.0) == (15.0, 20.0, None)
    assert parse_window("first 10 s", 20.0) == (0.0, 10.0, None)
    assert parse_window("5 s..12 s", 20.0)[:2] == (5.0, 12.0)
    with pytest.raises(InputError, match="needs 30 s of data"):
        parse_window("last 30 s", 20.0)
    with pytest.raises(InputError, match="cannot read window"):
        parse_window("the end", 20.0)
    start, end, msg = parse_window("last 30 s", 20.0, allow_short=True)
    assert (start, end) == (0.0, 20.0) and "clipped" in msg
    rep = analyse_trial(truth.path, window="last 5 s").report
    t0 = rep["clock"]["t0"]
    assert rep["window"]["start"] == pytest.approx(t0 + 15.0)
    assert all(t0 + 15.0 <= s["heel_strike"] <= t0 + 20.0 for s in rep["steps"])
    n = sum(s["side"] == "left" for s in rep["steps"])
    assert rep["summary"]["left"]["step_length"]["n"] == n > 3
    short = analyse_trial(truth.path, window="last 60 s", allow_short_window=True).report
    assert "short_window" in [f["code"] for f in short["flags"]]
    empty = analyse_trial(truth.path, window="0 s..0.05 s").report  # no heel strike in it
    assert "no_steps" in [f["code"] for f in empty["flags"]]
    assert empty["summary"]["left"]["step_length"] == {
        "mean": None,
        "sd": None,
        "n": 0,
        "unit": "m",
    }
    assert empty["symmetry"]["step_length"]["percent_asymmetry"] is None


def test_gap_filling_and_filter() -> None:
    rate = 100.0
    t = np.arange(300) / rate
    x = np.stack([np.sin(2 * np.pi * 0.8 * t), np.cos(2 * np.pi * 0.5 * t), t], axis=1)
    y = x.copy()
    y[50:58] = np.nan  # 0.08 s: filled
    y[150:175] = np.nan  # 0.25 s: kept
    y[:3] = np.nan  # edge: kept
    filled, gaps = fill_gaps(y, rate, max_gap=0.1)
    assert np.abs(filled[50:58] - x[50:58]).max() < 1e-3
    assert np.isnan(filled[150:175]).all() and np.isnan(filled[:3]).all()
    assert [(g.start, g.stop, g.filled, g.edge) for g in gaps] == [
        (0, 3, False, True),
        (50, 58, True, False),
        (150, 175, False, False),
    ]
    smooth, skipped = lowpass(filled, rate, 6.0)
    assert np.isnan(smooth[150:175]).all() and skipped == 0
    assert np.abs(smooth[20:140] - x[20:140]).max() < 0.02


# ----------------------------------------------------------------------------- real files


@pytest.fixture(scope="module")
def treadmill():
    return analyse_trial(real(TREADMILL)).report


def test_real_treadmill(treadmill) -> None:
    rep = treadmill
    assert rep["environment"] == "treadmill"
    assert rep["axes"]["walking_direction"] == "-Y"
    assert rep["clock"]["t0"] == pytest.approx(0.44)
    assert rep["body_mass"]["value"] == pytest.approx(55.33, abs=0.01)
    assert [(p["plate"], p["side"]) for p in rep["plates"]] == [(1, "left"), (2, "right")]
    hs = sorted((t, s) for s in ("left", "right") for t in rep["events"][s]["heel_strike"])
    assert all(a[1] != b[1] for a, b in itertools.pairwise(hs))  # alternating
    for side in ("left", "right"):
        ev = rep["events"][side]
        assert 10 <= len(ev["heel_strike"]) <= 12  # ~11 strides per side
        assert ev["heel_strike"] == sorted(ev["heel_strike"])
        # each heel strike is followed by one toe-off before the next heel strike
        for a, b in zip(ev["heel_strike"], ev["heel_strike"][1:], strict=False):
            assert sum(a < t < b for t in ev["toe_off"]) == 1
        summ = rep["summary"][side]
        assert 0.4 < summ["step_time"]["mean"] < 0.8
        assert summ["stride_time"]["mean"] == pytest.approx(1.13, abs=0.03)
        assert 560 < summ["peak_vertical"]["mean"] < 620  # peak Fz ~ 600 N
        assert summ["peak_vertical"]["n"] >= 3
        steps = [s for s in rep["steps"] if s["side"] == side and s["time"] is not None]
        assert all(0.4 < s["time"] < 0.8 for s in steps)
    assert max(p["peak_vertical"] for p in rep["plates"]) == pytest.approx(604, abs=5)
    assert rep["speed"]["value"] == pytest.approx(1.07, abs=0.06)
    # feet crossing the belt gap: those force events are rejected and flagged, not used
    assert any(f["code"] == "force_event_rejected" for f in rep["flags"])


def test_real_overground_plates_and_events() -> None:
    w5 = analyse_trial(real(WALKING5)).report
    assert w5["environment"] == "overground"
    assert {p["plate"]: p["side"] for p in w5["plates"]} == {1: "left", 2: "right"}
    # both plates sit ~15 N below zero unloaded (ZERO range disabled): removed and flagged
    assert [f["code"] for f in w5["flags"]].count("plate_baseline") == 2
    assert w5["plates"][1]["peak_vertical"] == pytest.approx(911 + 18.7, abs=5)
    # FP1: the left heel lands behind the plate (forefoot only on it): no force peaks
    assert w5["summary"]["left"]["peak_vertical"]["n"] == 0
    assert w5["summary"]["right"]["peak_vertical"]["n"] == 1
    small = analyse_trial(real(SMALL)).report
    assert {p["plate"]: p.get("side") for p in small["plates"]} == {
        1: "right",
        2: "left",
        3: None,
        4: "right",
    }
    assert small["plates"][2]["status"] == "unloaded"
    fe = small["sources"]["file_events"]
    assert fe["detected_minus_file"]["n"] >= 11 and fe["detected_minus_file"]["max_abs"] < 0.06
    for side in ("left", "right"):
        assert 0.4 < small["summary"][side]["step_time"]["mean"] < 0.8


def test_real_type4_plates() -> None:
    tr = read_trial(real(BTK))
    assert [p.type for p in tr.plates] == [4, 4]
    assert all(p.cal_matrix is not None and p.cal_matrix.shape == (6, 6) for p in tr.plates)
    assert all(p.zero_baseline for p in tr.plates)  # FORCE_PLATFORM:ZERO 1..10 applied
    peaks = [float(np.nanmax(p.force[:, 2])) for p in tr.plates]
    assert peaks[0] == pytest.approx(799, abs=10) and peaks[1] == pytest.approx(871, abs=10)
    rep = analyse_trial(real(BTK), trial=tr).report
    assert {p["plate"]: p["side"] for p in rep["plates"]} == {1: "left", 2: "right"}
    assert rep["summary"]["left"]["peak_vertical"]["n"] == 1


def test_real_reader_units_and_clock() -> None:
    tr = read_trial(real(SMALL))
    assert tr.point_units == "mm" and tr.first_frame == 248
    heel = tr.marker("LHEE")
    assert 0.02 < np.nanmin(heel[:, 2]) < 0.05 and np.nanmax(heel[:, 2]) < 0.3  # metres
    assert tr.point_times()[0] == pytest.approx(2.48)
    assert tr.analog_times()[10] == pytest.approx(2.48 + 0.01)
    assert tr.body_mass == pytest.approx(63.6, abs=0.01)
    assert len(tr.events) == 13 and tr.events[0].time == pytest.approx(2.5)


def test_truncated_real_file_clean_error(tmp_path) -> None:
    blob = real(BTK).read_bytes()
    for n, _what in ((len(blob) // 2, "frames"), (1000, "parameter"), (300, "header")):
        cut = tmp_path / f"cut{n}.c3d"
        cut.write_bytes(blob[:n])
        with pytest.raises(InputError) as exc:
            read_trial(cut)
        msg = str(exc.value)
        assert str(cut) in msg and "truncated" in msg and "\n" not in msg
    r = runner.invoke(app, ["gait", "trial", str(tmp_path / f"cut{len(blob) // 2}.c3d")])
    assert r.exit_code == 2 and "truncated C3D file" in r.output and "Traceback" not in r.output
    junk = tmp_path / "junk.c3d"
    junk.write_bytes(b"\x02\x51" + bytes(2000))
    with pytest.raises(InputError, match="not a C3D file"):
        read_trial(junk)
    damaged = bytearray(blob)
    start = (damaged[0] - 1) * 512
    damaged[start + 4 : start + 64] = b"\xff" * 60  # scribble over the first parameters
    (tmp_path / "damaged.c3d").write_bytes(bytes(damaged))
    with pytest.raises(InputError, match="damaged C3D"):
        read_trial(tmp_path / "damaged.c3d")


# ----------------------------------------------------------------------------- CLI


def test_cli_json_fields_and_exit_codes(synthetic, tmp_path) -> None:
    truth, _ = synthetic
    fig = tmp_path / "fig.png"
    r = runner.invoke(
        app,
        [
            "gait",
            "trial",
            truth.path,
            "--json",
            "--window",
            "last 10 s",
            "--body-mass",
            "150 lb",
            "--plot",
            str(fig),
        ],
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    for key in ("events", "steps", "summary", "symmetry", "flags", "units", "sources"):
        assert key in data
    assert set(data["events"]) == {"left", "right"}
    assert set(data["events"]["left"]) == {"heel_strike", "toe_off"}
    step = data["steps"][0]
    for key in (
        "side",
        "heel_strike",
        "length",
        "time",
        "peak_vertical",
        "peak_braking",
        "peak_propulsive",
    ):
        assert key in step
    assert data["summary"]["left"]["step_length"]["unit"] == "m"
    assert data["units"]["force"] == "N" and data["sources"]["detectors"].startswith("force plates")
    assert data["body_mass"]["value"] == pytest.approx(150 * 0.45359237)
    assert any(f["code"] == "body_mass_mismatch" for f in data["flags"])
    assert set(STEP_KEY) <= set(data["symmetry"])
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for args, text in (
        ([truth.path, "--window", "last 60 s"], "needs 60 s"),
        ([truth.path, "--body-mass", "70 m"], "--body-mass"),
        ([truth.path, "--window", "soon"], "cannot read window"),
        ([str(tmp_path / "missing.c3d")], "no such file"),
        ([truth.path, "--plot", str(tmp_path / "f.bmp")], "--plot"),
    ):
        bad = runner.invoke(app, ["gait", "trial", *args])
        assert bad.exit_code == 2, (args, bad.output)
        assert text in bad.output and "Traceback" not in bad.output
    table = runner.invoke(app, ["gait", "trial", truth.path])
    assert table.exit_code == 0 and "step_length" in table.output


# ----------------------------------------------------------------------------- public API


def test_public_api_analyse_trial_as_written(tmp_path, monkeypatch) -> None:
    import passym as ps

    truth = write_synthetic_trial(tmp_path / "trial.c3d", ASYM, np.random.default_rng(3))
    monkeypatch.chdir(tmp_path)
    trial = ps.gait.analyse_trial("trial.c3d")
    assert isinstance(trial, ps.gait.TrialAnalysis)
    steps = trial.to_frame()
    assert len(steps) == len(trial.to_dict()["steps"]) > 20
    for side in ("left", "right"):
        lengths = steps.loc[steps["side"] == side, "length"].dropna()
        assert lengths.mean() == pytest.approx(truth.mean("length", side), abs=0.002)
    assert repr(trial).startswith("TrialAnalysis(file=") and len(repr(trial)) < 200
    json.dumps(trial.to_dict())  # plain JSON types
    assert set(ps.gait.__all__) >= {"read_trial", "analyse_trial", "run_study", "session_plan"}
    for name in ps.gait.__all__:
        assert getattr(ps.gait, name) is not None
    assert ps.gait.read_trial("trial.c3d").duration == pytest.approx(ASYM.duration, abs=0.05)
