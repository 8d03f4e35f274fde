"""Validation helpers for the YAML/dict edges: one error style for every file hydrajax reads.

A problem is reported with the key path of the offending entry (``uncertainty.beta_scale``,
``gains.k1_per_s``, ``fuzzy.centres_e3[3]``) and what is wrong, as a ``ValueError``
subclass chosen by the caller (``error=``): :class:`SchemaError` by default, the gain file's
``GainsFileError``, the uncertainty block's ``UncertaintyError``...  Every such class takes
``(problem, key)`` and keeps both as attributes.

Plain Python and numpy only (no JAX): these run before anything is traced.
"""

from __future__ import annotations

import contextlib
import difflib
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np


class SchemaError(ValueError):
    """An invalid entry of a document; the message names the key path.

    Attributes:
        problem: what is wrong.
        key: key path of the offending entry, "" if none applies.
        source: the file (or "" for an in-memory document).
    """

    def __init__(self, problem: str, key: str = "", source: str = ""):
        self.problem, self.key, self.source = problem, key, source
        where = ": ".join(x for x in (source, key) if x)
        super().__init__(f"{where}: {problem}" if where else problem)

    def __reduce__(self):
        # Keep the parts across pickling (multiprocessing), as GainsFileError does.
        return (type(self), (self.problem, self.key, self.source))


def join(path: str, key: str | int) -> str:
    """Key path of a child: ``gains`` + ``k1_per_s`` -> ``gains.k1_per_s``; lists as [i]."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def type_name(value: Any) -> str:
    """YAML-ish name of a value's type for messages (``null`` for None)."""
    return "null" if value is None else type(value).__name__


def is_number(value: Any) -> bool:
    """An int or float (numpy included), not a bool: ``true`` for a number is a typo."""
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(
        value, bool | np.bool_
    )


def number(value: Any, key: str, allow_inf: bool = False, *, error: type = SchemaError) -> float:
    """A finite float (or +inf if allowed) from a YAML number; rejects bools and strings."""
    if not is_number(value):
        hint = ""
        if isinstance(value, str):
            with contextlib.suppress(ValueError):
                float(value)
                # YAML 1.1 needs a dot and a signed exponent: 5e5 is text, 5.0e+5 a float.
                hint = " (YAML 1.1 reads exponents without a dot and sign as text: write 5.0e+5)"
        raise error(f"expected a number, got {type_name(value)} {value!r}{hint}", key)
    x = float(value)
    if math.isnan(x) or (math.isinf(x) and not (allow_inf and x > 0)):
        allowed = "a finite number or .inf" if allow_inf else "a finite number"
        raise error(f"expected {allowed}, got {x!r}", key)
    return x


def finite_or_none(value: Any) -> Any:
    """A number as a plain float for JSON, which has no inf or NaN: a non-finite one becomes
    None (read as "never" for a settling time, "not determined" or "diverged" elsewhere).
    None, bools, integers and strings pass unchanged (numpy ones as Python values)."""
    if value is None or isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    try:
        x = float(value)  # a Python, numpy or 0-d JAX float
    except (TypeError, ValueError):
        return value
    return x if math.isfinite(x) else None


def choice(value: Any, key: str, choices: Sequence[str], *, error: type = SchemaError) -> str:
    """``value`` if it is one of the strings ``choices``, else ``error`` naming ``key``."""
    if not isinstance(value, str) or value not in choices:
        raise error(f"expected one of {', '.join(choices)}, got {value!r}", key)
    return value


def mapping(value: Any, key: str, *, error: type = SchemaError) -> Mapping[str, Any]:
    """``value`` as a mapping with string keys."""
    if not isinstance(value, Mapping):
        raise error(f"expected a mapping, got {type_name(value)}", key or "(top level)")
    for k in value:
        if not isinstance(k, str):
            raise error(f"keys must be strings, got {type_name(k)} {k!r}", key or "(top level)")
    return value


def check_keys(
    d: Mapping[str, Any],
    key: str,
    required: Sequence[str],
    optional: Sequence[str] = (),
    *,
    error: type = SchemaError,
) -> None:
    """Reject unknown keys (with a did-you-mean hint) and missing required ones."""
    known = (*required, *optional)
    for k in d:
        if k not in known:
            close = difflib.get_close_matches(k, known, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; expected {', '.join(known)}"
            raise error(f"unknown key{hint}", join(key, k))
    for k in required:
        if k not in d:
            raise error("missing required key", join(key, k))


def number_range(
    value: Any,
    key: str,
    lo: float = -math.inf,
    hi: float = math.inf,
    *,
    error: type = SchemaError,
) -> tuple[float, float]:
    """A closed interval ``[low, high]`` from a 2-list, or a fixed value from one number.

    Both ends finite, ``low <= high`` and inside the admissible ``[lo, hi]``.
    """
    if is_number(value):
        ends = [number(value, key, error=error)] * 2
    elif isinstance(value, list | tuple) and len(value) == 2:
        ends = [number(v, join(key, i), error=error) for i, v in enumerate(value)]
    else:
        n = f"{len(value)} items" if isinstance(value, list | tuple) else type_name(value)
        raise error(f"expected a number or a list [low, high], got {n}", key)
    low, high = ends
    if low > high:
        raise error(f"low {low!r} is above high {high!r}", key)
    if low < lo or high > hi:
        raise error(f"[{low!r}, {high!r}] is outside the admissible range [{lo:g}, {hi:g}]", key)
    return low, high


# --- YAML text ------------------------------------------------------------------------

# Only plain data may appear in a file: no timestamps, sets, binary or python/* tags.
ALLOWED_TAGS = frozenset(
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "seq", "map")
)
MAX_DEPTH = 32  # free-form sections nest a few levels; deeper is a malformed file


def _node_key(node: Any, path: str, error: type) -> str:
    import yaml

    if not isinstance(node, yaml.ScalarNode):
        raise error("keys must be plain scalars", path or "(top level)")
    return node.value


def check_yaml_nodes(node: Any, path: str = "", *, error: type = SchemaError) -> None:
    """Structural checks PyYAML does not make: tags, duplicate keys, aliases, depth.

    ``safe_load`` would silently keep the last of two equal keys; an alias shares a node
    (and can expand exponentially), so both are rejected, with the key path.
    """
    import yaml

    seen: set[int] = set()

    def walk(node: Any, path: str, depth: int) -> None:
        if id(node) in seen:
            raise error("YAML aliases (*name) are not allowed", path)
        if depth > MAX_DEPTH:
            raise error(f"nested deeper than {MAX_DEPTH} levels", path)
        seen.add(id(node))
        if node.tag not in ALLOWED_TAGS:
            raise error(f"tag {node.tag!r} is not allowed (plain data only)", path)
        if isinstance(node, yaml.MappingNode):
            keys: set[str] = set()
            for k_node, v_node in node.value:
                k = _node_key(k_node, path, error)
                if k in keys:
                    raise error("duplicate key", join(path, k))
                keys.add(k)
                walk(v_node, join(path, k), depth + 1)
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                walk(item, join(path, i), depth + 1)

    walk(node, path, 0)


def yaml_problem(exc: Exception, what: str = "a hydrajax file") -> str:
    """One-line description of a YAML error with its line and column (1-based)."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
    return f"invalid YAML ({where}{problem}); truncated or not {what}?"


def strict_yaml(text: str, *, error: type = SchemaError, what: str = "a hydrajax file") -> Any:
    """``yaml.safe_load`` of ``text`` after :func:`check_yaml_nodes`; YAML errors as ``error``.

    ``compose`` builds nodes only (no objects): safe, and it keeps key paths for messages.
    """
    import yaml

    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        if node is not None:
            check_yaml_nodes(node, "", error=error)
        return yaml.safe_load(text)
    except (yaml.YAMLError, TypeError, RecursionError) as e:
        raise error(yaml_problem(e, what), "") from None
    except ValueError as e:
        if isinstance(e, error):
            raise
        # SafeConstructor lets e.g. `!!int abc` raise ValueError directly.
        raise error(yaml_problem(e, what), "") from None
