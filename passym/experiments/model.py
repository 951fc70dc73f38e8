"""The model released like the measurement, and its error against the measurement.

Angles in rad (absolute, chain convention), time in s from the release, peaks in Hz.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike
from typing_extensions import override

from ..chains.coefficients import ChainCoefficients, coefficients
from ..chains.model import Chain
from ..chains.simulate import chain_rhs, pack
from ..chains.torques import PASSIVE, TorqueModel
from ..core.results import Result
from ..numerics import solve_dense
from .signals import spectrum

if TYPE_CHECKING:
    import pandas as pd


def model_angles(
    chain: Chain | ChainCoefficients,
    theta0: ArrayLike,
    t: ArrayLike,
    *,
    omega0: ArrayLike | None = None,
    torque: TorqueModel = PASSIVE,
    shift: float = 0.0,
    rtol: float = 1e-10,
) -> np.ndarray:
    """The model's angles (len(t), n) rad at times ``t`` (s, ascending, from release).

    The model is released at ``shift`` s from (θ0, ω0); before the release it holds θ0.
    Samples past a failed integration are NaN.

    Parameters
    ----------
    chain : Chain or ChainCoefficients
        The pendulum chain, ``n`` links (or its coefficients).
    theta0 : array_like, shape (n,)
        Release angles (rad).
    t : array_like, shape (m,)
        Sample times (s), ascending.
    omega0 : array_like, shape (n,), optional
        Release angular rates (rad/s); default zero.
    torque : TorqueModel, optional
        Joint torques; default passive (none).
    shift : float, optional
        Release time (s).
    rtol : float, optional
        Relative tolerance of the integrator.

    Returns
    -------
    numpy.ndarray, shape (m, n)
        Absolute link angles (rad).
    """
    c = chain if isinstance(chain, ChainCoefficients) else coefficients(chain)
    n = c.n
    th0 = np.broadcast_to(np.asarray(theta0, float), (n,))
    om0 = np.zeros(n) if omega0 is None else np.broadcast_to(np.asarray(omega0, float), (n,))
    t = np.asarray(t, float)
    tau = t - shift
    out = np.empty((t.size, n))
    before = tau <= 0
    out[before] = th0
    if (~before).any():
        tt = np.concatenate(([0.0], tau[~before]))
        y, _status, _, _ = solve_dense(
            chain_rhs,
            0.0,
            np.concatenate((th0, om0)),
            tt,
            pack(c, torque),
            rtol,
            rtol * 1e-2,
            5_000_000,
        )
        out[~before] = y[1:, :n]
    return out


@dataclass(frozen=True, eq=False, repr=False)
class ModelComparison(Result):
    """One model run against the (filtered, averaged) measurement.

    Attributes
    ----------
    name : str
        Label of the model.
    t : numpy.ndarray, shape (m,)
        Sample times (s).
    theta : numpy.ndarray, shape (m, n)
        Model angles (rad).
    error : numpy.ndarray, shape (m, n)
        Measurement − model (rad).
    peaks : tuple of float
        Spectral peak of each link of the model (Hz).
    agree_tol : float
        Largest |error| counted as agreement (rad).
    """

    name: str
    t: np.ndarray
    theta: np.ndarray
    error: np.ndarray
    peaks: tuple[float, ...]
    agree_tol: float

    @property
    def peak(self) -> float:
        """Spectral peak of link 1 (Hz)."""
        return self.peaks[0]

    def rms(self, until: float | None = None) -> list[float]:
        """RMS error of each link, over the whole record or up to ``until``.

        Parameters
        ----------
        until : float or None, optional
            Last time included (s).

        Returns
        -------
        list of float
            RMS of the finite errors per link (rad).
        """
        e = self.error if until is None else self.error[self.t <= until]
        return [float(np.sqrt(np.nanmean(col**2))) for col in e.T]

    def agree_until(self) -> list[float]:
        """First time |error| exceeds ``agree_tol``, per link.

        Returns
        -------
        list of float
            One time per link (s; the record's end if never).
        """
        out = []
        for col in self.error.T:
            idx = np.flatnonzero(np.abs(np.nan_to_num(col)) > self.agree_tol)
            out.append(float(self.t[idx[0]]) if idx.size else float(self.t[-1]))
        return out

    @override
    def to_dict(self) -> dict[str, Any]:
        """``name``, per-link ``rms_error_rad``, ``max_abs_error_rad``, ``agree_until_s``,
        ``agrees_throughout`` and ``peak_hz``, and ``agree_tol_rad``."""
        return {
            "name": self.name,
            "rms_error_rad": self.rms(),
            "max_abs_error_rad": [float(np.nanmax(np.abs(c))) for c in self.error.T],
            "agree_until_s": self.agree_until(),
            "agree_tol_rad": self.agree_tol,
            "agrees_throughout": [
                bool(np.nanmax(np.abs(c)) <= self.agree_tol) for c in self.error.T
            ],
            "peak_hz": list(self.peaks),
        }

    @override
    def summary(self) -> dict[str, Any]:
        """Name, link 1's rms error (rad), agreement time (s) and peak (Hz)."""
        return {
            "name": self.name,
            "rms_error_rad": self.rms()[0],
            "agree_until_s": self.agree_until()[0],
            "peak_hz": self.peak,
        }

    def to_frame(self) -> pd.DataFrame:
        """The model and its error per sample.

        Returns
        -------
        pandas.DataFrame
            Columns ``t`` (s) and per link ``theta`` and ``error`` (rad).
        """
        import pandas as pd

        cols: dict[str, Any] = {"t": self.t}
        for i in range(self.theta.shape[1]):
            cols[f"theta{i + 1}"] = self.theta[:, i]
            cols[f"error{i + 1}"] = self.error[:, i]
        return pd.DataFrame(cols)


def compare_model(
    name: str, t: np.ndarray, measured: np.ndarray, model: np.ndarray, rate: float, agree_tol: float
) -> ModelComparison:
    """Compare a model run with the measurement.

    Parameters
    ----------
    name, t, agree_tol
        As the attributes of :class:`ModelComparison`.
    measured : numpy.ndarray, shape (m, n)
        Measured (filtered, averaged) angles (rad).
    model : numpy.ndarray, shape (m, n)
        Model angles at the same times (rad).
    rate : float
        Sample rate (Hz), for the model's spectral peaks.

    Returns
    -------
    ModelComparison
        The model, its error and its spectral peaks.
    """
    return ModelComparison(
        name,
        np.asarray(t, float),
        model,
        measured - model,
        tuple(spectrum(col, rate).peak for col in model.T),
        agree_tol,
    )
