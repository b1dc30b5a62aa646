"""The exceptions of pysmooth and the one mapping from C error codes to them.

Every wrapper of a C function, on the mesh side and the grid side alike,
passes the returned code to ``check``:

- bad arguments (``PS_EINVAL``, ``PS_EINDEX``, ``PS_ENONFINITE``,
  ``PS_ENOTTRI``, ``PS_EDEGENERATE``) raise ``ValueError``;
- ``PS_ECANCELLED`` (a progress callback asked to stop) raises
  ``CancelledError``;
- ``PS_ENOMEM`` raises ``MemoryError``;
- anything else (``PS_ENULL``, ``PS_ECAPACITY``: a broken contract between
  Python and C) raises ``PysmoothError``.
"""

from .kernels import ffi, lib


class PysmoothError(RuntimeError):
    """An error reported by the C library that is not a bad argument."""


class CancelledError(PysmoothError):
    """The progress callback asked a long computation to stop."""


_VALUE_ERRORS = frozenset(
    {lib.PS_EINVAL, lib.PS_EINDEX, lib.PS_ENONFINITE, lib.PS_ENOTTRI, lib.PS_EDEGENERATE}
)


def strerror(code):
    """The C library's sentence for an error code."""
    return ffi.string(lib.ps_strerror(code)).decode()


def check(code, what):
    """Raise the exception that matches a ``PS_E*`` code (no-op for PS_OK).

    ``what`` names the operation; the message is ``"what: sentence"``."""
    if code == lib.PS_OK:
        return
    message = f"{what}: {strerror(code)}"
    if code in _VALUE_ERRORS:
        raise ValueError(message)
    if code == lib.PS_ECANCELLED:
        raise CancelledError(message)
    if code == lib.PS_ENOMEM:
        raise MemoryError(message)
    raise PysmoothError(message)
