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


def deprecated_alias(module: str, namespace: dict, renamed: dict[str, str], name: str):
    """The function a module's former name refers to, with a DeprecationWarning (a module's
    ``__getattr__`` body: one name per function, its former name kept for a while).

    Parameters
    ----------
    module : str
        the module's name (``__name__``).
    namespace : dict
        the module's ``globals()``.
    renamed : dict of str to str
        former name -> current name.
    name : str
        the attribute asked for.

    Returns
    -------
    object
        ``namespace[renamed[name]]``, the same function.

    Raises
    ------
    AttributeError
        for a name that is neither the module's nor a former one.
    """
    import warnings

    if name in renamed:
        new = renamed[name]
        warnings.warn(f"{module}.{name} is deprecated: use {module}.{new} (the same function)", DeprecationWarning, 2)
        return namespace[new]
    raise AttributeError(f"module {module!r} has no attribute {name!r}")
