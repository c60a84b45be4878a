"""The one base of every refusal tdfg makes.

Every error tdfg raises for bad input, an unstable design or a diverging run derives from
:class:`TdfgError`, so a caller (the command line among them) catches one type. The message names
the key or option and the reason.
"""

from __future__ import annotations


class TdfgError(Exception):
    """Base of every tdfg refusal: invalid input, an unstable design, a run that diverged.

    Catch this one type for all of them; its message names the key or option and the reason. The
    command line prints it as one line and exits 2.
    """


class TdfgValueError(TdfgError, ValueError):
    """An input that is refused; also a ``ValueError`` for callers that catch that."""
