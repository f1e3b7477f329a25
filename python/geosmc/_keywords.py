"""Keyword arguments a user misspelled: one helper for every error that names one (the
constructors of the compiled laws, :func:`geosmc.simulate` and the studies)."""

from __future__ import annotations

import difflib
import functools
import inspect
from collections.abc import Callable, Iterable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])


def did_you_mean(key: str, known: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the known name closest to ``key`` (case aside: the MRP
    law's gains are ``K``, ``P``, ``Ki``), or ``""``.

    >>> did_you_mean("lamb", ["m0", "lam", "k_r"]), did_you_mean("ki", ["K", "P", "Ki"])
    (" (did you mean 'lam'?)", " (did you mean 'Ki'?)")
    """
    by_lower = {k.lower(): k for k in known}
    close = difflib.get_close_matches(key.lower(), list(by_lower), n=1)
    return f" (did you mean {by_lower[close[0]]!r}?)" if close else ""


def suggest_keywords(new: F) -> F:
    """``new`` (a generated class's ``__new__``, whose keywords are its parameters), with a
    misspelled keyword answered as :func:`geosmc.simulate` answers one: the ``TypeError``
    names the close match and every keyword the class takes. The signature is kept
    (``inspect.signature`` follows ``__wrapped__``)."""
    parameters = inspect.signature(new).parameters.values()
    keywords = tuple(p.name for p in parameters if p.kind is p.KEYWORD_ONLY)
    named = {p.name for p in parameters if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)}

    @functools.wraps(new)
    def checked(cls: type, *args: Any, **kwargs: Any) -> Any:
        for key in kwargs:
            if key not in named:
                raise TypeError(
                    f"{cls.__name__}() got an unexpected keyword argument {key!r}"
                    f"{did_you_mean(key, keywords)}; its keywords: {', '.join(keywords)}"
                )
        return new(cls, *args, **kwargs)

    return checked  # type: ignore[return-value]
