"""Chain benchmarks: right-hand-side evaluations per second and a 12 s double-pendulum run.

Each compiled figure is measured beside the naive route in the same run: a plain
``scipy.integrate.solve_ivp`` driven by a Python lambda that builds M, N, G with NumPy.
Writes JSON (``--out``); prints it too.

    python benchmarks/bench_chain.py --out benchmarks/results/chain.json
"""

from __future__ import annotations

import argparse
import json
import platform
from importlib.resources import files
from pathlib import Path

import numpy as np
from numba import njit
from scipy.integrate import solve_ivp

from passym.bench.walker import numpy_rhs_factory, timed
from passym.chains.coefficients import coefficients
from passym.chains.io import load_chain
from passym.chains.simulate import chain_rhs, pack, simulate
from passym.chains.two_link import two_link_rhs
from passym.core.files import write_atomic


@njit(cache=True)
def _loop(rhs, p, y0, count):
    """``count`` calls of the compiled ``rhs`` (specialised on it) at nearby states."""
    out = np.empty_like(y0)
    y = y0.copy()
    acc = 0.0
    for k in range(count):
        y[0] = y0[0] + 1e-9 * k
        rhs(0.0, y, p, out)
        acc += out[-1]
    return acc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results/chain.json"))
    ap.add_argument("--seconds", type=float, default=2.0, help="time budget per measurement")
    args = ap.parse_args()

    chain = load_chain(files("passym") / "examples" / "chains" / "table3_3_system2.toml")
    c = coefficients(chain)
    p = pack(c)
    y0 = np.array([np.pi / 2, 0.0, 0.0, 0.0])
    py_rhs = numpy_rhs_factory(c)

    # -- RHS evaluations per second ------------------------------------------------------
    out = np.empty(4)
    chain_rhs(0.0, y0, p, out)  # compile / load cache
    assert np.allclose(out, py_rhs(0.0, y0), rtol=1e-12, atol=1e-12)
    count = 200_000
    _loop(chain_rhs, p, y0, 10)
    t_loop, _ = timed(lambda: _loop(chain_rhs, p, y0, count), args.seconds)
    _loop(two_link_rhs, p, y0, 10)
    t_two, _ = timed(lambda: _loop(two_link_rhs, p, y0, count), args.seconds)
    t_call, _ = timed(lambda: [chain_rhs(0.0, y0, p, out) for _ in range(2000)], args.seconds)
    t_py, _ = timed(lambda: [py_rhs(0.0, y0) for _ in range(2000)], args.seconds)
    rhs = {
        "compiled_in_loop_per_s": count / t_loop,
        "two_link_specialised_in_loop_per_s": count / t_two,  # what simulate() uses here
        "compiled_called_from_python_per_s": 2000 / t_call,
        "python_numpy_lambda_per_s": 2000 / t_py,
        "ratio_compiled_vs_python": (count / t_loop) / (2000 / t_py),
    }

    # -- 12 s double pendulum at rtol 1e-10, 50 Hz output ---------------------------------
    rtol, atol = 1e-10, 1e-12
    t_eval = np.arange(0, 12.0 + 1e-12, 1 / 50)
    ours = simulate(c, y0[:2], duration=12.0, rate=50, rtol=rtol, atol=atol)  # warm
    t_ours, _ = timed(
        lambda: simulate(c, y0[:2], duration=12.0, rate=50, rtol=rtol, atol=atol), args.seconds
    )

    def naive():
        return solve_ivp(
            py_rhs, (0, 12.0), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol
        )

    ref = naive()
    t_naive, _ = timed(naive, args.seconds)
    # both runs integrate a chaotic system at the same tolerance: they agree to the
    # accumulated global error, which grows with the Lyapunov exponent over 12 s
    diff = float(np.max(np.abs(ref.y[:2].T - ours.theta)))
    sim = {
        "rtol": rtol,
        "atol": atol,
        "duration_s": 12.0,
        "samples": int(t_eval.size),
        "passym_seconds": t_ours,
        "solve_ivp_python_seconds": t_naive,
        "ratio": t_naive / t_ours,
        "passym_steps": ours.n_steps,
        "solve_ivp_rhs_calls": int(ref.nfev),
        "passym_rhs_calls": ours.n_rhs,
        "max_angle_difference_rad": diff,
    }
    result = {
        "benchmark": "chain",
        "machine": platform.machine(),
        "python": platform.python_version(),
        "rhs": rhs,
        "double_pendulum_12s": sim,
    }
    text = json.dumps(result, indent=2)
    write_atomic(args.out, text + "\n")
    print(text)


if __name__ == "__main__":
    main()
