"""Joint friction fitted to a measured decay (what it means for matched systems: :mod:`.bearing`).

The undamped model drifts from the measurement (thesis Fig. 3.4: "the amplitude and period
decrease over time for the actual systems"). :func:`fit_friction` finds the joint torques of
:mod:`passym.chains.torques` — viscous ``c_j`` (N·m·s/rad), Coulomb ``μ_j`` (N·m) and,
optionally, quadratic air drag ``k_i`` (N·m·s²/rad²) — that make the simulated trajectory
match the measured one, by ``scipy.optimize.least_squares`` on the angle residuals
(model − measurement, rad, every valid sample of every link). The release angles (and, if
asked, a release-time shift) are fitted alongside as nuisance parameters, since the measured
release state carries its own error.

Uncertainty: ``cov = s² (JᵀJ)⁻¹`` with ``J`` the Jacobian of the residuals at the optimum and
``s² = Σr² / (m − p)``; the intervals are ``± t_{(1+conf)/2, m−p} √diag(cov)``. They assume
independent residuals; when the residuals are correlated (model error, a filtered record) the
report gives the lag-1 autocorrelation ρ and the AR(1) widening factor √((1+ρ)/(1−ρ)).
With independent residuals they are calibrated: over 200 simulated 10 s releases with white
noise and known coefficients, the 95 % intervals of the torques, the release angle and the
shift held the truth 93-96 % of the time, the standardised errors' SD 0.95-1.03
(``tests/test_experiments.py``).

Parameters are scaled to order one inside the fit (viscous by 1 % of critical damping
2·M_jj·ω, Coulomb and drag by 1 % of the joint's largest gravity torque g·G_j), so the
finite-difference steps are meaningful.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import least_squares
from scipy.stats import t as student_t
from typing_extensions import override

from ..chains.coefficients import coefficients
from ..chains.frequencies import small_angle_frequencies
from ..chains.model import Chain
from ..chains.torques import TorqueModel
from ..core.errors import InputError
from ..core.results import Result
from .bearing import SameBearingRun, amplitude, bearing_torque, joint_loads, same_bearing_runs
from .model import model_angles

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "UNITS",
    "FitStatus",
    "FrictionFit",
    "SameBearingRun",
    "amplitude",
    "bearing_torque",
    "fit_friction",
    "joint_loads",
    "same_bearing_runs",
]

UNITS = {
    "viscous": "N*m*s/rad",
    "coulomb": "N*m",
    "drag": "N*m*s^2/rad^2",
    "theta0": "rad",
    "shift": "s",
}


def _unit(name: str) -> str:
    """The :data:`UNITS` entry of a parameter name (``viscous1``, ``theta0_2_t1``...)."""
    if name.startswith(("theta0", "shift")):
        return UNITS["theta0" if name.startswith("theta0") else "shift"]
    return UNITS.get(name.rstrip("0123456789"), "")


class FitStatus(enum.StrEnum):
    """How ``scipy.optimize.least_squares`` ended; ``--json`` also gives its integer code.

    The converged ones are the tolerances that stopped it (``gtol``, ``ftol``, ``xtol``,
    ``ftol and xtol``); ``max evaluations`` and ``improper input`` are failures.
    """

    IMPROPER_INPUT = "improper input"
    MAX_EVALUATIONS = "max evaluations"
    GTOL = "gtol"
    FTOL = "ftol"
    XTOL = "xtol"
    FTOL_AND_XTOL = "ftol and xtol"

    @classmethod
    def from_scipy(cls, code: int) -> FitStatus:
        """The status of scipy's integer code (-1 to 4).

        Parameters
        ----------
        code : int
            ``OptimizeResult.status`` of ``least_squares``.

        Returns
        -------
        FitStatus
            The member for that code.
        """
        return _SCIPY_ORDER[code + 1]

    @property
    def code(self) -> int:
        """scipy's integer code (-1 to 4)."""
        return _SCIPY_ORDER.index(self) - 1

    @property
    def converged(self) -> bool:
        """Whether a tolerance stopped the fit (scipy code > 0)."""
        return self.code > 0


_SCIPY_ORDER = list(FitStatus)


@dataclass(frozen=True, eq=False, repr=False)
class FrictionFit(Result):
    """Fitted torques with standard errors and confidence intervals (SI).

    Attributes
    ----------
    names : tuple of str
        Parameter names, e.g. ``viscous1``, ``coulomb1``, ``drag1``, ``theta0_1``,
        ``shift`` (``_t<j>`` suffixes for the nuisance parameters of several trials).
    values : numpy.ndarray, shape (p,)
        Fitted values in the units of :data:`UNITS` (``theta0_*`` are corrections to the
        given release angles, rad; ``shift*`` release-time shifts, s).
    stderr : numpy.ndarray, shape (p,)
        Standard errors, same units.
    ci_low, ci_high : numpy.ndarray, shape (p,)
        Confidence interval bounds at ``confidence``.
    confidence : float
        Confidence level of the intervals, in (0, 1).
    correlation : numpy.ndarray, shape (p, p)
        Correlation matrix of the estimates.
    torque : TorqueModel
        The fitted joint torques.
    theta0 : numpy.ndarray, shape (n,) or (k, n)
        Fitted release angles (rad), one row per trial when ``k`` > 1.
    shift : float or numpy.ndarray, shape (k,)
        Fitted release-time shift(s) (s; 0 unless fitted): the model is released at ``shift``.
    rms_start : float
        RMS residual of the undamped model from the given release state (rad).
    rms : float
        RMS residual at the optimum (rad).
    dof : int
        Residual degrees of freedom, valid samples minus parameters.
    lag1 : float
        Lag-1 autocorrelation of the residuals.
    status : FitStatus
        The solver's status (converged when positive).
    message : str
        Its message.
    nfev : int
        Residual evaluations.
    """

    names: tuple[str, ...]
    values: np.ndarray
    stderr: np.ndarray
    ci_low: np.ndarray
    ci_high: np.ndarray
    confidence: float
    correlation: np.ndarray
    torque: TorqueModel
    theta0: np.ndarray
    shift: float | np.ndarray
    rms_start: float
    rms: float
    dof: int
    lag1: float
    status: FitStatus
    message: str
    nfev: int

    @property
    def widening(self) -> float:
        """AR(1) factor by which correlated residuals would widen the intervals.

        Returns
        -------
        float
            ``sqrt((1 + r) / (1 - r))`` with ``r`` = :attr:`lag1` clipped to [0, 0.999].
        """
        r = min(max(self.lag1, 0.0), 0.999)
        return math.sqrt((1 + r) / (1 - r))

    def value(self, name: str) -> float:
        """The fitted value of one parameter.

        Parameters
        ----------
        name : str
            One of :attr:`names`.

        Returns
        -------
        float
            The value, in the units of :data:`UNITS`.
        """
        return float(self.values[self.names.index(name)])

    def interval(self, name: str) -> tuple[float, float]:
        """The confidence interval of one parameter.

        Parameters
        ----------
        name : str
            A parameter, e.g. ``"viscous1"`` or ``"theta0_1"``.

        Returns
        -------
        tuple of float
            ``(low, high)`` at :attr:`confidence`, units of :data:`UNITS`.
        """
        i = self.names.index(name)
        return float(self.ci_low[i]), float(self.ci_high[i])

    @override
    def to_dict(self) -> dict[str, Any]:
        """``parameters`` (value, stderr, ci and unit of each), the confidence level,
        correlation matrix (4 decimals), RMS residuals (rad) and improvement, dof, residual
        autocorrelation and interval widening, solver status, message, evaluations and the
        method."""
        params = {
            nm: {
                "value": float(self.values[i]),
                "stderr": float(self.stderr[i]),
                "ci": [float(self.ci_low[i]), float(self.ci_high[i])],
                "unit": _unit(nm),
            }
            for i, nm in enumerate(self.names)
        }
        return {
            "parameters": params,
            "confidence": self.confidence,
            "correlation": np.round(self.correlation, 4).tolist(),
            "rms_residual_rad": self.rms,
            "rms_undamped_rad": self.rms_start,
            "improvement": self.rms_start / self.rms if self.rms > 0 else float("inf"),
            "dof": self.dof,
            "residual_lag1_autocorrelation": self.lag1,
            "ci_widening_if_ar1": self.widening,
            "status": self.status.value,
            "scipy_status": self.status.code,
            "message": self.message,
            "evaluations": self.nfev,
            "method": "least squares on the simulated trajectory (scipy least_squares, "
            "trf); covariance s^2 (J^T J)^-1",
        }

    @override
    def summary(self) -> dict[str, Any]:
        """Status, the torque coefficients' values, RMS residuals (rad) and dof."""
        out: dict[str, Any] = {"status": self.status.value}
        out.update(
            {nm: self.value(nm) for nm in self.names if not nm.startswith(("theta0", "shift"))}
        )
        out.update({"rms_rad": self.rms, "rms_undamped_rad": self.rms_start, "dof": self.dof})
        return out

    def to_frame(self) -> pd.DataFrame:
        """The parameters as a table, one row each.

        Returns
        -------
        pandas.DataFrame
            Index ``parameter``; columns ``value``, ``stderr``, ``ci_low``, ``ci_high`` (the
            units of ``unit``) and ``unit``.
        """
        import pandas as pd

        return pd.DataFrame(
            {
                "value": self.values,
                "stderr": self.stderr,
                "ci_low": self.ci_low,
                "ci_high": self.ci_high,
                "unit": [_unit(nm) for nm in self.names],
            },
            index=pd.Index(self.names, name="parameter"),
        )


def _scales(chain: Chain) -> dict[str, np.ndarray]:
    c = coefficients(chain)
    w = 2 * math.pi * float(small_angle_frequencies(c)[0])
    grav = c.gravity * np.abs(c.Gs)
    return {
        "viscous": 0.01 * 2 * np.diag(c.Mc) * w,
        "coulomb": 0.01 * grav,
        "drag": 0.01 * grav / w**2,
    }


def fit_friction(
    chain: Chain,
    t: ArrayLike,
    theta: ArrayLike,
    theta0: ArrayLike,
    omega0: ArrayLike | None = None,
    *,
    viscous: bool = True,
    coulomb: bool = True,
    drag: bool = False,
    fit_theta0: bool = True,
    fit_shift: bool = True,
    coulomb_eps: float = 1e-3,
    confidence: float = 0.95,
    rtol: float = 1e-9,
) -> FrictionFit:
    """Fit joint friction so the model from (θ0, ω0) matches the measured angles.

    ``t`` (m,) s from the release; ``theta`` (m, n) rad for one record, or (k, m, n) for k
    trials fitted *jointly* — shared friction, each trial from its own release angles
    ``theta0`` (k, n) (and ``omega0``). Fitting the trials rather than their average matters:
    trials released at slightly different angles swing at slightly different frequencies
    (the period depends on the amplitude), drift out of phase, and their average decays
    faster than any of them, which a fit to the average would read as extra friction.

    ``viscous``, ``coulomb`` and ``drag`` choose the torque terms (one coefficient per joint /
    link); ``fit_theta0`` and ``fit_shift`` add each trial's release angles and release-time
    shift as nuisance parameters. Both are on by default: a release instant found to a tenth
    of a frame (2 ms at 50 frames/s) still puts the model ~0.6° out of phase with a 90° swing,
    and left unfitted that error is absorbed by the friction terms. NaN samples are skipped.

    Parameters
    ----------
    chain : Chain
        The pendulum chain, ``n`` links.
    t : array_like, shape (m,)
        Sample times from the release (s).
    theta : array_like, shape (m, n) or (k, m, n)
        Measured absolute link angles (rad); NaN where lost.
    theta0 : array_like, shape (n,) or (k, n)
        Release angles (rad), per trial.
    omega0 : array_like, shape (n,) or (k, n), optional
        Release angular rates (rad/s); default zero.
    viscous : bool, optional
        Fit a viscous coefficient per joint (N m s/rad).
    coulomb : bool, optional
        Fit a Coulomb friction torque per joint (N m).
    drag : bool, optional
        Fit a quadratic drag coefficient per link (N m s²/rad²).
    fit_theta0 : bool, optional
        Fit each trial's release angles as nuisance parameters.
    fit_shift : bool, optional
        Fit each trial's release-time shift as a nuisance parameter.
    coulomb_eps : float, optional
        Smoothing rate of the Coulomb term (rad/s), see :class:`TorqueModel`.
    confidence : float, optional
        Confidence level of the intervals, in (0, 1).
    rtol : float, optional
        Relative tolerance of the integrator.

    Returns
    -------
    FrictionFit
        Fitted torques with standard errors, intervals and diagnostics.

    Raises
    ------
    InputError
        If no torque term is chosen, ``confidence`` is outside (0, 1), or there are not
        more valid samples than parameters.
    """
    n = chain.n
    t = np.asarray(t, float)
    theta = np.asarray(theta, float)
    if theta.ndim == 2:
        theta = theta[None]
    k_tr = theta.shape[0]
    theta = theta.reshape(k_tr, t.size, n)
    th0 = np.array(np.broadcast_to(np.asarray(theta0, float).reshape(-1, n), (k_tr, n)))
    om0 = (
        np.zeros((k_tr, n))
        if omega0 is None
        else np.array(np.broadcast_to(np.asarray(omega0, float).reshape(-1, n), (k_tr, n)))
    )
    if not (viscous or coulomb or drag):
        raise InputError("--fit", "", "choose at least one of viscous, coulomb, drag")
    if not 0 < confidence < 1:
        raise InputError("--confidence", "", f"must be between 0 and 1, got {confidence}")
    ok = np.isfinite(theta)
    sc = _scales(chain)
    names: list[str] = []
    scale_l: list[float] = []
    x0: list[float] = []
    lo: list[float] = []
    hi: list[float] = []
    owner: list[int] = []  # the trial a nuisance parameter belongs to (-1: shared)
    for kind, on in (("viscous", viscous), ("coulomb", coulomb), ("drag", drag)):
        if on:
            for j in range(n):
                names.append(f"{kind}{j + 1}")
                scale_l.append(sc[kind][j])
                x0.append(1.0 if kind != "drag" else 0.5)
                lo.append(0.0)
                hi.append(np.inf)
                owner.append(-1)
    n_torque = len(names)

    def _tag(j: int) -> str:
        return "" if k_tr == 1 else f"_t{j + 1}"

    for j in range(k_tr):
        if fit_theta0:
            for i in range(n):
                names.append(f"theta0_{i + 1}{_tag(j)}")
                scale_l.append(0.01)
                x0.append(0.0)
                lo.append(-20.0)
                hi.append(20.0)
                owner.append(j)
        if fit_shift:
            names.append(f"shift{_tag(j)}")
            scale_l.append(0.01)
            x0.append(0.0)
            lo.append(-10.0)
            hi.append(10.0)
            owner.append(j)
    scale = np.array(scale_l)
    m, p = int(ok.sum()), len(names)
    if m <= p:
        raise InputError("angles", "", f"{m} valid samples cannot fit {p} parameters")
    per_trial = (n if fit_theta0 else 0) + (1 if fit_shift else 0)

    def _unpack(x: NDArray[np.float64]) -> tuple[TorqueModel, np.ndarray, np.ndarray]:
        phys = x * scale
        vals = {kind: np.zeros(n) for kind in ("viscous", "coulomb", "drag")}
        for nm, v in zip(names[:n_torque], phys[:n_torque], strict=True):
            vals[nm.rstrip("0123456789")][int(nm.lstrip("abcdefghijklmnopqrstuvwxyz")) - 1] = v
        torque = TorqueModel(
            viscous=tuple(vals["viscous"]),
            coulomb=tuple(vals["coulomb"]),
            drag=tuple(vals["drag"]),
            coulomb_eps=coulomb_eps,
        )
        starts, shifts = th0.copy(), np.zeros(k_tr)
        for j in range(k_tr):
            q = n_torque + j * per_trial
            if fit_theta0:
                starts[j] += phys[q : q + n]
                q += n
            if fit_shift:
                shifts[j] = phys[q]
        return torque, starts, shifts

    c = coefficients(chain)

    def _resid(x: NDArray[np.float64]) -> np.ndarray:
        torque, starts, shifts = _unpack(x)
        parts = []
        for j in range(k_tr):
            model = model_angles(
                c, starts[j], t, omega0=om0[j], torque=torque, shift=shifts[j], rtol=rtol
            )
            parts.append((model - theta[j])[ok[j]])
        r = np.concatenate(parts)
        return np.where(np.isfinite(r), r, 1e3)

    r_start = np.concatenate(
        [
            (model_angles(c, th0[j], t, omega0=om0[j], rtol=rtol) - theta[j])[ok[j]]
            for j in range(k_tr)
        ]
    )
    rms_start = float(np.sqrt(np.mean(r_start**2)))
    # each trial's nuisance parameters move only that trial's residuals: a sparse Jacobian
    rows_of = np.repeat(np.arange(k_tr), ok.reshape(k_tr, -1).sum(axis=1))
    sparsity = np.array([[True] * m if o < 0 else list(rows_of == o) for o in owner]).T
    opts: dict[str, Any] = dict(
        bounds=(np.array(lo), np.array(hi)),
        method="trf",
        jac="3-point",
        diff_step=1e-3,
        x_scale=1.0,
        xtol=1e-10,
        ftol=1e-12,
        gtol=1e-10,
        max_nfev=100 * p,
    )
    if k_tr > 1 and per_trial:
        opts["jac_sparsity"] = sparsity
    res = least_squares(_resid, np.array(x0), **opts)
    J = res.jac.toarray() if hasattr(res.jac, "toarray") else np.asarray(res.jac)
    dof = m - p
    s2 = 2 * res.cost / dof
    JtJ = J.T @ J
    try:
        cov_nd = s2 * np.linalg.inv(JtJ)
    except np.linalg.LinAlgError:
        cov_nd = s2 * np.linalg.pinv(JtJ)
    cov = cov_nd * np.outer(scale, scale)
    se = np.sqrt(np.clip(np.diag(cov), 0, None))
    d = np.where(se > 0, se, 1.0)
    corr = cov / np.outer(d, d)
    q = float(student_t.ppf((1 + confidence) / 2, dof))
    vals = res.x * scale
    torque, starts, shifts = _unpack(res.x)
    r = res.fun
    lag1 = float(np.corrcoef(r[:-1], r[1:])[0, 1]) if r.size > 3 and np.std(r) > 0 else 0.0
    return FrictionFit(
        tuple(names),
        vals,
        se,
        vals - q * se,
        vals + q * se,
        confidence,
        corr,
        torque,
        starts if k_tr > 1 else starts[0],
        shifts if k_tr > 1 else float(shifts[0]),
        rms_start,
        float(np.sqrt(np.mean(r**2))),
        dof,
        lag1,
        FitStatus.from_scipy(int(res.status)),
        str(res.message),
        int(res.nfev),
    )
