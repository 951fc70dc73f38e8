"""The chains chapter's settings, files and helpers (thesis units, table cells, runs)."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from typing import ClassVar

import numpy as np
import sympy as sp

from ...chains.model import Chain
from ...chains.simulate import Trajectory, simulate
from ...chains.torques import PASSIVE, TorqueModel
from ..files import ChapterFiles
from ..html import Markup, escape, para

# -- settings (SI unless named otherwise) ---------------------------------------------------
DURATION = 12.0  # s, the thesis's double-pendulum trial length
RATE = 50.0  # Hz, the thesis's camera frame rate
CHECK_TOL = 0.01  # printed system vs its table
ROUND_TO = (1e-4, 1e-3)  # 0.1 g, 0.1 cm
DESIGN_K, DESIGN_COUNT, DESIGN_SEED = 2, 3, 0
VISCOUS = 5e-4  # N·m·s/rad, the same joint friction on every system
BEARING_ARM = 2e-3  # m, effective friction lever arm of the bearing (torque = arm × load)
DIVERGED = math.radians(1.0)  # rad, "drifted apart" threshold
MEASURED_HZ, MEASURED_SPREAD, MODEL_BELOW = 0.88, 0.04, 0.06  # printed in the thesis (§3.1.3.2)
TABLE_3_1 = {1: 2, 2: 5, 3: 9}  # printed; n = 4 follows the printed recursion

G_CM2, G_CM = 1e7, 1e5  # kg·m² -> g·cm², kg·m -> g·cm


def thesis_unit(name: str) -> tuple[float, str]:
    """The thesis's unit of KMC ``name``.

    Parameters
    ----------
    name : str
        A KMC name (``M…`` or ``G…``).

    Returns
    -------
    tuple of (float, str)
        Factor from SI and the unit: g·cm² for M, g·cm for G.
    """
    return (G_CM2, "g·cm²") if name.startswith("M") else (G_CM, "g·cm")


def thesis_value(name: str, si: float) -> float:
    """KMC ``name``'s SI value ``si`` in the thesis's unit (:func:`thesis_unit`).

    Parameters
    ----------
    name : str
        A KMC name.
    si : float
        Its value in SI (kg·m² or kg·m).

    Returns
    -------
    float
        The value in g·cm² or g·cm.
    """
    return si * thesis_unit(name)[0]


# -- output helpers -------------------------------------------------------------------------
class Out(ChapterFiles):
    """The chains chapter's files, under ``root/chains``."""

    FOLDER: ClassVar[str] = "chains"

    def csv_note(self, *names: str) -> Markup:
        """A note naming the data files behind a section.

        Parameters
        ----------
        *names : str
            File names, relative to :attr:`dir`.

        Returns
        -------
        Markup
            A "Data: chains/…" paragraph.
        """
        return para(f"Data: {', '.join('chains/' + n for n in names)}", class_="note")


def pct(x: float) -> str:
    """A relative difference as a signed percentage with 3 decimals.

    Parameters
    ----------
    x : float
        The fraction.

    Returns
    -------
    str
        E.g. ``"+0.123 %"``.
    """
    return f"{100 * x:+.3f} %"


def expr_html(expr: sp.Expr) -> Markup:
    """A sympy expression with sub/superscripts: ``l_11**2*m_11`` -> l₁₁²·m₁₁ in HTML.

    Parameters
    ----------
    expr : sympy.Expr
        The expression.

    Returns
    -------
    Markup
        Its HTML.
    """
    s = escape(str(expr))
    s = s.replace("**", "^")
    s = s.replace("*", "·")
    s = re.sub(r"\^(\d+)", r"<sup>\1</sup>", s)
    s = re.sub(r"([A-Za-z]+)_([0-9,]+)", r"\1<sub>\2</sub>", s)
    return Markup(s)


# -- simulation helpers ---------------------------------------------------------------------
def run(
    chain: Chain,
    theta0_deg: Sequence[float],
    name: str | None = None,
    torque: TorqueModel = PASSIVE,
) -> Trajectory:
    """Release ``chain`` from rest at ``theta0_deg`` (deg); :data:`DURATION` s at :data:`RATE` Hz.

    Parameters
    ----------
    chain : passym.chains.model.Chain
        The system.
    theta0_deg : sequence of float
        Absolute release angle of each link (deg, from the downward vertical).
    name : str, optional
        Name of the run; default ``chain.name``.
    torque : passym.chains.torques.TorqueModel, optional
        Joint torques (default none: a passive run).

    Returns
    -------
    passym.chains.simulate.Trajectory
        The run, sampled at :data:`RATE` Hz.

    Raises
    ------
    RuntimeError
        If the integration fails.
    """
    tr = simulate(
        chain,
        np.radians(theta0_deg),
        duration=DURATION,
        rate=RATE,
        torque=torque,
        name=name or chain.name,
    )
    if not tr.ok:
        raise RuntimeError(f"simulation of {tr.name} failed: {tr.message}")
    return tr


def first_exceed(tr: Trajectory, ref: Trajectory, level: float = DIVERGED) -> float:
    """First time (s) any |Δθ| exceeds ``level`` rad; NaN when it never does.

    Parameters
    ----------
    tr : passym.chains.simulate.Trajectory
        The run.
    ref : passym.chains.simulate.Trajectory
        The reference run, sampled at the same times.
    level : float, optional
        Threshold on the largest |Δθ| over the links (rad).

    Returns
    -------
    float
        The first sample time (s) beyond ``level``, or NaN.
    """
    d = np.max(np.abs(tr.theta - ref.theta), axis=1)
    idx = np.flatnonzero(d > level)
    return float(tr.t[idx[0]]) if idx.size else float("nan")


def traj_csv(out: Out, name: str, trajs: Sequence[Trajectory]) -> str:
    """Write the angles of runs sampled at the same times as one CSV (deg).

    Parameters
    ----------
    out : Out
        The chapter's files.
    name : str
        CSV file name.
    trajs : sequence of Trajectory
        The runs.

    Returns
    -------
    str
        The file's path relative to the report.
    """
    header = ["t (s)"] + [
        f"{tr.name} theta{i + 1} (deg)" for tr in trajs for i in range(tr.theta.shape[1])
    ]
    cols = [trajs[0].t] + [
        np.degrees(tr.theta[:, i]) for tr in trajs for i in range(tr.theta.shape[1])
    ]
    rows = np.column_stack(cols).tolist()
    return out.csv(name, header, rows)


def params_rows(chain: Chain) -> list[list[object]]:
    """One row per point mass of ``chain`` (columns :data:`PARAM_HEADER`; g, cm).

    Parameters
    ----------
    chain : Chain
        The system, named in the first column.

    Returns
    -------
    list of list
        The rows (NaN link length on the last link).
    """
    rows = []
    for i, link in enumerate(chain.links):
        for p, q in enumerate(link.masses):
            rows.append(
                [
                    chain.name,
                    f"link {i + 1}",
                    f"m{i + 1}{p + 1}",
                    q.mass * 1e3,
                    f"l{i + 1}{p + 1}",
                    q.along * 1e2,
                    link.length * 1e2 if link.length is not None else float("nan"),
                ]
            )
    return rows


PARAM_HEADER = [
    "system",
    "link",
    "mass",
    "mass (g)",
    "position",
    "from pivot (cm)",
    "link length (cm)",
]
