"""Render a simulated chain into a video, for testing the tracker on footage with a known truth.

The picture imitates the thesis's set-up (§3.1.3.1, Fig. 3.3): each link is a bar of its own
named colour hanging from a pivot (an axle disc), with dark lead weights on its back that
peek out either side, in front of a cluttered wall; the camera adds motion blur (the shutter is open for ``exposure`` of each
frame interval), sensor noise and optionally JPEG compression, and the frames go into a
video file through OpenCV's ``VideoWriter``.

Notes
-----
**Geometry.** Image coordinates are pixels, x to the right and y **down**; the chain
convention (angles from the downward vertical, counter-clockwise positive) is what a camera
sees with image y up. A point at chain coordinates (X, Y) (m, Y up) is drawn at pixel
``(px + s·X, py − s·Y)`` with ``s`` px/m, so a link at angle θ points along image
direction ``(sin θ, cos θ)`` and ``θ = atan2(Δx, Δy)`` in image coordinates.

**Timing.** Frame ``k`` is exposed around ``t_k = k / fps`` (mid-exposure). The chain is held
at θ0 until ``hold`` seconds, then released from rest (or with ω0 when ``hold`` is 0). The
true angles returned are those at each frame's mid-exposure time.

**Codecs.** ``codec="auto"`` picks MJPG for ``.avi``, mp4v for ``.mp4`` and the lossless FFV1
for ``.mkv``; any FourCC the OpenCV build writes may be named instead. Every file is read
back after writing, so a codec this build cannot round-trip is refused rather than leaving
an unreadable video.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import cv2
import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicHermiteSpline
from typing_extensions import override

from ..chains.model import Chain
from ..chains.simulate import simulate
from ..chains.torques import PASSIVE, TorqueModel
from ..core.errors import InputError
from ..core.files import publish
from ..core.results import Result
from .colours import COLOURS, colour_bgr, hsv_to_bgr
from .scene import background, chain_points, draw_chain, draw_occluder, link_lengths, sweep_box
from .video import AUTO_CODEC, check_readable, open_writer

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "AUTO_CODEC",
    "COLOURS",
    "RenderResult",
    "RenderSettings",
    "angle_function",
    "colour_bgr",
    "hsv_to_bgr",
    "render",
    "render_video",
]


@dataclass(frozen=True)
class RenderSettings:
    """How the synthetic footage looks. Pixel quantities are in output-frame pixels.

    Attributes
    ----------
    fps : float
        Frames per second (the thesis filmed at 50).
    size : tuple of int
        (width, height) of the frames, px.
    scale : float or None
        px per metre; ``None`` fits the chain's reach into 42 % of the smaller side.
    pivot : tuple of float or None
        Pivot position (x, y) in px, y down; ``None`` puts it at (W/2, 0.45 H).
    colours : tuple of str
        One colour name per link (see :data:`COLOURS`).
    link_width : float
        Width of the coloured bars, px.
    clutter : int
        Number of background objects (desaturated, so they never match a link colour).
    noise : float
        Standard deviation of the Gaussian sensor noise, 8-bit levels.
    exposure : float
        Shutter-open fraction of the frame interval (0 = no motion blur).
    blur_samples : int
        Sub-frames averaged over the exposure when ``exposure`` > 0.
    jpeg_quality : int or None
        Re-encode each frame as JPEG at this quality (1-100) before writing.
    supersample : int
        Frames are drawn this many times larger and reduced (anti-aliasing), 1-8.
    occluder : tuple of float or None
        A grey board (x0, y0, x1, y1) px drawn in front of the chain.
    hold : float
        Seconds the chain is held at θ0 before release.
    codec : str
        FourCC or ``"auto"`` (see the module docstring).
    seed : int
        Random seed of the clutter and the noise.

    Raises
    ------
    InputError
        If a setting is out of range or a colour unknown.
    """

    fps: float = 50.0
    size: tuple[int, int] = (240, 240)
    scale: float | None = None
    pivot: tuple[float, float] | None = None
    colours: tuple[str, ...] = ("red", "blue", "green")
    link_width: float = 7.0
    clutter: int = 14
    noise: float = 0.0
    exposure: float = 0.0
    blur_samples: int = 5
    jpeg_quality: int | None = None
    supersample: int = 3
    occluder: tuple[float, float, float, float] | None = None
    hold: float = 0.0
    codec: str = "auto"
    seed: int = 0

    def __post_init__(self) -> None:
        w, h = self.size
        if not (self.fps > 0 and math.isfinite(self.fps)):
            raise InputError("--fps", "", f"must be positive, got {self.fps}")
        if not (16 <= w <= 4096 and 16 <= h <= 4096):
            raise InputError("--size", "", f"frame size must be 16..4096 px a side, got {w}x{h}")
        if self.scale is not None and not self.scale > 0:
            raise InputError("--scale", "", f"must be positive px/m, got {self.scale}")
        if self.noise < 0 or not math.isfinite(self.noise):
            raise InputError("--noise", "", f"must be a non-negative level, got {self.noise}")
        if not 0 <= self.exposure <= 1:
            raise InputError("--blur", "", f"exposure must be 0..1 of a frame, got {self.exposure}")
        if self.jpeg_quality is not None and not 1 <= self.jpeg_quality <= 100:
            raise InputError("--jpeg", "", f"quality must be 1..100, got {self.jpeg_quality}")
        if self.hold < 0:
            raise InputError("--hold", "", f"must not be negative, got {self.hold}")
        if not 1 <= self.supersample <= 8 or self.blur_samples < 1:
            raise InputError("--supersample", "", "supersample must be 1..8, blur_samples >= 1")
        for c in self.colours:
            colour_bgr(c)


@dataclass(frozen=True, eq=False, repr=False)
class RenderResult(Result):
    """What was rendered: the file, the true angles per frame and the picture's geometry.

    Attributes
    ----------
    path : pathlib.Path
        The video written.
    t : numpy.ndarray, shape (frames,)
        Mid-exposure time of each frame (s).
    theta : numpy.ndarray, shape (frames, n)
        True absolute angles (rad, chain convention) at those times.
    release_time : float
        Time of the release (s).
    pivot : tuple of float
        Pivot (x, y) in px, y down.
    scale : float
        px per metre.
    joint_px : tuple of float
        Pivot-to-joint length of each non-last link (px).
    colours : tuple of str
        Colour name of each link.
    codec : str
        FourCC written.
    settings : RenderSettings
        The settings used.
    system : str
        Name of the chain filmed.
    """

    path: Path
    t: np.ndarray
    theta: np.ndarray
    release_time: float
    pivot: tuple[float, float]
    scale: float
    joint_px: tuple[float, ...]
    colours: tuple[str, ...]
    codec: str
    settings: RenderSettings = field(repr=False)
    system: str = ""

    @property
    def frames(self) -> int:
        """Number of frames."""
        return int(self.t.size)

    @override
    def to_dict(self) -> dict[str, Any]:
        """System, video path, frames, fps, size (px), codec, pivot (px), scale (px/m),
        joint lengths (px), colours and release time (s)."""
        return {
            "system": self.system,
            "video": str(self.path),
            "frames": self.frames,
            "fps": self.settings.fps,
            "size_px": list(self.settings.size),
            "codec": self.codec,
            "pivot_px": list(self.pivot),
            "scale_px_per_m": self.scale,
            "joint_px": list(self.joint_px),
            "colours": list(self.colours),
            "release_time_s": self.release_time,
        }

    def to_frame(self) -> pd.DataFrame:
        """The true angles per frame as a table.

        Returns
        -------
        pandas.DataFrame
            Columns ``t`` (s, mid-exposure) and ``theta1``… (rad).
        """
        import pandas as pd

        cols: dict[str, Any] = {"t": self.t}
        cols.update({f"theta{i + 1}": self.theta[:, i] for i in range(self.theta.shape[1])})
        return pd.DataFrame(cols)

    def truth_csv(self) -> str:
        """CSV text ``t,theta1..`` (s, rad) of the true angles, one row per frame.

        Returns
        -------
        str
            The CSV text, header first.
        """
        n = self.theta.shape[1]
        head = ",".join(["t"] + [f"theta{i + 1}" for i in range(n)])
        rows = [
            ",".join(f"{v:.12g}" for v in (t, *th))
            for t, th in zip(self.t, self.theta, strict=True)
        ]
        return head + "\n" + "\n".join(rows) + "\n"


# -- the motion ------------------------------------------------------------------------------
def angle_function(
    chain: Chain,
    theta0: ArrayLike,
    omega0: ArrayLike | None = None,
    *,
    duration: float,
    hold: float = 0.0,
    torque: TorqueModel = PASSIVE,
) -> Callable[[ArrayLike], np.ndarray]:
    """θ(t) (rad) for any times in [0, duration]: held at θ0 until ``hold``, then simulated.

    The simulation is sampled at 1 kHz and interpolated with cubic Hermite splines on
    (θ, θ̇), whose error (~h⁴θ⁽⁴⁾/384) is far below a pixel.

    Parameters
    ----------
    chain : Chain
        The chain, ``n`` links.
    theta0 : array_like, shape (n,)
        Release angles (rad).
    omega0 : array_like, shape (n,), optional
        Release rates (rad/s); default zero.
    duration : float
        Span covered (s).
    hold : float, optional
        Time the chain is held at θ0 before release (s).
    torque : TorqueModel, optional
        Joint torques; default passive.

    Returns
    -------
    callable
        Maps an array of times (s) to angles of shape (len(t), n) (rad).

    Raises
    ------
    InputError
        If the simulation fails.
    """
    n = chain.n
    th0 = np.broadcast_to(np.asarray(theta0, float), (n,)).copy()
    span = max(duration - hold, 0.0) + 0.05
    tr = simulate(chain, th0, omega0, duration=span, rate=1000.0, torque=torque)
    if not tr.ok:
        raise InputError("simulation", "", f"failed: {tr.message}")
    spline = CubicHermiteSpline(tr.t, tr.theta, tr.omega, axis=0)

    def _theta_at(times: ArrayLike) -> np.ndarray:
        tt = np.atleast_1d(np.asarray(times, float)) - hold
        out = np.empty((tt.size, n))
        before = tt <= 0
        out[before] = th0
        if (~before).any():
            out[~before] = spline(np.clip(tt[~before], 0.0, tr.t[-1]))
        return out

    return _theta_at


def render(
    chain: Chain,
    theta0: ArrayLike,
    out: str | os.PathLike[str],
    *,
    duration: float,
    omega0: ArrayLike | None = None,
    settings: RenderSettings = RenderSettings(),
    torque: TorqueModel = PASSIVE,
) -> RenderResult:
    """Simulate ``chain`` from θ0 (rad) and film it into ``out`` (see the module docstring).

    The file is written to a temporary sibling, read back, then moved into place.

    Parameters
    ----------
    chain : Chain
        The chain filmed, ``n`` links.
    theta0 : array_like, shape (n,)
        Angles it is held at and released from (rad).
    out : str or os.PathLike
        The video file (``.avi``, ``.mp4``, ``.mkv`` with ``codec="auto"``).
    duration : float
        Length of the video (s).
    omega0 : array_like, shape (n,), optional
        Release rates (rad/s); default zero.
    settings : RenderSettings, optional
        How the footage looks.
    torque : TorqueModel, optional
        Joint torques; default passive.

    Returns
    -------
    RenderResult
        The true angles at each frame's mid-exposure time with the picture's geometry.

    Raises
    ------
    InputError
        On a bad duration or colours, a failed simulation, or a codec this OpenCV build
        cannot write or read back.
    """
    out = Path(out)
    st = settings
    n = chain.n
    if not duration > 0:
        raise InputError("--duration", "", f"must be positive, got {duration}")
    if len(st.colours) < n:
        raise InputError("--colours", "", f"give one colour per link ({n}), got {len(st.colours)}")
    colours = tuple(c.strip().lower() for c in st.colours[:n])
    if len(set(colours)) < n:
        raise InputError("--colours", "", "every link needs a different colour")
    w, h = st.size
    lengths, reach = link_lengths(chain)
    scale = st.scale if st.scale is not None else 0.42 * min(w, h) / reach
    pivot = st.pivot if st.pivot is not None else (w / 2.0, 0.45 * h)
    geo: dict[str, Any] = {
        "ss": st.supersample,
        "scale": scale,
        "width": st.link_width,
        "pivot": pivot,
        "lengths": lengths,
        "bgr": [colour_bgr(c) for c in colours],
        "occluder": st.occluder,
    }
    rng = np.random.default_rng(st.seed)
    bg = background(w, h, st.supersample, st.clutter, rng, pivot)
    frames = int(math.floor(duration * st.fps + 1e-9)) + 1
    t = np.arange(frames) / st.fps
    theta_at = angle_function(
        chain, theta0, omega0, duration=duration + 1.0 / st.fps, hold=st.hold, torque=torque
    )
    if st.exposure > 0 and st.blur_samples > 1:
        offs = (np.arange(st.blur_samples) + 0.5) / st.blur_samples - 0.5
        offs *= st.exposure / st.fps
    else:
        offs = np.zeros(1)
    draw_occluder(bg, geo)
    bg_small = cv2.resize(bg, (w, h), interpolation=cv2.INTER_AREA).astype(np.float32)
    ss = st.supersample
    pad = 1.5 * st.link_width + 3
    noise = np.zeros((h, w, 3), np.float32)
    cv2.setRNGSeed(int(st.seed))  # OpenCV's generator draws the sensor noise (fast)
    writer, tmp, fourcc = open_writer(out, st.codec, st.fps, (w, h))
    try:
        for k in range(frames):
            sub = theta_at(np.clip(t[k] + offs, 0.0, None))
            # only the box the chain sweeps during the exposure is drawn (supersampled)
            pts = np.array([q for th in sub for q in chain_points(chain, th, geo)])
            x0, y0, x1, y1 = sweep_box(pts, pad, w, h)
            crop = bg[y0 * ss : y1 * ss, x0 * ss : x1 * ss]
            acc = np.zeros(crop.shape, np.float32)
            for th in sub:
                canvas = crop.copy()
                draw_chain(canvas, chain, th, geo, (x0 * ss, y0 * ss))
                acc += canvas
            frame: np.ndarray = bg_small.copy()
            frame[y0:y1, x0:x1] = cv2.resize(
                acc / len(sub), (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA
            )
            if st.noise > 0:
                # OpenCV takes scalars for mean and stddev; its stubs only list arrays
                cv2.randn(noise, 0.0, float(st.noise))  # type: ignore[call-overload]
            frame = cv2.add(frame, noise, dtype=cv2.CV_8U)  # rounds and saturates to 0..255
            if st.jpeg_quality is not None:
                ok, buf = cv2.imencode(".jpg", frame, [cv2.IMWRITE_JPEG_QUALITY, st.jpeg_quality])
                # decoding the JPEG just encoded gives an image (the stubs allow None)
                frame = cast(np.ndarray, cv2.imdecode(buf, cv2.IMREAD_COLOR))
            writer.write(frame)
    except BaseException:
        writer.release()
        tmp.unlink(missing_ok=True)
        raise
    writer.release()
    check_readable(tmp, frames, out, fourcc)
    publish(tmp, out)
    truth = theta_at(t)
    joint_px = tuple(lengths[i] * scale for i in range(n - 1))
    return RenderResult(
        out,
        t,
        truth,
        float(st.hold),
        (float(pivot[0]), float(pivot[1])),
        float(scale),
        joint_px,
        colours,
        fourcc,
        st,
        chain.name,
    )


#: The former name of :func:`render`.
render_video = render
