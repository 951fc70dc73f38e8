"""Pendulum experiments: render → track, lost frames, release and averaging, spectra, friction.

Golden values come from independent routes: the renderer's own truth (the simulated angles it
drew), the complete elliptic integral for the large-amplitude period, the Butterworth
magnitude formula, and torques chosen before simulating. Videos are small (240×240 px,
2-3 s) to keep the file fast.
"""

from __future__ import annotations

import json
import math
from importlib.resources import files

import numpy as np
import pytest
from scipy.special import ellipk
from typer.testing import CliRunner

from passym.chains.coefficients import coefficients
from passym.chains.frequencies import small_angle_frequencies
from passym.chains.io import load_chain
from passym.chains.simulate import simulate
from passym.chains.torques import TorqueModel
from passym.cli.main import app
from passym.core.errors import InputError
from passym.experiments.analyse import Trial, align, analyse, detect_release, lowpass, spectrum
from passym.experiments.friction import FitStatus, fit_friction, same_bearing_runs
from passym.experiments.render import RenderSettings, angle_function, render_video
from passym.experiments.track import colour_range, read_csv, track_video, write_overlay

EX = files("passym") / "examples" / "chains"
SINGLE = load_chain(EX / "table3_2_system2.toml")
DOUBLE = load_chain(EX / "table3_3_system2.toml")
runner = CliRunner()


def _errors_deg(res, tr) -> np.ndarray:
    return np.degrees(tr.theta - res.theta)


# -- render -> track ---------------------------------------------------------------------------
def test_clean_video_single_pendulum_within_a_tenth_of_the_bound(tmp_path) -> None:
    """MJPG (the default .avi codec) of a clean single pendulum: < 1° required; it measures
    ~0.1° max, the pivot found from the motion within 0.2 px."""
    res = render_video(SINGLE, [math.radians(60)], tmp_path / "s.avi", duration=2.0)
    assert res.codec == "MJPG" and res.frames == 101
    tr = track_video(res.path, ["red"])
    err = _errors_deg(res, tr)
    assert not tr.lost.any()
    assert np.max(np.abs(err)) < 1.0
    assert np.max(np.abs(err)) < 0.3  # measured 0.10°
    assert math.dist(tr.pivot, res.pivot) < 0.2
    # the CSV carries the chain convention: the link starts to the image's right at +60°
    t, theta, lost = read_csv(tr.to_csv())
    assert theta[0, 0] == pytest.approx(math.radians(60), abs=math.radians(0.3))
    assert not lost.any() and t[1] == pytest.approx(0.02)


def test_clean_video_double_pendulum_link2_about_the_joint(tmp_path) -> None:
    """Lossless FFV1 double pendulum: both links < 1° (measured 0.3° / 0.2° max; link 1 is
    only ~37 px long here); link 2 is measured about the estimated joint."""
    res = render_video(
        DOUBLE,
        np.radians([90, 30]),
        tmp_path / "d.mkv",
        duration=2.5,
        settings=RenderSettings(codec="FFV1"),
    )
    tr = track_video(res.path, ["red", "blue"])
    err = _errors_deg(res, tr)
    assert np.max(np.abs(err)) < 1.0
    assert tr.joints[0] == pytest.approx(res.joint_px[0], abs=0.5)


def test_noise_blur_and_jpeg_stay_within_stated_bounds(tmp_path) -> None:
    """Sensor noise σ = 6 levels, blur over half the frame interval, JPEG quality 60 and then
    MJPG: single pendulum < 0.5° max (measured 0.19°); double < 2.5° max and < 1° rms
    (measured 1.4° and 0.5°, link 1 being short)."""
    st = RenderSettings(noise=6.0, exposure=0.5, jpeg_quality=60, seed=3)
    res = render_video(SINGLE, [math.radians(60)], tmp_path / "n1.avi", duration=2.0, settings=st)
    err = _errors_deg(res, track_video(res.path, ["red"]))
    assert np.max(np.abs(err)) < 0.5
    res = render_video(DOUBLE, np.radians([90, 30]), tmp_path / "n2.avi", duration=2.5, settings=st)
    err = _errors_deg(res, track_video(res.path, ["red", "blue"]))
    assert np.max(np.abs(err)) < 2.5
    assert np.sqrt(np.mean(err**2)) < 1.0


def test_lost_when_the_link_leaves_the_frame(tmp_path) -> None:
    """Pivot 25 px from the right edge: beyond ~20° the bar is mostly outside the frame."""
    res = render_video(
        SINGLE,
        [math.radians(-60)],
        tmp_path / "edge.avi",
        duration=2.2,
        settings=RenderSettings(pivot=(215.0, 60.0), scale=300.0),
    )
    tr = track_video(res.path, ["red"])
    true = np.degrees(res.theta[:, 0])
    assert tr.lost[true > 35, 0].all()
    assert not tr.lost[true < 0, 0].any()
    assert np.isnan(tr.theta[tr.lost[:, 0], 0]).all()
    seen = ~tr.lost[:, 0]
    assert np.max(np.abs(_errors_deg(res, tr)[seen])) < 1.0
    sheet = write_overlay(tr, tmp_path / "edge.png")
    assert sheet.read_bytes().startswith(b"\x89PNG")


def test_lost_when_occluded_and_never_guessed(tmp_path) -> None:
    """A board over the lower right: the link hides behind it on its swing to the right."""
    res = render_video(
        SINGLE,
        [math.radians(-60)],
        tmp_path / "occ.avi",
        duration=2.2,
        settings=RenderSettings(occluder=(130.0, 100.0, 240.0, 240.0)),
    )
    tr = track_video(res.path, ["red"])
    true = np.degrees(res.theta[:, 0])
    assert tr.lost[true > 30, 0].all()
    assert not tr.lost[true < 0, 0].any()
    _t, theta, lost = read_csv(tr.to_csv())
    assert np.array_equal(lost[:, 0], tr.lost[:, 0]) and np.isnan(theta[lost]).all()
    assert "lost1" in tr.to_csv().splitlines()[0]


def test_colour_specs() -> None:
    red = colour_range("red")
    assert red.hue_lo > red.hue_hi  # wraps through 0
    picked = colour_range("#1f4fd8")  # a blue picked from a frame
    assert 200 < (picked.hue_lo + picked.hue_hi) / 2 < 240
    explicit = colour_range("h=100..140;s=80..255;v=50..255")
    assert (explicit.hue_lo, explicit.sat, explicit.val) == (100.0, (80, 255), (50, 255))
    with pytest.raises(InputError):
        colour_range("#808080")  # grey cannot be tracked
    with pytest.raises(InputError):
        colour_range("plaid")


# -- release, alignment, averaging ------------------------------------------------------------
def _trials(holds, noise_deg=0.1, seed=0, duration=5.0):
    rng = np.random.default_rng(seed)
    torque = TorqueModel(viscous=(2e-4,), coulomb=(5e-4,))
    f = angle_function(SINGLE, [math.radians(60)], duration=duration + 1, hold=0.0, torque=torque)
    t = np.arange(0, duration, 0.02)
    out = []
    for j, h in enumerate(holds):
        th = angle_function(SINGLE, [math.radians(60)], duration=duration, hold=h, torque=torque)(t)
        th += rng.normal(0, math.radians(noise_deg), th.shape)
        out.append(Trial(f"trial{j}", t, th, np.zeros(th.shape, bool)))
    return out, f


def test_release_detection_and_alignment_of_shifted_trials() -> None:
    holds = (0.313, 0.47, 0.622)  # deliberately between frames (50 frames/s)
    trials, truth = _trials(holds)
    rel = [detect_release(tr) for tr in trials]
    for r, h in zip(rel, holds, strict=False):
        assert r.found
        # the first frame beyond the threshold comes one to three frames after the release
        assert 1 <= r.frame - h / 0.02 <= 3
        # the quadratic departure fit places the instant to ~0.1 frame (measured 0.01-0.09)
        assert abs(r.time - h) < 0.25 * 0.02
        assert r.hold[0] == pytest.approx(math.radians(60), abs=math.radians(0.1))
    # without the relative refinement, a 0.1-frame timing error alone puts a trial ~0.4° off
    # the others where the swing is fastest; with it the spread over trials is the noise
    al = align(trials, rel)
    assert np.nanmean(np.degrees(al.sd)) == pytest.approx(0.1, rel=0.3)
    assert np.nanmean(np.degrees(align(trials, rel, refine=None).sd)) > 0.2
    assert np.all(al.count == 3)
    # the mean's remaining error: noise/sqrt(3) plus the mean release error (~0.02 frame)
    err = np.degrees(al.mean - truth(al.t))
    assert np.sqrt(np.mean(err**2)) < 0.15


def test_release_without_a_hold_and_a_lost_gap() -> None:
    trials, _ = _trials((0.0,), noise_deg=0.05)
    r = detect_release(trials[0])
    assert not r.found and r.frame == 0
    tr, _ = _trials((0.4,), noise_deg=0.05)
    th, lost = tr[0].theta.copy(), tr[0].lost.copy()
    th[60:70] = np.nan
    lost[60:70] = True
    gap = Trial("gap", tr[0].t, th, lost)
    al = align([gap], [detect_release(gap)])
    assert np.isnan(al.mean[:, 0]).sum() >= 9  # the lost frames stay lost after alignment
    assert np.isfinite(lowpass(al.mean, 50.0)).sum() == np.isfinite(al.mean).sum()


def test_zero_lag_butterworth_response() -> None:
    """sosfiltfilt of a digital 2nd-order Butterworth at 6 Hz (bilinear transform): gain
    |H|² = 1/(1+(tan(πf/fs)/tan(πfc/fs))^4), and no lag."""
    t = np.arange(0, 20, 0.02)
    slow = np.sin(2 * np.pi * 0.9 * t)
    fast = np.sin(2 * np.pi * 10.0 * t)
    y = lowpass(slow + fast, 50.0, 6.0, 2)
    mid = slice(100, -100)

    def gain(f: float) -> float:
        return 1 / (1 + (math.tan(math.pi * f / 50) / math.tan(math.pi * 6 / 50)) ** 4)

    gain_fast, gain_slow = gain(10.0), gain(0.9)
    resid = y - gain_slow * slow
    assert np.std(resid[mid]) == pytest.approx(gain_fast / math.sqrt(2), rel=0.05)
    lag = np.argmax(np.correlate(y[mid], slow[mid], "full")) - (y[mid].size - 1)
    assert lag == 0
    with pytest.raises(InputError):
        lowpass(slow, 50.0, 30.0)


def test_spectral_peak_equals_the_elliptic_integral_frequency() -> None:
    """Single pendulum from 90°, 12 s at 50 Hz: f = f0·π/(2K(sin²45°)) (K with parameter m).
    The zero-padded, parabola-refined peak is within 1e-4 relative (measured 4e-6)."""
    c = coefficients(SINGLE)
    f0 = math.sqrt(c.gravity * c.Gs[0] / c.Mc[0, 0]) / (2 * math.pi)
    assert f0 == pytest.approx(small_angle_frequencies(c)[0], rel=1e-12)
    exact = f0 * math.pi / (2 * ellipk(math.sin(math.pi / 4) ** 2))
    tr = simulate(SINGLE, [math.pi / 2], duration=12.0, rate=50.0)
    assert spectrum(tr.theta[:, 0], 50.0).peak == pytest.approx(exact, rel=1e-4)


def test_analysis_of_averaged_trials_peak_and_uncertainty() -> None:
    trials, _ = _trials((0.3, 0.41, 0.55), duration=6.0)
    an = analyse(trials, SINGLE)
    pk = an.peaks[0]
    assert pk.method.startswith("spread over 3 trials")
    assert pk.uncertainty == pytest.approx(np.std(pk.per_trial, ddof=1))
    assert pk.half_bin == pytest.approx(1 / (2 * an.t[-1]), rel=0.02)
    one = analyse(trials[:1], SINGLE)
    assert one.peaks[0].method.startswith("half the periodogram bin")
    # friction makes the swing smaller and faster than the undamped model
    assert pk.frequency > an.models["passive"].peak
    data = an.to_dict()
    assert data["filter"]["order"] == 2 and data["filter"]["cutoff_hz"] == 6.0
    assert "mean1" in an.to_csv().splitlines()[0]


# -- friction --------------------------------------------------------------------------------
FRICTION = TorqueModel(viscous=(3e-4,), coulomb=(8e-4,))
# what the fit should find: the torques, the correction to a release angle given 0.2° too
# high, and no release-time shift
FRICTION_TRUTH = {
    "viscous1": 3e-4,
    "coulomb1": 8e-4,
    "theta0_1": math.radians(-0.2),
    "shift": 0.0,
}


def _noisy_release_fit(seed: int, duration: float = 10.0):
    """The fit to one release from 60°, 0.3° white noise, the release angle given as 60.2°."""
    tr = simulate(SINGLE, [math.radians(60)], duration=duration, rate=50.0, torque=FRICTION)
    rng = np.random.default_rng(seed)
    meas = tr.theta + rng.normal(0, math.radians(0.3), tr.theta.shape)
    return fit_friction(SINGLE, tr.t, meas, [math.radians(60.2)])


def test_friction_fit_recovers_known_coefficients() -> None:
    """Viscous 3e-4 N·m·s/rad and Coulomb 8e-4 N·m, 10 s from 60° with 0.3° white noise and
    a 0.2° error in the release angle: both within 10 %, the residual down to the noise.
    (Whether the intervals hold the truth is a matter of many releases: see below.)"""
    fit = _noisy_release_fit(1)
    for name in ("viscous1", "coulomb1"):
        assert fit.value(name) == pytest.approx(FRICTION_TRUTH[name], rel=0.1)
    assert fit.rms == pytest.approx(math.radians(0.3), rel=0.1)  # down to the noise
    assert fit.rms_start > 20 * fit.rms  # the undamped model is far off
    assert isinstance(fit.status, FitStatus) and fit.status.converged  # converged
    assert fit.to_dict()["parameters"]["viscous1"]["unit"] == "N*m*s/rad"


@pytest.mark.parametrize(
    "releases, duration",
    [(40, 5.0), pytest.param(200, 10.0, marks=pytest.mark.slow)],
)
def test_friction_intervals_are_calibrated(releases: int, duration: float) -> None:
    """A 95 % interval misses the truth one time in twenty, so one release proves nothing:
    over many noisy releases with known coefficients, the share of intervals holding the
    truth is within the 99.9 % binomial range of 0.95, and the standardised errors
    (estimate − truth) / stderr have a mean square within the 99.9 % χ² range of 1 (the
    standard errors neither too small nor too large). Measured with numpy 2.4.6 / scipy
    1.17.1: 40 releases of 5 s cover 0.925-0.95, 200 of 10 s 0.93-0.96, the standardised
    errors' SD 0.92-1.09."""
    from scipy.stats import binom, chi2

    fits = [_noisy_release_fit(seed, duration) for seed in range(releases)]
    low, high = binom.interval(0.999, releases, 0.95)
    z2_low, z2_high = chi2.interval(0.999, releases)
    for name, truth in FRICTION_TRUTH.items():
        inside = sum(lo <= truth <= hi for lo, hi in (f.interval(name) for f in fits))
        assert low <= inside <= high, (name, inside, releases)
        z = [(f.value(name) - truth) / f.stderr[f.names.index(name)] for f in fits]
        assert z2_low <= float(np.sum(np.square(z))) <= z2_high, (name, np.std(z))
        # the estimates centre on the truth: their mean is within 4 standard errors of it
        assert abs(np.mean(z)) < 4 / math.sqrt(releases), (name, np.mean(z))


def test_matched_systems_need_matched_torques() -> None:
    """Table 3.2 systems 1-3 share their KMCs: identical torques keep them together (to the
    printed tables' rounding), the same bearing (Coulomb ∝ weight) does not — the heavier
    system 3 (80.8 g) ends with less amplitude than system 1 (47.3 g)."""
    s1, s3 = (load_chain(EX / f"table3_2_system{k}.toml") for k in (1, 3))
    torque = TorqueModel(viscous=(1.5e-4,), coulomb=(4e-4,))
    runs = same_bearing_runs(torque, SINGLE, [s1, s3], [math.pi / 2], duration=8.0, rate=50.0)
    by = {r.system: r for r in runs}
    a1, a3 = by[s1.name], by[s3.name]
    assert abs(a1.amplitude_identical_rad - a3.amplitude_identical_rad) < math.radians(0.3)
    assert a1.amplitude_same_bearing_rad - a3.amplitude_same_bearing_rad > math.radians(2)
    assert a1.coulomb_same_bearing_nm[0] == pytest.approx(4e-4 * 47.3 / 56.0, rel=1e-9)


# -- the public API --------------------------------------------------------------------------
def test_every_exported_name_resolves_and_the_package_imports_no_numba() -> None:
    import subprocess
    import sys

    import passym.experiments as ex

    assert {"track", "analyse", "fit_friction", "render"} <= set(ex.__all__)
    for name in ex.__all__:
        assert getattr(ex, name) is not None, name
    assert callable(ex.analyse) and callable(ex.track) and callable(ex.render)
    code = "import sys, passym.experiments; assert 'numba' not in sys.modules"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


def test_notebook_style_render_track_analyse(tmp_path) -> None:
    """What a notebook types: film a release, track it, analyse it against the model."""
    from passym import experiments as ex

    truth = ex.render(
        SINGLE,
        [math.radians(60)],
        tmp_path / "r.avi",
        duration=3.0,
        settings=ex.RenderSettings(hold=0.3),
    )
    tracked = ex.track(truth.path, "red")
    assert isinstance(tracked, ex.TrackResult) and not tracked.lost.any()
    assert tracked.to_dict()["frames"] == truth.to_dict()["frames"] == 151
    assert list(tracked.to_frame().columns) == ["t", "theta1", "lost1"]
    an = ex.analyse([tracked], SINGLE)
    assert isinstance(an, ex.Analysis) and an.releases[0].method is ex.ReleaseMethod.REFINED
    assert an.peaks[0].frequency == pytest.approx(an.models["passive"].peak, rel=0.01)
    frame = an.to_frame()
    assert list(frame.columns[:5]) == ["t", "mean1", "sd1", "count1", "filtered1"]
    assert frame.shape[0] == an.t.size
    assert repr(an).startswith("Analysis(system=") and len(repr(an)) < 300
    assert repr(tracked).startswith("TrackResult(") and len(repr(tracked)) < 300


# -- CLI ---------------------------------------------------------------------------------------
def _run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_cli_render_track_analyse_json(tmp_path) -> None:
    csvs = []
    for k, hold in enumerate(("0.3 s", "0.43 s")):
        video = tmp_path / f"v{k}.avi"
        r = _run(
            "experiment",
            "render",
            EX / "table3_2_system2.toml",
            "--theta0",
            "60 deg",
            "--duration",
            "3 s",
            "--hold",
            hold,
            "--noise",
            "3",
            "--blur",
            "0.4",
            "--torque",
            "viscous=2e-4 N*m*s/rad",
            "--torque",
            "coulomb=5e-4 N*m",
            "--seed",
            str(k),
            "--out",
            video,
            "--truth",
            tmp_path / f"truth{k}.csv",
            "--json",
        )
        assert r.exit_code == 0, r.output
        info = json.loads(r.output)
        assert info["frames"] == 151 and info["codec"] == "MJPG"
        out = tmp_path / f"a{k}.csv"
        r = _run(
            "track",
            video,
            "--links",
            "red",
            "--out",
            out,
            "--overlay",
            tmp_path / f"sheet{k}.png",
            "--json",
        )
        assert r.exit_code == 0, r.output
        data = json.loads(r.output)
        assert data["lost_frames"] == [0] and data["csv"] == str(out)
        assert abs(data["pivot_px"][0] - info["pivot_px"][0]) < 0.3
        csvs.append(out)
    r = _run(
        "experiment",
        "analyse",
        *csvs,
        "--system",
        EX / "table3_2_system2.toml",
        "--cutoff",
        "6 Hz",
        "--fit-friction",
        "--out",
        tmp_path / "res",
        "--json",
    )
    assert r.exit_code == 0, r.output
    data = json.loads(r.output)
    assert len(data["trials"]) == 2 and data["filter"]["cutoff_hz"] == 6.0
    assert set(data["models"]) == {"passive", "damped"}
    assert (
        data["models"]["damped"]["rms_error_rad"][0]
        < data["models"]["passive"]["rms_error_rad"][0] / 10
    )
    assert data["friction"]["parameters"]["viscous1"]["unit"] == "N*m*s/rad"
    assert (tmp_path / "res" / "spectrum.png").read_bytes().startswith(b"\x89PNG")
    assert (tmp_path / "res" / "analysis.csv").read_text().startswith("t,mean1")


@pytest.mark.parametrize(
    "args, expected",
    [
        (("track", "nope.avi", "--links", "red"), "nope.avi: no such video file"),
        (("track", "{video}", "--links", "plaid"), "--links: plaid: not a colour"),
        (("track", "{video}", "--links", "red", "--pivot", "1,2,3"), "--pivot"),
        (
            ("experiment", "analyse", "{truth}", "--system", str(EX / "table3_3_system2.toml")),
            "has 1 link angles but the system has 2 links",
        ),
        (
            ("experiment", "analyse", "{bad}", "--system", str(EX / "table3_2_system2.toml")),
            "first column must be 't'",
        ),
        (
            (
                "experiment",
                "render",
                str(EX / "table3_2_system2.toml"),
                "--theta0",
                "60 deg",
                "--out",
                "{dir}/x.avi",
                "--colours",
                "mauve",
            ),
            "unknown colour",
        ),
    ],
)
def test_cli_one_line_errors(tmp_path, args, expected) -> None:
    video = tmp_path / "v.avi"
    truth = tmp_path / "truth.csv"
    if "{video}" in args or "{truth}" in args:
        r = _run(
            "experiment",
            "render",
            EX / "table3_2_system2.toml",
            "--theta0",
            "30 deg",
            "--duration",
            "1 s",
            "--out",
            video,
            "--truth",
            truth,
        )
        assert r.exit_code == 0, r.output
    bad = tmp_path / "bad.csv"
    bad.write_text("time,theta1\n0,1\n")
    args = [a.format(video=video, truth=truth, bad=bad, dir=tmp_path) for a in args]
    r = _run(*args)
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("passym: error:")
    assert expected in lines[0] and "Traceback" not in r.output


def test_cli_analyse_cutoff_above_nyquist(tmp_path) -> None:
    trials, _ = _trials((0.3,), duration=3.0)
    path = tmp_path / "a.csv"
    rows = "\n".join(
        f"{t:.6f},{th:.9f},0" for t, th in zip(trials[0].t, trials[0].theta[:, 0], strict=False)
    )
    path.write_text("t,theta1,lost1\n" + rows + "\n")
    r = _run(
        "experiment", "analyse", path, "--system", EX / "table3_2_system2.toml", "--cutoff", "40 Hz"
    )
    assert r.exit_code == 2 and "Nyquist" in r.output


# -- report chapter --------------------------------------------------------------------------
def test_report_chapter_is_labelled_synthetic(tmp_path, monkeypatch) -> None:
    from passym.report import experiments_chapter as ch
    from passym.report.html import document

    monkeypatch.setattr(ch, "TRIALS", 2)
    monkeypatch.setattr(ch, "DURATION", 3.0)
    monkeypatch.setattr(ch, "SIZE", (200, 200))
    chapter = ch.build(tmp_path, lambda _m: None)
    html = document("t", [chapter.section])
    assert chapter.key == "experiments" and chapter.summary["synthetic"] is True
    assert html.count("SYNTHETIC") >= 5
    assert "Fitted joint friction" in chapter.section.headings()
    for rel in chapter.files:
        assert (tmp_path / rel).is_file(), rel
    assert all(t["lost"] == 0 for t in chapter.summary["tracking"])
    assert max(t["max_error_rad"] for t in chapter.summary["tracking"]) < math.radians(1)


def test_fit_status_round_trips_scipy_codes() -> None:
    from scipy.optimize import least_squares

    # scipy's documented codes: -1 improper input, 0 max evaluations, 1..4 a tolerance
    assert [FitStatus.from_scipy(c).code for c in range(-1, 5)] == list(range(-1, 5))
    assert [FitStatus.from_scipy(c).converged for c in range(-1, 5)] == [False, False] + [True] * 4
    res = least_squares(lambda x: x - 2.0, [0.0], max_nfev=1)
    assert FitStatus.from_scipy(res.status) == FitStatus.MAX_EVALUATIONS == "max evaluations"
    res = least_squares(lambda x: x - 2.0, [0.0])
    assert FitStatus.from_scipy(res.status).converged
