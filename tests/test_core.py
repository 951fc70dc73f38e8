"""The core helpers: eq. 3.29 asymmetry, result objects, atomic outputs that honour the umask."""

from __future__ import annotations

import math
import os
import stat
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from passym.core.files import publish, temp_beside, write_atomic
from passym.core.results import Result
from passym.core.symmetry import asymmetry, asymmetry_array

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


@given(finite, finite)
@example(0.0, 5e-324)  # a subnormal sum: halving it first would underflow to a zero mean
def test_asymmetry_is_antisymmetric_and_matches_the_formula(a: float, b: float) -> None:
    value = asymmetry(a, b)
    if a == b:
        assert value == 0.0
    elif a + b == 0.0:
        assert math.isnan(value)
    else:
        # the thesis's eq. 3.29 written out independently: difference over the mean
        assert value == pytest.approx((a - b) * 2.0 / (a + b), rel=1e-12)
        assert asymmetry(b, a) == pytest.approx(-value, rel=1e-12)
        assert asymmetry(a, b, percent=True) == pytest.approx(100.0 * value, rel=1e-12)


@pytest.mark.parametrize("a, b", [(None, 1.0), (1.0, None), (math.nan, 1.0), (1.0, math.inf)])
def test_asymmetry_of_missing_values_is_nan(a: float | None, b: float | None) -> None:
    assert math.isnan(asymmetry(a, b))


def test_asymmetry_array_agrees_with_the_scalar_function() -> None:
    a = np.array([1.0, 0.0, 2.0, math.nan, -1.0, 3.0])
    b = np.array([1.0, 0.0, 1.0, 1.0, 1.0, 0.0])
    expected = [asymmetry(x, y) for x, y in zip(a, b, strict=True)]
    np.testing.assert_array_equal(asymmetry_array(a, b), expected)


class _Status(StrEnum):
    OK = "ok"


@dataclass(frozen=True, repr=False)
class _Example(Result):
    status: _Status
    value: float
    samples: list[float]


def test_result_dict_repr_and_html() -> None:
    r = _Example(_Status.OK, 1.25, [1.0] * 1000)
    assert r.to_dict() == {"status": "ok", "value": 1.25, "samples": [1.0] * 1000}
    assert repr(r) == "_Example(status=ok, value=1.25)"
    assert "<table>" in r._repr_html_() and "1.25" in r._repr_html_()


@pytest.mark.parametrize("mask", [0o022, 0o077])
def test_outputs_get_the_umask_permissions(tmp_path: os.PathLike[str], mask: int) -> None:
    old = os.umask(mask)
    try:
        out = write_atomic(os.path.join(tmp_path, "a.csv"), "x\n")
        tmp = temp_beside(os.path.join(tmp_path, "b.png"), ".png")
        tmp.write_bytes(b"png")
        other = publish(tmp, os.path.join(tmp_path, "b.png"))
    finally:
        os.umask(old)
    for p in (out, other):
        assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~mask
    assert sorted(os.listdir(tmp_path)) == ["a.csv", "b.png"]  # no temporary left behind
