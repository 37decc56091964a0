"""A series name, `method [key=value, ...]`: a method or baseline plus the context keys that split the data
sets (a line, a bar or a row of the report per value). One module writes and reads the form."""

from __future__ import annotations

import pandas as pd


def series_of(frame: pd.DataFrame, context: list[str]) -> pd.Series:
    """Method plus the varying context (e.g. `cone [idle_exclusion=True]`), a line or bar per value."""
    if not context:
        return frame["method"].astype(str)
    extra = frame[context].apply(
        lambda r: ", ".join(f"{k}={v}" for k, v in r.items() if not _absent(v, k)), axis=1
    )
    named = with_context(frame["method"], extra)
    return named.where(extra != "", frame["method"].astype(str))


def _absent(value, key: str) -> bool:
    """A method parameter the method does not have (CNE's credit): left out of its name."""
    return key.startswith("method.params.") and (value is None or value != value)


def with_context(methods: pd.Series, context: str | pd.Series) -> pd.Series:
    """Each method (or baseline) with its context in brackets, e.g. `cone [lab-team2]`: the form split_series
    reads."""
    return methods.astype(str) + " [" + context + "]"


def split_series(series: str) -> tuple[str, str]:
    """`cone [protocol=lab, protocol.generations=150]` -> (`cone`, `protocol=lab, protocol.generations=150`):
    the method or baseline and its context, empty for a plain name."""
    base, _, context = str(series).partition(" [")
    return base, context.removesuffix("]")


def name_of(series: str) -> str:
    """The method or baseline of a series name."""
    return split_series(series)[0]
