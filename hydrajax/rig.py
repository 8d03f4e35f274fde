"""Rig description files, schema ``hydrajax.rig/v1``: a user's own rig in YAML.

A rig file holds every number of the plant and of what the controller is told about it,
nested by component with the code's own field names and SI units in every key::

    schema: hydrajax.rig/v1
    name: paper rig (Table 2)
    fluid: {beta_e_scale: 1.0, temperature_c: 2.0}
    line: {length_m: 3.474, diameter_m: 0.004, n_modes: 6, modal_method: fitted}
    cylinder: {a1_m2: ..., stiffness_n_per_m: ..., f_coulomb_n: ..., ...}
    valve: {k_q: ..., tau_v_s: ..., p_supply_pa: ..., u_max_ma: ..., ...}
    sensors: {noise_p_pa: ..., quant_x_p_m: ..., filter_tau_p_s: ..., ...}
    sampling: {ts_s: 0.01}
    uncertainty: {...}          # optional: the robust job's block (scenarios.py)
    calibration: {...}          # optional: what `hydrajax calibrate` fitted (free form)

``fluid.beta_e_scale`` multiplies the depth model's effective bulk modulus (model.md §1; 1 = the
model.md §1 oil, entrained air lowers it); the oil's viscosity and density follow the depth model
at ``fluid.temperature_c``.  Every section and key may be left out: a missing one keeps the
paper's value (``template()``), so a rig file says only how a rig differs.

Loading is as strict as the gain files' (``gains_io``): ``yaml.safe_load`` only, no aliases,
tags or duplicate keys, unknown keys rejected with a near-miss suggestion, every number
finite and inside a plausible physical range (a value off by 1e3 or 1e6, a unit mixed up,
gets the scaled value as a hint), the rod side's area no larger than the bore side's, each
error one line naming the key (``cylinder.a1_m2: ...``).  A number written as text that
reads as a finite float (``21.0e6``, ``21e6``, ``2.1E+7``: YAML 1.1 takes an exponent without
a dot and sign for a string) is read as that number.  The structural checks and messages
are ``schema``'s, shared with the gain files, the uncertainty block and the tuning config.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import pathlib
from typing import Any

import jax.numpy as jnp
import yaml

from hydrajax import files, schema
from hydrajax.control.model import DEFAULT_ESTIMATOR_METHOD, DEFAULT_ESTIMATOR_MODES
from hydrajax.control.sensors import SensorParams
from hydrajax.physics import line as line_mod
from hydrajax.physics.cylinder import CylinderParams
from hydrajax.physics.fluid import fluid_at_depth
from hydrajax.physics.line import LineGeometry
from hydrajax.physics.plant import DEFAULT_TRUTH_METHOD, DEFAULT_TRUTH_MODES, PlantParams, plant_at
from hydrajax.physics.valve import ValveParams

SCHEMA = "hydrajax.rig/v1"
TS_DEFAULT_S = 0.01  # the real rig's sampling period (paper, model.md §7)
MODAL_METHODS = ("jw", "fitted")


class RigFileError(schema.SchemaError):
    """An invalid rig file; the message names the file and the key path."""


@dataclasses.dataclass(frozen=True)
class Rig:
    """One rig: the plant's components, the sensors and the controller's sampling period.

    Attributes:
        name: a label for reports.
        beta_e_scale: multiplies the depth model's effective bulk modulus (1 = the model.md §1 oil).
        temperature_c: oil temperature, C.
        line: line geometry (both lines alike).
        n_modes, modal_method: the truth plant's line model.
        cylinder, valve: component data (SI, the code's field names).
        sensors: sensor noise, quantisation and anti-aliasing filters.
        ts_s: sampling period of the controller, s.
        uncertainty: the optional ``uncertainty:`` block, as plain data (validated by
            ``scenarios.uncertainty_from_dict`` when read).
        calibration: the optional ``calibration:`` record ``hydrajax calibrate`` writes
            (logs' hashes, fitted keys, standard errors, cost before / after), plain data.
    """

    name: str = "paper rig (Table 2)"
    beta_e_scale: float = 1.0
    temperature_c: float = 2.0
    line: LineGeometry = LineGeometry()
    n_modes: int = DEFAULT_TRUTH_MODES
    modal_method: str = DEFAULT_TRUTH_METHOD
    cylinder: CylinderParams = CylinderParams()
    valve: ValveParams = ValveParams()
    sensors: SensorParams = SensorParams()
    ts_s: float = TS_DEFAULT_S
    uncertainty: dict[str, Any] | None = None
    calibration: dict[str, Any] | None = None

    def plant_params(self, depth_m) -> PlantParams:
        """The rig's truth plant at a working depth (traceable in ``depth_m``)."""
        return plant_at(depth_m, self.template(), self.beta_e_scale, self.temperature_c)

    def sensors_unless(self, given: SensorParams | None) -> SensorParams | None:
        """The sensors a run on this rig uses: ``given`` (command-line options) if any, else
        the rig file's, else None (ideal sensors, when the file sets every entry to 0)."""
        if given is not None:
            return given
        active = any(
            float(getattr(self.sensors, f.name)) > 0.0 for f in dataclasses.fields(self.sensors)
        )
        return self.sensors if active else None

    def is_paper(self) -> bool:
        """True when this rig's plant is the paper's (Table 2 and model.md §1 oil at 2 C; the
        name, sensors, sampling and uncertainty block may differ): the plant then takes
        the paper rig's own code paths, bit for bit."""
        mine, paper = rig_to_dict(self), rig_to_dict(Rig())
        return all(mine[k] == paper[k] for k in ("fluid", "line", "cylinder", "valve"))

    def base(self):
        """The rig as ``scenarios.RigBase`` (what sampled scenarios are drawn around);
        None for the paper's rig, whose scenarios keep their own path."""
        from hydrajax.scenarios import RigBase

        if self.is_paper():
            return None
        return RigBase(self.template(), float(self.beta_e_scale), float(self.temperature_c))

    def uncertainty_ranges(self, block: Any = None, where: str = "uncertainty"):
        """The ranges a robust job or a verification draws rigs from on this rig.

        ``block`` (e.g. a tuning config's ``uncertainty:``), else the rig file's own block,
        else the model.md §15 defaults moved onto this rig (``scenarios.ranges_around``: supply,
        line lengths and friction scale with the rig).  Keys given are absolute.
        """
        from hydrajax.scenarios import UncertaintyError, uncertainty_from_dict

        block = self.uncertainty if block is None else block
        try:
            ranges = uncertainty_from_dict(block, where, self.template(), self.temperature_c)
        except UncertaintyError as e:
            raise RigFileError(e.problem, e.key) from None
        given = set(block or ())
        if self.sensors_unless(None) is not None:
            # The file states its sensors: those replace the defaults (unless the block sets them).
            fixed = {
                f.name: float(getattr(self.sensors, f.name))
                for f in dataclasses.fields(self.sensors)
                if f.name not in given
            }
            ranges = dataclasses.replace(ranges, **fixed)
        return ranges

    def off_ranges(self):
        """Every uncertainty off at this rig's own values, ideal sensors
        (``scenarios.ranges_around(..., off=True)``: its nominal grid)."""
        from hydrajax.scenarios import ranges_around

        return ranges_around(self.template(), self.temperature_c, off=True)

    def template(self) -> PlantParams:
        """The rig's components as a PlantParams pytree (its fluid is the 0 m oil; the
        depth-dependent oil comes from :func:`plant_at`)."""
        return PlantParams(
            fluid=fluid_at_depth(0.0, self.temperature_c),
            line=self.line,
            valve=self.valve,
            cylinder=self.cylinder,
            n_modes=self.n_modes,
            modal_method=self.modal_method,
        )


# Admissible values per key: (low, high, unit), both ends closed.  Plausible, not typical:
# wide enough for any rig a hydraulic servo joint is built as (a bore of 1 mm^2 to 1 m^2, a
# supply of 0.5-70 MPa), narrow enough that a value in the wrong unit (21 for 21 MPa, 4 for a
# 4 mm line) is refused instead of simulated.
_Bounds = tuple[float, float, str]
_SECTIONS: dict[str, tuple[type, dict[str, _Bounds]]] = {
    "line": (LineGeometry, {"length_m": (1e-2, 1e4, "m"), "diameter_m": (1e-4, 0.5, "m")}),
    "cylinder": (
        CylinderParams,
        {
            "a1_m2": (1e-6, 1.0, "m^2"),
            "a2_m2": (1e-6, 1.0, "m^2"),
            "v10_m3": (1e-9, 1.0, "m^3"),
            "v20_m3": (1e-9, 1.0, "m^3"),
            "c_internal_m3_per_s_pa": (0.0, 1e-8, "m^3/(s Pa)"),
            "c_external_m3_per_s_pa": (0.0, 1e-8, "m^3/(s Pa)"),
            "mass_kg": (1e-3, 1e5, "kg"),
            "damping_n_s_per_m": (0.0, 1e7, "N s/m"),
            "stiffness_n_per_m": (1e2, 1e11, "N/m"),
            "f_coulomb_n": (0.0, 1e6, "N"),
            "v_coulomb_m_per_s": (1e-7, 1.0, "m/s"),
            "b_load_n_s_per_m": (0.0, 1e7, "N s/m"),
            "f_external_n": (-1e7, 1e7, "N"),
        },
    ),
    "valve": (
        ValveParams,
        {
            "tau_v_s": (1e-5, 1.0, "s"),
            "k_i_m_per_ma": (1e-8, 1e-3, "m/mA"),
            "k_q": (1e-7, 1e-1, "m^2/(s sqrt(Pa))"),
            "p_supply_pa": (5e5, 7e7, "Pa"),
            "p_return_pa": (0.0, 7e7, "Pa"),
            "dp_transition_pa": (1.0, 1e7, "Pa"),
            "u_max_ma": (1e-2, 1e3, "mA"),
        },
    ),
    "sensors": (
        SensorParams,
        {
            "noise_x_p_m": (0.0, 1e-2, "m"),
            "noise_p_pa": (0.0, 1e7, "Pa"),
            "quant_x_p_m": (0.0, 1e-2, "m"),
            "quant_p_pa": (0.0, 1e7, "Pa"),
            "filter_tau_x_p_s": (0.0, 1.0, "s"),
            "filter_tau_p_s": (0.0, 1.0, "s"),
        },
    ),
}
# beta_e_scale: entrained air lowers the oil's modulus, nothing stiffens it much past pure oil.
_FLUID: dict[str, _Bounds] = {
    "beta_e_scale": (1e-2, 2.0, ""),
    "temperature_c": (-5.0, 60.0, "C"),
}
_TS: _Bounds = (1e-5, 1.0, "s")
_TOP = ("schema", "name", "fluid", "line", "cylinder", "valve", "sensors", "sampling")


def _short(x: float) -> str:
    """A number as an engineer writes it: 5e5, 7e7, 0.01, -1e7, 1.5958e7."""
    if x == 0.0 or 1e-2 <= abs(x) < 1e3:
        return f"{x:.12g}"
    mantissa, exponent = f"{x:.11e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent)}"


def _as_number(v: Any, key: str) -> float:
    """A finite float from a YAML number, or from text that reads as one: PyYAML's YAML 1.1
    resolver takes ``21.0e6``, ``21e6`` and ``2.1E+7`` for strings, though every engineer
    means the number (bools, non-numeric text, NaN and infinities stay refused)."""
    if isinstance(v, str):
        try:
            x = float(v.strip())
        except ValueError:
            return schema.number(v, key, error=RigFileError)
        if not math.isfinite(x):
            raise RigFileError(f"expected a finite number, got text {v!r}", key)
        return x
    return schema.number(v, key, error=RigFileError)


def _typical(key: str, lo: float, hi: float) -> float:
    """A typical magnitude of ``key``: the paper rig's value, else the range's middle."""
    section, _, name = key.partition(".")
    paper = rig_to_dict(Rig()).get(section, {}).get(name)
    if isinstance(paper, float) and paper != 0.0:
        return abs(paper)
    return math.sqrt(lo * hi) if lo > 0.0 else hi * 1e-3


def _value(v: Any, key: str, bounds: _Bounds) -> float:
    lo, hi, unit = bounds
    x = _as_number(v, key)
    if lo <= x <= hi:
        return x
    sep = " to " if lo < 0 else "-"
    u = f" {unit}" if unit else ""
    hint = ""
    # A value in the wrong unit (MPa for Pa, mm for m) is off by 1e3 or 1e6: name the fix,
    # the scaled value nearest the paper rig's where several fit.  Not for C (an offset
    # scale) nor for the dimensionless scale, where no prefix applies.
    fits = [e for e in (3, -3, 6, -6) if x != 0.0 and lo <= x * 10.0**e <= hi]
    if fits and unit not in ("", "C"):
        ref = math.log10(_typical(key, lo, hi))
        exp = min(fits, key=lambda e: abs(math.log10(abs(x) * 10.0**e) - ref))
        plain = _short(x)
        meant = f"{plain}e{exp}" if "e" not in plain else _short(x * 10.0**exp)
        hint = f" ({plain}{u}: did you mean {meant}?)"
    raise RigFileError(f"{_short(x)} is out of range {_short(lo)}{sep}{_short(hi)}{u}{hint}", key)


def rig_from_dict(d: Any) -> Rig:
    """Validate a rig document (``yaml.safe_load`` output) and build the :class:`Rig`."""
    d = schema.mapping(d, "", error=RigFileError)
    schema.check_keys(
        d, "", ("schema",), (*_TOP[1:], "uncertainty", "calibration"), error=RigFileError
    )
    if d["schema"] != SCHEMA:
        raise RigFileError(f"expected {SCHEMA!r}, got {d['schema']!r}", "schema")
    base = Rig()
    changes: dict[str, Any] = {}
    if "name" in d:
        if not isinstance(d["name"], str):
            raise RigFileError(f"expected text, got {schema.type_name(d['name'])}", "name")
        changes["name"] = d["name"]
    fluid = schema.mapping(d.get("fluid", {}) or {}, "fluid", error=RigFileError)
    schema.check_keys(fluid, "fluid", (), tuple(_FLUID), error=RigFileError)
    for k, v in fluid.items():
        changes[k] = _value(v, f"fluid.{k}", _FLUID[k])
    for section, (_, bounds) in _SECTIONS.items():
        extra = ("n_modes", "modal_method") if section == "line" else ()
        sub = schema.mapping(d.get(section, {}) or {}, section, error=RigFileError)
        schema.check_keys(sub, section, (), (*bounds, *extra), error=RigFileError)
        values = {k: _value(v, f"{section}.{k}", bounds[k]) for k, v in sub.items() if k in bounds}
        changes[section] = dataclasses.replace(getattr(base, section), **values)
        if "n_modes" in sub:
            n = sub["n_modes"]
            if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= 64:
                raise RigFileError(f"expected an integer 1-64, got {n!r}", "line.n_modes")
            changes["n_modes"] = n
        if "modal_method" in sub:
            m = sub["modal_method"]
            if m not in MODAL_METHODS:
                raise RigFileError(
                    f"expected one of {', '.join(MODAL_METHODS)}, got {m!r}", "line.modal_method"
                )
            changes["modal_method"] = m
    sampling = schema.mapping(d.get("sampling", {}) or {}, "sampling", error=RigFileError)
    schema.check_keys(sampling, "sampling", (), ("ts_s",), error=RigFileError)
    if "ts_s" in sampling:
        changes["ts_s"] = _value(sampling["ts_s"], "sampling.ts_s", _TS)
    rig = dataclasses.replace(base, **changes)
    _check_consistency(rig)
    if d.get("uncertainty") is not None:
        from hydrajax.scenarios import UncertaintyError, uncertainty_from_dict

        try:
            uncertainty_from_dict(d["uncertainty"])
        except UncertaintyError as e:
            raise RigFileError(e.problem, e.key) from None
        rig = dataclasses.replace(rig, uncertainty=dict(d["uncertainty"]))
    if d.get("calibration") is not None:
        record = schema.mapping(d["calibration"], "calibration", error=RigFileError)
        rig = dataclasses.replace(rig, calibration=dict(record))
    return rig


def _check_consistency(rig: Rig) -> None:
    """Relations between keys that a per-key range cannot express."""
    cyl = rig.cylinder
    # The rod takes area from one side only: a2 == a1 is a double-rod cylinder, a2 > a1 none.
    if cyl.a2_m2 > cyl.a1_m2:
        raise RigFileError(
            f"{cyl.a2_m2!r} is above cylinder.a1_m2 ({cyl.a1_m2!r}): the rod side's area "
            "cannot exceed the bore side's (equal areas: a double-rod cylinder)",
            "cylinder.a2_m2",
        )
    if rig.valve.p_return_pa >= rig.valve.p_supply_pa:
        raise RigFileError(
            f"{rig.valve.p_return_pa!r} must be below valve.p_supply_pa "
            f"({rig.valve.p_supply_pa!r})",
            "valve.p_return_pa",
        )
    if rig.line.diameter_m >= rig.line.length_m:
        raise RigFileError(
            f"{rig.line.diameter_m!r} is not below line.length_m ({rig.line.length_m!r}): "
            "a line model needs a long thin pipe",
            "line.diameter_m",
        )


def rig_to_dict(rig: Rig) -> dict[str, Any]:
    """Plain data (YAML/JSON-ready), the inverse of :func:`rig_from_dict`."""

    def section(obj) -> dict[str, float]:
        return {f.name: float(getattr(obj, f.name)) for f in dataclasses.fields(obj)}

    d: dict[str, Any] = {
        "schema": SCHEMA,
        "name": rig.name,
        "fluid": {"beta_e_scale": float(rig.beta_e_scale), "temperature_c": rig.temperature_c},
        "line": {**section(rig.line), "n_modes": rig.n_modes, "modal_method": rig.modal_method},
        "cylinder": section(rig.cylinder),
        "valve": section(rig.valve),
        "sensors": section(rig.sensors),
        "sampling": {"ts_s": float(rig.ts_s)},
    }
    if rig.uncertainty is not None:
        d["uncertainty"] = rig.uncertainty
    if rig.calibration is not None:
        d["calibration"] = rig.calibration
    return d


def dumps(rig: Rig, header: str | None = None) -> str:
    """YAML text of a rig (keys in schema order), with an optional comment header."""
    text = yaml.safe_dump(rig_to_dict(rig), sort_keys=False, default_flow_style=False)
    if header:
        text = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines()) + text
    return text


def loads(text: str, source: str = "<string>") -> Rig:
    """Parse and validate rig-file text (errors name ``source`` and the key)."""
    try:
        doc = schema.strict_yaml(text, error=RigFileError)
        return rig_from_dict(doc)
    except RigFileError as e:
        raise RigFileError(e.problem, e.key, source) from None


def load_rig(path: str | os.PathLike[str]) -> Rig:
    """Read and validate a rig file."""
    p = pathlib.Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise RigFileError(
            f"cannot read the rig file ({e.__class__.__name__})", "", str(p)
        ) from None
    return loads(text, str(p))


def save_rig(path: str | os.PathLike[str], rig: Rig, header: str | None = None) -> None:
    """Write a rig file atomically."""
    files.write_text(path, dumps(rig, header))


def content_hash(rig: Rig) -> str:
    """sha256 of the rig's canonical content (key order and formatting do not count)."""
    blob = json.dumps(rig_to_dict(rig), sort_keys=True, separators=(",", ":"))
    return "sha256:" + hashlib.sha256(blob.encode()).hexdigest()


def line_models(
    rig: Rig | None, estimator_method: str = DEFAULT_ESTIMATOR_METHOD
) -> dict[str, str]:
    """Which line models made a result (every committed result says so): the truth
    plant's (the rig's ``modal_method`` and ``n_modes``) and the controller's estimator's
    (``ControllerParams.estimator_lines``, with ``DEFAULT_ESTIMATOR_MODES`` modes)."""
    rig = Rig() if rig is None else rig
    return {
        "truth_lines": f"{rig.modal_method}, n = {rig.n_modes}",
        "estimator_lines": f"{estimator_method}, n = {DEFAULT_ESTIMATOR_MODES}",
    }


# The sections that make the plant and the loop gains are tuned for; the name, comments,
# ``uncertainty:`` block and ``calibration:`` record describe the rig without changing it.
_PHYSICS = ("fluid", "line", "cylinder", "valve", "sensors", "sampling")


def _physics_hash_of(d: dict[str, Any]) -> str:
    blob = json.dumps({k: d.get(k) for k in _PHYSICS}, sort_keys=True, separators=(",", ":"))
    return "sha256:" + hashlib.sha256(blob.encode()).hexdigest()


def physics_hash(rig: Rig) -> str:
    """sha256 of the rig's physics only (fluid, line, cylinder, valve, sensors, sampling),
    not of its name or its ``uncertainty:`` and ``calibration:`` blocks: two rigs alike here
    run the same plant and loop, so gains tuned on one suit the other."""
    return _physics_hash_of(rig_to_dict(rig))


def provenance(rig: Rig | None, estimator_method: str = DEFAULT_ESTIMATOR_METHOD) -> dict[str, str]:
    """What a gain file records of the rig it was tuned on (``provenance.rig``): its name,
    :func:`content_hash`, :func:`physics_hash` and :func:`line_models`; None is the paper's
    rig."""
    rig = Rig() if rig is None else rig
    return {
        "name": rig.name,
        "hash": content_hash(rig),
        "physics_hash": physics_hash(rig),
        **line_models(rig, estimator_method),
    }


def _recorded_values(gain_provenance: Any, recorded: dict[str, Any]) -> dict[str, Any] | None:
    """The rig values behind a gain file's record, where it holds them: the tuning config's
    ``rig:`` (``tune`` writes the whole rig there), or the paper's rig when the recorded hash
    is the paper's; else None."""
    config = gain_provenance.get("config") if isinstance(gain_provenance, dict) else None
    if isinstance(config, dict) and isinstance(config.get("rig"), dict):
        try:
            return rig_to_dict(rig_from_dict(config["rig"]))
        except RigFileError:
            # A rig that today's ranges refuse still names its own values.
            return config["rig"]
    if recorded.get("hash") == content_hash(Rig()):
        return rig_to_dict(Rig())
    return None


def _differences(was: dict[str, Any], here: dict[str, Any], most: int = 4) -> str:
    """The physical keys that differ, ``line.length_m 3.474 there, 10 here``, at most
    ``most`` of them named."""
    diffs = []
    for section in _PHYSICS:
        a, b = was.get(section) or {}, here.get(section) or {}
        for key in dict.fromkeys([*b, *a]):
            if a.get(key) != b.get(key):
                there, now = _shown(a.get(key)), _shown(b.get(key))
                diffs.append(f"{section}.{key} {there} there, {now} here")
    more = f" and {len(diffs) - most} more" if len(diffs) > most else ""
    return "; ".join(diffs[:most]) + more


def _shown(v: Any) -> str:
    if isinstance(v, float):
        return _short(v)
    return "unset" if v is None else str(v)


def gains_rig_warning(gain_provenance: Any, rig: Rig | None, gains_label: str) -> str | None:
    """One line when gains tuned on another rig are loaded onto ``rig`` (a warning,
    never a refusal), else None.  Gain files from before rig files record no rig: they were
    tuned on the paper's.

    Only the physics counts (:func:`physics_hash`): a rig renamed, commented or given another
    ``uncertainty:`` block is the same rig.  The warning names the keys that differ when
    the gain file holds the values it was tuned on (its tuning config's ``rig:``)."""
    recorded = gain_provenance.get("rig") if isinstance(gain_provenance, dict) else None
    if not isinstance(recorded, dict) or "hash" not in recorded:
        recorded = provenance(None)
    rig = Rig() if rig is None else rig
    here = provenance(rig)
    if recorded["hash"] == here["hash"]:
        return None
    values = _recorded_values(gain_provenance, recorded)
    was_physics = _physics_hash_of(values) if values is not None else recorded.get("physics_hash")
    if was_physics == here["physics_hash"]:
        return None
    if values is not None:
        what = f" (differs in {_differences(values, rig_to_dict(rig))})"
    else:
        # Gain files from before `fitted` lines record no line models: their truth lines
        # were `jw`.
        was = recorded.get("truth_lines", f"jw, n = {DEFAULT_TRUTH_MODES}")
        same = was == here["truth_lines"]
        what = (
            " (the gain file records no rig values to name what differs)"
            if same
            else f" (truth lines {was}, here {here['truth_lines']})"
        )
    return (
        f"warning: {gains_label} was tuned on rig {recorded.get('name', '?')!r} "
        f"({str(recorded['hash'])[:19]}), not on this one ({here['name']!r}, "
        f"{here['hash'][:19]}){what}; its gains may not suit this rig"
    )


TEMPLATE_HEADER = """The paper's rig (Table 2, model.md §2-7) as a hydrajax.rig/v1 file.
Edit any value; a missing key keeps the value written here.  SI units in every key name.
fluid.beta_e_scale multiplies the depth model's effective bulk modulus (entrained air < 1)."""


def template() -> str:
    """The paper's rig as rig-file text (``hydrajax rig template``)."""
    return dumps(Rig(), TEMPLATE_HEADER)


def derived_quantities(rig: Rig, depth_m: float) -> dict[str, float]:
    """Numbers an engineer checks a rig file against (``hydrajax rig show``), SI.

    * ``oil_*``: the depth model's oil at ``depth_m`` with the rig's temperature and scale;
    * ``line_quarter_wave_hz``: c / (4 l), the lossless blocked-line resonance; the exact
      line's first resonance of |P_d / P_u| (``line_first_peak_hz``) sits near it;
    * ``hydraulic_stiffness_n_per_m``: beta (A1^2 / V10 + A2^2 / V20), the oil spring of the
      chambers at mid stroke, against the load stiffness;
    * ``valve_flow_full_m3_per_s``: k_q x_v,max sqrt(P_s / 2), the flow through one edge at
      full spool with half the supply across it (model.md §4 orifice law).
    """
    p = rig.plant_params(depth_m)
    fl, cyl, v = p.fluid, rig.cylinder, rig.valve
    const = line_mod.line_constants(fl, rig.line)
    c = float(jnp.sqrt(fl.beta_e_pa / fl.rho_kg_per_m3))
    freq = jnp.linspace(1.0, 4.0 * c / (4.0 * float(rig.line.length_m)), 4000)
    gain = jnp.abs(line_mod.exact_transfer_eq1(2j * jnp.pi * freq, const)[:, 0, 0])
    peak_hz, _ = line_mod.first_peak(freq, gain)
    k_h = float(fl.beta_e_pa) * (cyl.a1_m2**2 / cyl.v10_m3 + cyl.a2_m2**2 / cyl.v20_m3)
    x_max = v.k_i_m_per_ma * v.u_max_ma
    return {
        "depth_m": float(depth_m),
        "oil_beta_e_pa": float(fl.beta_e_pa),
        "oil_nu_m2_per_s": float(fl.nu_m2_per_s),
        "oil_rho_kg_per_m3": float(fl.rho_kg_per_m3),
        "sound_speed_m_per_s": c,
        "line_quarter_wave_hz": c / (4.0 * float(rig.line.length_m)),
        "line_first_peak_hz": float(peak_hz),
        "line_dissipation_number": float(const.dissipation_number),
        "hydraulic_stiffness_n_per_m": float(k_h),
        "load_stiffness_n_per_m": float(cyl.stiffness_n_per_m),
        "valve_flow_full_m3_per_s": float(v.k_q * x_max * math.sqrt(float(v.p_supply_pa) / 2.0)),
        "max_force_n": float(cyl.a1_m2 * v.p_supply_pa),
        "ts_s": float(rig.ts_s),
    }
