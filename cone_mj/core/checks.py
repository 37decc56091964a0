"""One-line value checks shared by every owner of a setting (WorldConfig, TaskSpec, method Params, the
runner).

Each check raises `CheckError`, a ValueError whose message is one line
`name=value is not allowed: <reason>` and which keeps `name`, `value` and
`reason` apart, so a caller (the runner) can name the key the user typed
without parsing the text.
"""

from __future__ import annotations

import math
import numbers


def one_line(error: BaseException) -> str:
    """The first meaningful line of an exception message (OmegaConf/Hydra messages span many lines)."""
    for line in str(error).strip().splitlines():
        if line.strip():
            return line.strip()
    return type(error).__name__


def last_line(error: BaseException) -> str:
    """The last meaningful line of an exception message (a remote traceback's own exception)."""
    lines = [line.strip() for line in str(error).strip().splitlines() if line.strip()]
    return lines[-1] if lines else type(error).__name__


def error_line(error: BaseException) -> str:
    """An exception message on one line: its first line, and its last (a traceback's exception) unless already
    named."""
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    if not lines:
        return type(error).__name__
    first, last = lines[0], lines[-1]
    return first if last in first else f"{first}; {last}"


class CheckError(ValueError):
    """A value that is not allowed: `name=value is not allowed: reason`."""

    def __init__(self, name: str, value, reason: str, message: str | None = None):
        self.name, self.value, self.reason = name, value, reason
        super().__init__(message or f"{name}={value!r} is not allowed: {reason}")

    def renamed(self, name: str) -> CheckError:
        """The same error under another name (e.g. the config key the user typed), wording kept."""
        text = str(self)
        message = name + text[len(self.name) :] if text.startswith(f"{self.name}=") else text
        return CheckError(name, self.value, self.reason, message)


def _is_int(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def _is_real(value) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(float(value))


def integer(
    name: str, value, low: int | None = None, high: int | None = None, *, null: str | None = None
) -> int | None:
    """`value` as an int in [low, high] (either bound may be None); None allowed only when `null` says what it
    means."""
    if value is None and null is not None:
        return None
    if not _is_int(value) or (low is not None and value < low) or (high is not None and value > high):
        if low is not None and high is not None and high >= 2**31 - 1:  # a storage limit, not a range
            reason = f"it must be an integer >= {low} and < 2**{high.bit_length()}"
        elif low is not None and high is not None:
            reason = f"it must be an integer in {low}-{high}"
        elif low is not None:
            reason = f"it must be an integer >= {low}"
        elif high is not None:
            reason = f"it must be an integer <= {high}"
        else:
            reason = "it must be an integer"
        raise CheckError(name, value, reason + (f" or null ({null})" if null else ""))
    return int(value)


def real(
    name: str,
    value,
    low: float = -math.inf,
    high: float = math.inf,
    *,
    open_low: bool = False,
    open_high: bool = False,
    what: str = "",
) -> float:
    """`value` as a finite float in the interval (open or closed at either end); `what` adds why."""
    ok = _is_real(value)
    ok = ok and (low < value if open_low else low <= value) and (value < high if open_high else value <= high)
    if not ok:
        if low == -math.inf and high == math.inf:
            reason = "it must be a finite number"
        elif high == math.inf:
            reason = f"it must be a number {'>' if open_low else '>='} {low:g}"
        else:
            reason = (
                f"it must be a number in {'(' if open_low else '['}{low:g}, "
                f"{high:g}{')' if open_high else ']'}"
            )
        raise CheckError(name, value, reason + (f" ({what})" if what else ""))
    return float(value)


def positive(name: str, value, *, what: str = "") -> float:
    """`value` as a finite float > 0."""
    if not (_is_real(value) and value > 0):
        raise CheckError(name, value, "it must be a positive number" + (f" ({what})" if what else ""))
    return float(value)


def boolean(name: str, value, *, null: str | None = None) -> bool | None:
    """`value` when it is True or False (not a string such as "false"); None only when `null` says what it
    means."""
    if value is None and null is not None:
        return None
    if not isinstance(value, bool):
        raise CheckError(name, value, "it must be True or False" + (f" or None ({null})" if null else ""))
    return value


def choice(name: str, value, allowed) -> object:
    """`value` when it is one of `allowed`."""
    allowed = tuple(allowed)
    if value not in allowed:
        raise CheckError(name, value, f"choose one of {', '.join(map(str, allowed))}")
    return value


# the seeds a user gives, one range for each kind, [0, END): a run's seed (the runner's seed=, a method's, a
# campaign's seeds) travels as int64 (checkpoints, best_team.npz); an evaluation's (an episode's) is a uint64
RUN_SEED_END = 2**63
EVALUATION_SEED_END = 2**64


def is_run_seed(value) -> bool:
    """Whether `value` is a run's seed, in [0, RUN_SEED_END): for an entry that words its own refusal."""
    return _is_int(value) and 0 <= value < RUN_SEED_END


def run_seed(name: str, value) -> int:
    """A run's seed given by a user: an integer >= 0 and < 2**63 (RUN_SEED_END)."""
    return integer(name, value, 0, RUN_SEED_END - 1)


def seed(name: str, value) -> int:
    """An evaluation's (an episode's) seed given by a user: an integer >= 0 and below 2**64
    (EVALUATION_SEED_END), the evaluator's uint64 seeds; a run's seed is `run_seed`."""
    if not (_is_int(value) and 0 <= value < EVALUATION_SEED_END):
        raise CheckError(name, value, "it must be a non-negative integer below 2**64")
    return int(value)
