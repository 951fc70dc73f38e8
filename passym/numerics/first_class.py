"""Compiled functions handed to kernels by address, cheaply.

Kernels take right-hand sides and guards as first-class function arguments
(:data:`~passym.numerics.dop853.RHS_TYPE`, :data:`~passym.numerics.dop853.GUARD_TYPE`) so
that they can be cached. Passing a numba dispatcher there costs, *on every call*, a lookup
of its compiled overload and of its machine-code address (about 60 µs per function
argument, 0.25 ms for a walker batch call): noticeable when a search makes thousands of
small batch calls. :class:`CompiledFunction` does those lookups once and implements numba's
wrapper-address protocol, so a call hands over a stored integer instead (measured: 0.25 ms
→ 0.09 ms of fixed cost per batch call, the same throughput). :func:`by_address` makes one
per (function, signature) and is applied by :func:`~passym.numerics.dop853.solve_dense`,
:func:`~passym.numerics.dop853.solve_to_event`, the walker step and the batch kernels
(a 20-step ``gait.walk``: 10.2 → 6.5 ms).
"""

from __future__ import annotations

from functools import cache
from typing import Any

from numba.core.registry import CPUDispatcher
from numba.core.types import WrapperAddressProtocol

__all__ = ["CompiledFunction", "by_address"]


class CompiledFunction(WrapperAddressProtocol):
    """A numba-compiled function of one signature, passed to kernels by its address.

    Parameters
    ----------
    dispatcher : numba.core.registry.CPUDispatcher
        An ``@njit`` function; it is compiled for ``sig`` (or loaded from the cache) here.
    sig : numba.core.typing.templates.Signature
        The signature kernels expect (e.g. :data:`~passym.numerics.dop853.RHS_SIG`).

    Attributes
    ----------
    dispatcher : numba.core.registry.CPUDispatcher
        The function (kept alive: its machine code must outlive the address).

    Notes
    -----
    The address is that of the function's C-callable wrapper, the same one numba itself
    uses when a dispatcher is passed as a first-class function.
    """

    def __init__(self, dispatcher: Any, sig: Any) -> None:
        self.dispatcher = dispatcher
        self._sig = sig
        if tuple(sig.args) not in dispatcher.overloads:
            dispatcher.compile(tuple(sig.args))
        cres = dispatcher.get_compile_result(sig)
        self._address = int(
            cres.library.get_pointer_to_function(cres.fndesc.llvm_cfunc_wrapper_name)
        )

    def __wrapper_address__(self) -> int:
        """The address of the compiled wrapper.

        Returns
        -------
        int
            A pointer value, valid while :attr:`dispatcher` lives.
        """
        return self._address

    def signature(self) -> Any:
        """The signature the address is compiled for.

        Returns
        -------
        numba.core.typing.templates.Signature
            As given.
        """
        return self._sig

    def __call__(self, *args: Any) -> Any:
        """Call the function from Python (through the dispatcher).

        Parameters
        ----------
        *args : Any
            The function's arguments.

        Returns
        -------
        Any
            What the function returns.
        """
        return self.dispatcher(*args)


@cache
def by_address(function: Any, sig: Any) -> Any:
    """``function`` as a :class:`CompiledFunction` for ``sig``, made once per pair.

    Parameters
    ----------
    function : numba dispatcher or any first-class function value
        An ``@njit`` function; anything else (a :class:`CompiledFunction`, a ``cfunc``) is
        returned unchanged.
    sig : numba.core.typing.templates.Signature
        The signature kernels expect.

    Returns
    -------
    CompiledFunction or object
        What to pass to a kernel.
    """
    if isinstance(function, CPUDispatcher):
        return CompiledFunction(function, sig)
    return function
