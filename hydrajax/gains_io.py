"""Gain sets as YAML files, schema ``hydrajax.gains/v1``.

A file holds one controller's tunable gains in SI units, its static options, where it came
from (``provenance``) and how it performed (``metrics``)::

    schema: hydrajax.gains/v1
    controller: efabc            # pi | eabc | efabc
    partial: false               # true: an interrupted tuning run's best-so-far
    options: {inflow_model: velocity_compression, estimator_lines: jw, include_line_volume: true,
              adapt: true}
    gains: {w0_rad_per_s: 30.0, k1_per_s: 10.0, ...}
    fuzzy: {firing: product, centres_e3: [-6.0, ...], ..., k2_max_per_s: 1500.0}  # efabc only
    frontend: {dc_anchor_rad_per_s: 8.0, prefilter_tau_x_p_s: 0.002, ...}  # optional, 0 = off
    provenance: {hydrajax_version: 0.1.0, jax_version: 0.4.30, created_utc: '...', ...}
    metrics: {}                  # free-form: per depth, before/after Table 3/4 indices

Loading is strict: ``yaml.safe_load`` only, no unknown or missing keys, no duplicate keys
or aliases, every gain a finite number inside its range.  Anything wrong raises
:class:`GainsFileError` naming the file and the key path (``fuzzy.centres_e3[3]``).
Writing is atomic and float-exact: ``load_gains(save_gains(p))`` reproduces every bit.

The shipped presets (``hydrajax/presets/*.yaml``) are generated from the dataclass defaults
by ``python -m hydrajax.gains_io --write-presets``.
"""

from __future__ import annotations

import argparse
import datetime
import importlib.resources
import os
import pathlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np
import yaml

import hydrajax
from hydrajax import files, schema
from hydrajax._pytree import replace
from hydrajax.control.backstepping import BacksteppingGains
from hydrajax.control.controller import (
    CONTROLLER_KINDS,
    OPTIONAL_TERMS,
    ControllerParams,
    GainSchedule,
)
from hydrajax.control.estimator import INFLOW_MODELS
from hydrajax.control.fuzzy import FIRING, U1_LIMIT, U2_LIMIT, FuzzyParams, default_fuzzy_params
from hydrajax.control.model import ESTIMATOR_LINE_METHODS
from hydrajax.control.pi import PIGains

SCHEMA = "hydrajax.gains/v1"
PRESETS: tuple[str, ...] = ("paper_literal", "baseline", "robust_start")

_TOP_REQUIRED = ("schema", "controller", "gains", "provenance", "metrics")
_TOP_OPTIONAL = ("options", "partial", "fuzzy", "frontend")
# Optional front-end terms (ControllerParams; 0 = off, the paper's front end).  Written only
# when one is on, so files of gains without them are unchanged.
_FRONTEND_KEYS = OPTIONAL_TERMS
_OPTION_KEYS = ("inflow_model", "estimator_lines", "include_line_volume", "adapt")
_PROVENANCE_REQUIRED = ("hydrajax_version", "jax_version", "created_utc")

# File key -> dataclass field.  Spelled out (not read from the dataclasses) so that a field
# added to a dataclass fails tests/test_gains_io.py instead of silently missing from files.
_PI_KEYS = ("kp_ma_per_n", "ki_ma_per_n_s")
_BS_KEYS = (
    "k1_per_s",
    "k2_per_s",
    "lambda1",
    "lambda2",
    "tau_s",
    "kappa",
    "gamma",
    "theta4_init",
    "theta4_min",
    "theta4_max",
    "theta5_init",
    "theta5_min",
    "theta5_max",
)
_SCHEDULE_KEYS = (
    "delta_k1_per_s",
    "delta_k2_per_s",
    "k1_min_per_s",
    "k1_max_per_s",
    "k2_min_per_s",
    "k2_max_per_s",
)
_FUZZY_SCALE_KEYS = ("scale_e3_per_pa", "scale_de3_s_per_pa")
_FUZZY_INPUT_KEYS = ("centres_e3", "widths_e3", "centres_de3", "widths_de3")
_FUZZY_OUTPUT_KEYS = ("centres_u1", "centres_u2")
_FUZZY_KEYS = ("firing", *_FUZZY_SCALE_KEYS, *_FUZZY_INPUT_KEYS, *_FUZZY_OUTPUT_KEYS)
_N_TERMS = 7  # NB..PB (model.md §11)

_MAX_DEPTH = schema.MAX_DEPTH


class GainsFileError(ValueError):
    """A gain file (or document dict) is missing, unreadable or invalid.

    Attributes:
        problem: what is wrong.
        key: key path of the offending entry (``gains.k1_per_s``), "" if none applies.
        source: the file (or ``<dict>`` for an in-memory document).
    """

    def __init__(self, problem: str, key: str = "", source: str = "<dict>"):
        self.problem, self.key, self.source = problem, key, source
        where = f"{source}: {key}" if key else source
        super().__init__(f"{where}: {problem}")

    def __reduce__(self):
        # Keep the parts (not just the formatted message) across pickling (multiprocessing).
        return (GainsFileError, (self.problem, self.key, self.source))

    def at(self, source: str) -> GainsFileError:
        """The same error attributed to ``source``."""
        return GainsFileError(self.problem, self.key, source)


class LoadedGains(NamedTuple):
    """Contents of a gain file.

    Attributes:
        params: the controller, ready for ``simulate_closed_loop``.
        provenance: free-form record of how the gains were made (plain Python data).
        metrics: free-form performance record (plain Python data, may be empty).
        partial: True if the file holds an interrupted run's best-so-far gains.
    """

    params: ControllerParams
    provenance: dict[str, Any]
    metrics: dict[str, Any]
    partial: bool


# --------------------------------------------------------------------------------------
# Validation of plain values (shared by load and save)
# --------------------------------------------------------------------------------------


# The generic checks are hydrajax.schema's, raising GainsFileError (same messages).
_join = schema.join
_type_name = schema.type_name
_is_number = schema.is_number


def _number(value: Any, key: str, allow_inf: bool = False) -> float:
    """A finite float (or +inf if allowed) from a YAML number; rejects bools and strings."""
    return schema.number(value, key, allow_inf, error=GainsFileError)


def _mapping(value: Any, key: str) -> Mapping[str, Any]:
    """``value`` as a mapping with string keys."""
    return schema.mapping(value, key, error=GainsFileError)


def _check_keys(
    d: Mapping[str, Any], key: str, required: Sequence[str], optional: Sequence[str] = ()
) -> None:
    """Reject unknown keys (with a did-you-mean hint) and missing required ones."""
    schema.check_keys(d, key, required, optional, error=GainsFileError)


def _choice(value: Any, key: str, choices: Sequence[str]) -> str:
    return schema.choice(value, key, choices, error=GainsFileError)


def _boolean(value: Any, key: str) -> bool:
    if not isinstance(value, bool | np.bool_):
        raise GainsFileError(f"expected true or false, got {_type_name(value)} {value!r}", key)
    return bool(value)


class _Range(NamedTuple):
    """A closed-form admissible set for one scalar, with its description for messages."""

    text: str
    ok: Callable[[float], bool]


_POSITIVE = _Range("> 0", lambda x: x > 0.0)
_NONNEGATIVE = _Range(">= 0", lambda x: x >= 0.0)
_UNIT = _Range("in [0, 1]", lambda x: 0.0 <= x <= 1.0)
# Every other scalar must be > 0: gains, rates, weights, scales and bounds.
_RANGES = {
    "kappa": _UNIT,  # weight of eq. (28)'s velocity term; 1 = the paper
    "ki_ma_per_n_s": _NONNEGATIVE,  # ki = 0 is a plain P controller
    "delta_k1_per_s": _NONNEGATIVE,  # Delta_k = 0 turns EFABC into EABC
    "delta_k2_per_s": _NONNEGATIVE,
    # front end: 0 switches each term off
    "dc_anchor_rad_per_s": _NONNEGATIVE,
    "prefilter_tau_x_p_s": _NONNEGATIVE,
    "prefilter_tau_p_s": _NONNEGATIVE,
    "line_drop_weight": _UNIT,  # share of the lines' modelled resistive drop
    "line_drop_rad_per_s": _NONNEGATIVE,
    "edge_shaping_tau_s": _NONNEGATIVE,  # the reference's edge shaping, 0 = off
}


def _gain(d: Mapping[str, Any], path: str, name: str) -> float:
    """The scalar ``d[name]``, finite and inside its range."""
    key = _join(path, name)
    x = _number(d[name], key)
    rng = _RANGES.get(name, _POSITIVE)
    if not rng.ok(x):
        raise GainsFileError(f"{x!r} is out of range: must be {rng.text}", key)
    return x


def _vector(value: Any, key: str, lo: float | None = None, hi: float | None = None) -> list[float]:
    """A list of 7 finite floats, optionally inside [lo, hi]."""
    if not isinstance(value, list | tuple) or len(value) != _N_TERMS:
        n = f"{len(value)} items" if isinstance(value, list | tuple) else _type_name(value)
        raise GainsFileError(f"expected a list of {_N_TERMS} numbers, got {n}", key)
    out = [_number(v, _join(key, i)) for i, v in enumerate(value)]
    for i, x in enumerate(out):
        if (lo is not None and x < lo) or (hi is not None and x > hi):
            raise GainsFileError(f"{x!r} is outside the universe [{lo}, {hi}]", _join(key, i))
    return out


def _increasing(xs: list[float], key: str) -> None:
    """Term centres must be strictly ordered NB < NM < ... < PB (model.md §11)."""
    for i in range(1, len(xs)):
        if not xs[i] > xs[i - 1]:
            raise GainsFileError(
                f"{xs[i]!r} must be greater than {_join(key, i - 1)} = {xs[i - 1]!r} "
                "(centres strictly increasing)",
                _join(key, i),
            )


def _positive_all(xs: list[float], key: str) -> None:
    for i, x in enumerate(xs):
        if not x > 0.0:
            raise GainsFileError(f"{x!r} is out of range: widths must be > 0", _join(key, i))


def _free(value: Any, key: str, allow_lists: bool, depth: int = 0) -> Any:
    """Validate a free-form section: nested str-keyed mappings of numbers, bools, null, text.

    Numbers must be finite or +inf (an unsettled settling time, model.md §13); NaN is never a
    result worth recording.  ``allow_lists`` admits lists (provenance: depths, references).
    """
    if depth > _MAX_DEPTH:
        raise GainsFileError(f"nested deeper than {_MAX_DEPTH} levels", key)
    if value is None or isinstance(value, str | bool):
        return value
    if _is_number(value):
        return value if isinstance(value, int) else _number(value, key, allow_inf=True)
    if isinstance(value, Mapping):
        d = _mapping(value, key)
        return {k: _free(v, _join(key, k), allow_lists, depth + 1) for k, v in d.items()}
    if allow_lists and isinstance(value, list):
        return [_free(v, _join(key, i), allow_lists, depth + 1) for i, v in enumerate(value)]
    kinds = "number, bool, null, text, list or mapping" if allow_lists else "number or mapping"
    raise GainsFileError(f"expected a {kinds}, got {_type_name(value)}", key)


# --------------------------------------------------------------------------------------
# Document -> ControllerParams
# --------------------------------------------------------------------------------------


def _arr(x: float | list[float]) -> jnp.ndarray:
    """Leaves are arrays (STYLE: floats held as Python scalars would be baked into jit)."""
    return jnp.asarray(x)


def _parse_options(d: Mapping[str, Any]) -> dict[str, Any]:
    """Static configuration, each key defaulting to the ControllerParams default."""
    defaults = ControllerParams()
    opts = _mapping(d.get("options", {}), "options")
    _check_keys(opts, "options", (), _OPTION_KEYS)
    return {
        "inflow_model": _choice(
            opts.get("inflow_model", defaults.inflow_model), "options.inflow_model", INFLOW_MODELS
        ),
        # Files from before `fitted` lines have no key: their estimator was the paper's `jw`.
        "estimator_lines": _choice(
            opts.get("estimator_lines", defaults.estimator_lines),
            "options.estimator_lines",
            ESTIMATOR_LINE_METHODS,
        ),
        "include_line_volume": _boolean(
            opts.get("include_line_volume", defaults.include_line_volume),
            "options.include_line_volume",
        ),
        "adapt": _boolean(opts.get("adapt", defaults.adapt), "options.adapt"),
    }


def _parse_backstepping(g: Mapping[str, Any]) -> BacksteppingGains:
    """EABC gains; the adaptive estimates must start strictly inside their bounds."""
    v = {k: _gain(g, "gains", k) for k in _BS_KEYS}
    for th in ("theta4", "theta5"):
        lo, init, hi = v[f"{th}_min"], v[f"{th}_init"], v[f"{th}_max"]
        if not lo < init < hi:
            raise GainsFileError(
                f"{init!r} must lie strictly inside (gains.{th}_min, gains.{th}_max) = "
                f"({lo!r}, {hi!r})",
                f"gains.{th}_init",
            )
    return BacksteppingGains(**{k: _arr(x) for k, x in v.items()})


def _parse_schedule(f: Mapping[str, Any]) -> GainSchedule:
    """eq. (36) steps and bounds: 0 < k_min < k_max, Delta_k >= 0."""
    v = {k: _gain(f, "fuzzy", k) for k in _SCHEDULE_KEYS}
    for i in ("1", "2"):
        lo, hi = v[f"k{i}_min_per_s"], v[f"k{i}_max_per_s"]
        if not lo < hi:
            raise GainsFileError(
                f"{lo!r} must be below fuzzy.k{i}_max_per_s = {hi!r}", f"fuzzy.k{i}_min_per_s"
            )
    return GainSchedule(**{k: _arr(x) for k, x in v.items()})


def _parse_fuzzy(f: Mapping[str, Any]) -> FuzzyParams:
    """Fuzzy self-tuner: ordered centres, positive widths, outputs inside their universes."""
    firing = _choice(f["firing"], "fuzzy.firing", FIRING)
    scales = {k: _gain(f, "fuzzy", k) for k in _FUZZY_SCALE_KEYS}
    rows = {k: _vector(f[k], f"fuzzy.{k}") for k in _FUZZY_INPUT_KEYS}
    u1 = _vector(f["centres_u1"], "fuzzy.centres_u1", -U1_LIMIT, U1_LIMIT)
    u2 = _vector(f["centres_u2"], "fuzzy.centres_u2", -U2_LIMIT, U2_LIMIT)
    for k in ("centres_e3", "centres_de3"):
        _increasing(rows[k], f"fuzzy.{k}")
    for k in ("widths_e3", "widths_de3"):
        _positive_all(rows[k], f"fuzzy.{k}")
    _increasing(u1, "fuzzy.centres_u1")
    _increasing(u2, "fuzzy.centres_u2")
    return FuzzyParams(
        scale_e3_per_pa=_arr(scales["scale_e3_per_pa"]),
        scale_de3_s_per_pa=_arr(scales["scale_de3_s_per_pa"]),
        # Row 0 is e3, row 1 is de3/dt (FuzzyParams.centres_in is (2, 7)).
        centres_in=_arr([rows["centres_e3"], rows["centres_de3"]]),
        widths_in=_arr([rows["widths_e3"], rows["widths_de3"]]),
        centres_u1=_arr(u1),
        centres_u2=_arr(u2),
        firing=firing,
    )


def _parse_provenance(value: Any) -> dict[str, Any]:
    prov = _free(_mapping(value, "provenance"), "provenance", allow_lists=True)
    for k in _PROVENANCE_REQUIRED:
        if k not in prov:
            raise GainsFileError("missing required key", f"provenance.{k}")
        if not isinstance(prov[k], str) or not prov[k]:
            raise GainsFileError(
                f"expected a non-empty string (quote it), got {_type_name(prov[k])}",
                f"provenance.{k}",
            )
    return prov


def _parse_document(d: Any) -> LoadedGains:
    """Validate a whole document (a ``yaml.safe_load`` result) and build the controller."""
    if d is None:
        raise GainsFileError("empty document; expected a mapping", "(top level)")
    d = _mapping(d, "")
    # The schema first: a future version should say so, not list its keys as unknown.
    if "schema" not in d:
        raise GainsFileError("missing required key", "schema")
    if d["schema"] != SCHEMA:
        raise GainsFileError(f"expected {SCHEMA!r}, got {d['schema']!r}", "schema")
    _check_keys(d, "", _TOP_REQUIRED, _TOP_OPTIONAL)
    kind = _choice(d["controller"], "controller", CONTROLLER_KINDS)
    partial = _boolean(d.get("partial", False), "partial")
    options = _parse_options(d)
    gains = _mapping(d["gains"], "gains")

    base = ControllerParams(kind=kind, **options)
    if kind == "pi":
        _check_keys(gains, "gains", ("w0_rad_per_s", *_PI_KEYS))
        params = replace(base, pi=PIGains(**{k: _arr(_gain(gains, "gains", k)) for k in _PI_KEYS}))
    else:
        _check_keys(gains, "gains", ("w0_rad_per_s", *_BS_KEYS))
        params = replace(base, backstepping=_parse_backstepping(gains))
    params = replace(params, w0_rad_per_s=_arr(_gain(gains, "gains", "w0_rad_per_s")))

    if kind == "efabc":
        if "fuzzy" not in d:
            raise GainsFileError("missing required key (controller efabc)", "fuzzy")
        fz = _mapping(d["fuzzy"], "fuzzy")
        _check_keys(fz, "fuzzy", (*_FUZZY_KEYS, *_SCHEDULE_KEYS))
        params = replace(params, fuzzy=_parse_fuzzy(fz), schedule=_parse_schedule(fz))
    elif "fuzzy" in d:
        raise GainsFileError(f"only allowed for controller efabc, not {kind}", "fuzzy")

    if "frontend" in d:
        fe = _mapping(d["frontend"], "frontend")
        _check_keys(fe, "frontend", (), _FRONTEND_KEYS)
        params = replace(
            params, **{k: _arr(_gain(fe, "frontend", k)) for k in _FRONTEND_KEYS if k in fe}
        )

    provenance = _parse_provenance(d["provenance"])
    metrics = _free(_mapping(d["metrics"], "metrics"), "metrics", allow_lists=False)
    return LoadedGains(params, provenance, metrics, partial)


def params_from_dict(d: Mapping[str, Any]) -> ControllerParams:
    """Validate a ``hydrajax.gains/v1`` document and build its controller.

    Args:
        d: the document, as ``yaml.safe_load`` returns it (or as ``gains_to_dict`` made it).

    Returns:
        The controller parameters; every tunable leaf is a 0-d (or (7,), (2, 7)) array of
        the default JAX float dtype (float64 under ``jax_enable_x64``).

    Raises:
        GainsFileError: naming the key path, for anything the schema does not admit.
    """
    return _parse_document(d).params


# --------------------------------------------------------------------------------------
# ControllerParams -> document
# --------------------------------------------------------------------------------------


def _plain(value: Any, key: str) -> Any:
    """Python data YAML can write exactly: arrays and numpy scalars become floats/ints/lists."""
    if value is None or isinstance(value, str | bool):
        return value
    if isinstance(value, Mapping):
        return {_plain_key(k, key): _plain(v, _join(key, str(k))) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v, _join(key, i)) for i, v in enumerate(value)]
    if isinstance(value, int | float | np.generic | np.ndarray | jax.Array):
        return np.asarray(value).tolist()  # exact: float64 -> float, float32 widens exactly
    raise GainsFileError(f"cannot record a {_type_name(value)} in a gain file", key)


def _plain_key(k: Any, key: str) -> str:
    if not isinstance(k, str):
        raise GainsFileError(f"keys must be strings, got {_type_name(k)} {k!r}", key)
    return k


def _float64(leaf: Any, key: str) -> np.ndarray:
    """A leaf as a numpy array, refusing float32: a gain file's numbers are float64, and
    writing float32 values would pass rounded gains off as exact ones.  It happens when a
    file is loaded with JAX in its float32 default and saved again (an
    experiment once rounded every gain to 7 digits that way)."""
    a = np.asarray(leaf)
    if np.issubdtype(a.dtype, np.floating) and a.dtype != np.float64:
        raise GainsFileError(
            f"a {a.dtype} value; gain files hold float64: run "
            '`jax.config.update("jax_enable_x64", True)` before loading or building gains',
            key,
        )
    return a


def _scalar(leaf: Any, key: str) -> float:
    """A 0-d leaf as a Python float (exact); batched parameters cannot be one file."""
    a = _float64(leaf, key)
    if a.shape != ():
        raise GainsFileError(f"expected a scalar, got shape {a.shape} (save one gain set)", key)
    return float(a)


def _row(leaf: Any, key: str) -> list[float]:
    a = _float64(leaf, key)
    if a.shape != (_N_TERMS,):
        raise GainsFileError(f"expected shape ({_N_TERMS},), got {a.shape}", key)
    return [float(x) for x in a]


def _fuzzy_dict(fp: FuzzyParams, sched: GainSchedule) -> dict[str, Any]:
    """The ``fuzzy`` section: self-tuner terms and the eq. (36) schedule."""
    c_in, w_in = np.asarray(fp.centres_in), np.asarray(fp.widths_in)
    if c_in.shape != (2, _N_TERMS) or w_in.shape != (2, _N_TERMS):
        raise GainsFileError(f"centres_in/widths_in must be (2, {_N_TERMS})", "fuzzy")
    out: dict[str, Any] = {"firing": fp.firing}
    out.update({k: _scalar(getattr(fp, k), f"fuzzy.{k}") for k in _FUZZY_SCALE_KEYS})
    out["centres_e3"] = _row(c_in[0], "fuzzy.centres_e3")
    out["widths_e3"] = _row(w_in[0], "fuzzy.widths_e3")
    out["centres_de3"] = _row(c_in[1], "fuzzy.centres_de3")
    out["widths_de3"] = _row(w_in[1], "fuzzy.widths_de3")
    out.update({k: _row(getattr(fp, k), f"fuzzy.{k}") for k in _FUZZY_OUTPUT_KEYS})
    out.update({k: _scalar(getattr(sched, k), f"fuzzy.{k}") for k in _SCHEDULE_KEYS})
    return out


def default_provenance() -> dict[str, str]:
    """The keys every file must carry: package versions and the UTC creation time."""
    now = datetime.datetime.now(datetime.UTC).replace(microsecond=0)
    return {
        "hydrajax_version": hydrajax.__version__,
        "jax_version": jax.__version__,
        "created_utc": now.isoformat().replace("+00:00", "Z"),
    }


def gains_to_dict(
    params: ControllerParams,
    provenance: Mapping[str, Any] | None = None,
    metrics: Mapping[str, Any] | None = None,
    partial: bool = False,
) -> dict[str, Any]:
    """The ``hydrajax.gains/v1`` document of one controller (validated, YAML-ready).

    Only the sections the controller uses are written (``pi``: PI gains; ``eabc``: the
    backstepping gains; ``efabc``: those plus ``fuzzy``); the rest of ``params`` is ignored.

    Args:
        params: one (unbatched) controller.
        provenance: extra provenance (depths_m, references, loss, iterations, seed,
            config, ...); versions and ``created_utc`` are filled in unless given.
        metrics: Table 3/4 indices to record (nested mappings of numbers; +inf allowed).
        partial: mark the gains as an interrupted run's best-so-far.

    Returns:
        Plain Python data; ``params_from_dict`` of it reproduces ``params`` bit for bit.

    Raises:
        GainsFileError: if the gains are outside the schema (the file would not load).
    """
    kind = params.kind
    doc: dict[str, Any] = {"schema": SCHEMA, "controller": kind, "partial": bool(partial)}
    doc["options"] = {
        "inflow_model": str(params.inflow_model),
        "estimator_lines": str(params.estimator_lines),
        "include_line_volume": bool(params.include_line_volume),
        "adapt": bool(params.adapt),
    }
    gains = {"w0_rad_per_s": _scalar(params.w0_rad_per_s, "gains.w0_rad_per_s")}
    group, keys = (params.pi, _PI_KEYS) if kind == "pi" else (params.backstepping, _BS_KEYS)
    gains.update({k: _scalar(getattr(group, k), f"gains.{k}") for k in keys})
    doc["gains"] = gains
    if kind == "efabc":
        doc["fuzzy"] = _fuzzy_dict(params.fuzzy, params.schedule)
    frontend = {k: _scalar(getattr(params, k), f"frontend.{k}") for k in _FRONTEND_KEYS}
    if any(v != 0.0 for v in frontend.values()):
        doc["frontend"] = frontend
    doc["provenance"] = {**default_provenance(), **_plain(dict(provenance or {}), "provenance")}
    doc["metrics"] = _plain(dict(metrics or {}), "metrics")
    # Refuse to produce a document the loader would reject.
    _parse_document(doc)
    return doc


# --------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------


class _Dumper(yaml.SafeDumper):
    """Block mappings, one-line lists, no anchors (the loader rejects aliases)."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


_Dumper.add_representer(
    list, lambda dumper, data: dumper.represent_sequence("tag:yaml.org,2002:seq", data, True)
)


def dumps(doc: Mapping[str, Any], header: str | None = None) -> str:
    """YAML text of a document, with an optional ``#`` comment header.

    PyYAML writes floats with ``repr`` (shortest round-tripping digits), so parsing the
    text gives back the same doubles.
    """
    body = yaml.dump(dict(doc), Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)
    if not header:
        return body
    comment = "".join(f"# {line}".rstrip() + "\n" for line in header.splitlines())
    return comment + body


def save_gains(
    path: str | os.PathLike[str],
    params: ControllerParams,
    provenance: Mapping[str, Any] | None = None,
    metrics: Mapping[str, Any] | None = None,
    partial: bool = False,
    *,
    header: str | None = None,
) -> pathlib.Path:
    """Write one controller's gains atomically (see ``gains_to_dict`` for the arguments).

    Args:
        path: target file; its directory must exist.
        params, provenance, metrics, partial: as for ``gains_to_dict``.
        header: optional comment written above the document (one ``#`` line per line).

    Returns:
        The path written.

    Raises:
        GainsFileError: if the gains are outside the schema (nothing is written).
        OSError: if the file cannot be written (an existing file is left untouched).
    """
    path = pathlib.Path(path)
    text = dumps(gains_to_dict(params, provenance, metrics, partial), header)
    files.write_text(path, text)
    return path


def loads(text: str, source: str = "<string>") -> LoadedGains:
    """Parse and validate gain-file text.

    Args:
        text: YAML text.
        source: name used in error messages (the file).

    Raises:
        GainsFileError: for anything the schema does not admit.
    """
    try:
        doc = schema.strict_yaml(text, error=GainsFileError, what="a gain file")
        return _parse_document(doc)
    except GainsFileError as e:
        raise e.at(source) from None
    except (ValueError, TypeError, RecursionError) as e:
        raise GainsFileError(schema.yaml_problem(e, "a gain file"), "", source) from None


def load_gains(path: str | os.PathLike[str]) -> LoadedGains:
    """Read and validate a gain file.

    Args:
        path: the ``.yaml`` file.

    Returns:
        ``LoadedGains(params, provenance, metrics, partial)``.

    Raises:
        GainsFileError: missing/unreadable file or any invalid content; the message names
            the file and the key path.
    """
    source = str(path)
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        reason = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
        raise GainsFileError(f"cannot read gain file ({reason})", "", source) from None
    return loads(text, source)


# --------------------------------------------------------------------------------------
# Presets
# --------------------------------------------------------------------------------------

_PRESET_HEADERS = {
    "paper_literal": (
        "Paper-literal {kind} gains: section 5.4 of the EFABC paper (PI kp = 0.002 mA/N,\n"
        "ki = 0.005 mA/(N s); EABC k1 = 5e5, k2 = 1.1e5, w0 = 10 rad/s, kappa = 1 = the full\n"
        "velocity term of eq. (28); EFABC starts from the EABC gains).  Other values are the\n"
        "hydrajax defaults.  At Ts = 0.01 s these limit-cycle on this plant (model.md §9-10):\n"
        "kept to reproduce the paper, not to run the rig."
    ),
    "baseline": (
        "Baseline {kind} gains: the hydrajax dataclass defaults, chosen by the vectorised\n"
        "grid of experiments/baseline_gains.py (0 / 4500 / 11,000 m, square and sine)."
    ),
    "robust_start": (
        "Robust-start {kind} gains: the baseline with a fast ESO (w0 = 300 rad/s), the DC\n"
        "anchor on (30 rad/s), 2 ms measurement pre-filters and (EABC / EFABC) kappa = 0.05:\n"
        "where the robust main job starts, since from the baseline the rigs with a\n"
        "load-stiffness mismatch run into the valve stops (experiments/robust_start.md)."
    ),
}
_PAPER_EFABC_NOTE = (
    "The paper prints no Delta_k or k_min/k_max: the schedule is the GainSchedule default,\n"
    "so eq. (36) clips k1f to [1, 60] and k2f to [100, 1500] 1/s, far below k1, k2 here."
)
_BASELINE_SOURCE = "experiments/baseline_gains.py"
_PRESET_FOOTER = "Generated by `python -m hydrajax.gains_io --write-presets`; do not edit by hand."


def preset_params(name: str, kind: str) -> ControllerParams:
    """A preset built from the dataclass defaults (what the shipped files must contain)."""
    _check_preset(name, kind)
    # Dataclass defaults = the baseline.  The fuzzy default is rebuilt here because the
    # class-level one was made at import time, perhaps before float64 was switched on.
    base = ControllerParams(kind=kind, fuzzy=default_fuzzy_params())
    if name == "baseline":
        return base
    if name == "robust_start":
        # Where the robust job starts (experiments/robust_start.md): from the
        # baseline every EABC / EFABC rig with a load-stiffness mismatch runs into the
        # valve's stops (overshoot ~500 %), so the robust loss is flat there.  The cause is
        # the ESO fused with the line estimator: the line resistance R ~ 2e5 N s/m on the
        # estimated piston leaves a pole near m w0^2 / (3 R) (0.027 1/s at w0 = 30), so
        # the disturbance estimate of a stiffness error settles in tens of seconds and the
        # velocity estimate is biased meanwhile; eq. (28)'s velocity term (kappa) turns
        # that bias into valve opening.  A faster ESO, kappa = 0.05 and the DC anchor
        # keep every sampled rig off the stops.
        fast = replace(
            base,
            w0_rad_per_s=300.0,
            dc_anchor_rad_per_s=30.0,
            prefilter_tau_x_p_s=0.002,
            prefilter_tau_p_s=0.002,
        )
        if kind == "pi":
            return fast
        return replace(fast, backstepping=replace(base.backstepping, kappa=0.05))
    # Paper section 5.4: the PI gains; EABC k1, k2, w0; EFABC "the same as EABC".  Only
    # the sections a file of this kind holds are changed, so the file reproduces it.
    if kind == "pi":
        return replace(base, w0_rad_per_s=10.0, pi=PIGains(kp_ma_per_n=0.002, ki_ma_per_n_s=0.005))
    paper_bs = replace(base.backstepping, k1_per_s=5e5, k2_per_s=1.1e5, kappa=1.0)
    return replace(base, w0_rad_per_s=10.0, backstepping=paper_bs)


def _check_preset(name: str, kind: str) -> None:
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; choose one of {PRESETS}")
    if kind not in CONTROLLER_KINDS:
        raise ValueError(f"unknown controller kind {kind!r}; choose one of {CONTROLLER_KINDS}")


def _presets_dir() -> pathlib.Path:
    return pathlib.Path(str(importlib.resources.files("hydrajax") / "presets"))


def preset_path(name: str, kind: str) -> pathlib.Path:
    """Path of a shipped preset file, ``hydrajax/presets/<name>_<kind>.yaml``."""
    _check_preset(name, kind)
    return _presets_dir() / f"{name}_{kind}.yaml"


def load_preset(name: str, kind: str) -> ControllerParams:
    """Load a shipped preset.

    Args:
        name: one of ``PRESETS`` ("paper_literal", "baseline").
        kind: controller kind, "pi", "eabc" or "efabc".

    Raises:
        ValueError: unknown name or kind.
        GainsFileError: the shipped file is missing or invalid.
    """
    return load_gains(preset_path(name, kind)).params


def list_presets() -> list[tuple[str, str]]:
    """The (name, kind) pairs whose preset file is shipped."""
    return [(n, k) for n in PRESETS for k in CONTROLLER_KINDS if (preset_path(n, k)).is_file()]


def write_presets(directory: str | os.PathLike[str] | None = None) -> list[pathlib.Path]:
    """(Re)generate every preset file from the dataclass defaults.

    Args:
        directory: where to write (default: the package's ``presets`` folder).

    Returns:
        The files written.
    """
    if not jax.config.jax_enable_x64:
        # float32 defaults would round the shipped numbers (e.g. the fuzzy widths).
        raise RuntimeError("write presets with float64 on (jax_enable_x64); main() does")
    out_dir = pathlib.Path(directory) if directory is not None else _presets_dir()
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name in PRESETS:
        for kind in CONTROLLER_KINDS:
            header = _PRESET_HEADERS[name].format(kind=kind) + "\n"
            if (name, kind) == ("paper_literal", "efabc"):
                header += _PAPER_EFABC_NOTE + "\n"
            header += _PRESET_FOOTER
            source = "paper section 5.4" if name == "paper_literal" else _BASELINE_SOURCE
            prov = {"preset": f"{name}_{kind}", "source": source}
            path = out_dir / f"{name}_{kind}.yaml"
            written.append(save_gains(path, preset_params(name, kind), prov, header=header))
    return written


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m hydrajax.gains_io --write-presets [--dir DIR]``."""
    parser = argparse.ArgumentParser(prog="python -m hydrajax.gains_io", description=__doc__)
    parser.add_argument("--write-presets", action="store_true", help="regenerate the presets")
    parser.add_argument("--dir", default=None, help="output folder (default: the package's)")
    args = parser.parse_args(argv)
    # A CLI entry point may set float64 (STYLE 5): the presets hold float64 defaults.
    jax.config.update("jax_enable_x64", True)
    if not args.write_presets:
        parser.print_help()
        return 2
    for p in write_presets(args.dir):
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
