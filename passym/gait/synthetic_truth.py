"""What a synthetic trial is made from (:class:`TrialTruth`) and what it realised
(:class:`SyntheticTruth`); the model is in :mod:`passym.gait.synthetic`. SI units.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..core.results import Result

#: Walking directions a synthetic trial can face, as horizontal unit vectors (x, y).
AXES = {"+X": (1.0, 0.0), "-X": (-1.0, 0.0), "+Y": (0.0, 1.0), "-Y": (0.0, -1.0)}


@dataclass(frozen=True)
class TrialTruth:
    """What a synthetic trial is made from; pairs are ``(left, right)``.

    Attributes
    ----------
    step_length : tuple of float
        Step lengths (m), AP heel-to-heel at each side's heel strike.
    step_time : tuple of float
        Step times (s), contralateral heel strike to this side's heel strike.
    stance_fraction : tuple of float
        Stance time as a fraction of the stride (each below 1).
    peak_vertical, peak_braking, peak_propulsive : tuple of float
        Force peaks on the subject (N).
    vertical_valley : float
        Mid-stance valley of the vertical force as a fraction of its peak, in [0, 1).
    body_mass : float or None
        Body mass (kg) written as ``PROCESSING:Bodymass``; None writes none.
    belt_speed : float or None
        Belt speed (m/s); None derives it from the step lengths and times.
    duration : float
        Recording length (s).
    point_rate, analog_rate : float
        Marker and analog rates (Hz); ``analog_rate`` an integer multiple of ``point_rate``.
    first_frame : int
        0-based first frame (the file clock starts at ``first_frame / point_rate``).
    walking_direction : str
        Direction the subject faces: ``"+X"``, ``"-X"``, ``"+Y"`` or ``"-Y"``.
    step_width : float
        Lateral distance between the heel markers (m).
    marker_noise : float
        SD of the white noise added to each marker coordinate (m).
    force_noise : float
        SD of the white noise added to each force channel (N); moments get 0.01 of it (N m).
    step_variability : float
        Relative SD of each step's time, landing point, stance and peaks (0 = regular).
    plate_sides : tuple of str
        Belt side of plates 1 and 2, ``("left", "right")`` or ``("right", "left")``.
    dead_plate : str or None
        Side whose plate reads zero throughout, or None.
    markers, plates : bool
        Write the markers; write the analog channels and force plates.
    subject : str
        ``SUBJECTS:NAMES`` entry.
    first_heel_strike : float
        Time of a left heel strike after the first frame (s); the schedule starts two
        strides earlier so that the recording opens mid-gait.
    """

    step_length: tuple[float, float] = (0.65, 0.65)
    step_time: tuple[float, float] = (0.55, 0.55)
    stance_fraction: tuple[float, float] = (0.62, 0.62)
    peak_vertical: tuple[float, float] = (850.0, 850.0)
    peak_braking: tuple[float, float] = (130.0, 130.0)
    peak_propulsive: tuple[float, float] = (160.0, 160.0)
    vertical_valley: float = 0.75
    body_mass: float | None = 80.0
    belt_speed: float | None = None
    duration: float = 30.0
    point_rate: float = 120.0
    analog_rate: float = 1200.0
    first_frame: int = 0
    walking_direction: str = "-Y"
    step_width: float = 0.18
    marker_noise: float = 0.0005
    force_noise: float = 1.5
    step_variability: float = 0.0
    plate_sides: tuple[str, str] = ("left", "right")
    dead_plate: str | None = None
    markers: bool = True
    plates: bool = True
    subject: str = "SYN"
    first_heel_strike: float = 0.25

    def stride_time(self) -> float:
        """Stride time (s).

        Returns
        -------
        float
            ``step_time[0] + step_time[1]`` (s).
        """
        return self.step_time[0] + self.step_time[1]

    def speed(self) -> float:
        """Belt speed (m/s): the given one, or ``(L_left + L_right) / stride``.

        Returns
        -------
        float
            Belt speed (m/s).
        """
        v = (self.step_length[0] + self.step_length[1]) / self.stride_time()
        return v if self.belt_speed is None else self.belt_speed

    def validate(self) -> None:
        """Check the truth describes a trial that can be written.

        Raises
        ------
        ValueError
            On a non-positive pair, a stance fraction ≥ 1, a belt speed off the step
            lengths and times by more than 1 %, a non-integer rate ratio, or an unknown
            direction, plate side, dead plate, valley, duration or first frame.
        """
        for name in (
            "step_length",
            "step_time",
            "stance_fraction",
            "peak_vertical",
            "peak_braking",
            "peak_propulsive",
        ):
            pair = getattr(self, name)
            if len(pair) != 2 or not all(np.isfinite(pair)) or min(pair) <= 0:
                raise ValueError(f"{name} must be two positive numbers (left, right), got {pair!r}")
        if max(self.stance_fraction) >= 1.0:
            raise ValueError("stance_fraction must be below 1 (the foot needs a swing)")
        v = (self.step_length[0] + self.step_length[1]) / self.stride_time()
        if self.belt_speed is not None and abs(self.belt_speed - v) > 0.01 * v:
            raise ValueError(
                f"belt_speed {self.belt_speed:g} m/s disagrees with the step lengths "
                f"and times, which need (L_left + L_right) / stride = {v:.4g} m/s"
            )
        ratio = self.analog_rate / self.point_rate
        if abs(ratio - round(ratio)) > 1e-9 or ratio < 1:
            raise ValueError("analog_rate must be an integer multiple of point_rate")
        if self.walking_direction not in AXES:
            raise ValueError(f"walking_direction must be one of {sorted(AXES)}")
        if sorted(self.plate_sides) != ["left", "right"]:
            raise ValueError("plate_sides must be ('left', 'right') or ('right', 'left')")
        if self.dead_plate not in (None, "left", "right"):
            raise ValueError("dead_plate must be None, 'left' or 'right'")
        if not 0 <= self.vertical_valley < 1:
            raise ValueError("vertical_valley must be in [0, 1)")
        if self.duration <= 0 or self.first_frame < 0:
            raise ValueError("duration must be positive and first_frame >= 0")


@dataclass(frozen=True, repr=False)
class SyntheticTruth(Result):
    """The realised truth of one written trial (file clock, SI).

    Attributes
    ----------
    spec : TrialTruth
        The truth the trial was written from.
    path : str
        The C3D file written.
    belt_speed : float
        Belt speed (m/s).
    t0 : float
        Time of the first frame on the file clock (s).
    duration : float
        Recorded span (s).
    heel_strikes, toe_offs : dict of str to numpy.ndarray
        Side -> event times inside the recording (s, file clock), sorted.
    steps : list of dict
        One record per step whose heel strike is inside the recording (except the first):
        ``side``, ``heel_strike``, ``toe_off`` (s), ``length`` (m), ``time``,
        ``stride_time``, ``stance_time``, ``swing_time`` (s) and ``peak_vertical``,
        ``peak_braking``, ``peak_propulsive`` (N); None where an event needed lies
        outside the recording.
    """

    spec: TrialTruth
    path: str
    belt_speed: float
    t0: float
    duration: float
    heel_strikes: dict[str, np.ndarray]
    toe_offs: dict[str, np.ndarray]
    steps: list[dict[str, Any]] = field(default_factory=list)

    def values(self, key: str, side: str) -> np.ndarray:
        """Realised per-step values of ``key`` for one side (steps fully inside the file).

        Parameters
        ----------
        key : str
            Step-record key, e.g. ``"length"`` or ``"peak_vertical"``.
        side : str
            ``"left"`` or ``"right"``.

        Returns
        -------
        numpy.ndarray, shape (n_steps,)
            The non-None values in step order (units of ``key``).
        """
        return np.array(
            [s[key] for s in self.steps if s["side"] == side and s[key] is not None], float
        )

    def mean(self, key: str, side: str) -> float:
        """Mean realised value of ``key`` for one side.

        Parameters
        ----------
        key, side : str
            As :meth:`values`.

        Returns
        -------
        float
            Mean of :meth:`values` (units of ``key``; NaN when there are none).
        """
        return float(self.values(key, side).mean())

    def to_dict(self) -> dict[str, Any]:
        """The truth as a JSON-ready mapping.

        Returns
        -------
        dict of str to object
            ``spec`` (as a dict), ``path``, ``belt_speed``, ``t0``, ``duration``,
            ``heel_strikes`` and ``toe_offs`` (lists) and ``steps``.
        """
        return {
            "spec": asdict(self.spec),
            "path": self.path,
            "belt_speed": self.belt_speed,
            "t0": self.t0,
            "duration": self.duration,
            "heel_strikes": {s: v.tolist() for s, v in self.heel_strikes.items()},
            "toe_offs": {s: v.tolist() for s, v in self.toe_offs.items()},
            "steps": self.steps,
        }
