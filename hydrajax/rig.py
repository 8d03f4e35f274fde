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
finite and inside its physical range, each error one line naming the key
(``cylinder.a1_m2: ...``).  The structural checks and messages are ``schema``'s, shared with
the gain files, the uncertainty block and the tuning config.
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


# Admissible values per key: (low, high, low is open).  Physical, not typical: a bore of
# 1 km is accepted, a negative one is not.
_POSITIVE = (0.0, math.inf, True)
_NONNEG = (0.0, math.inf, False)
_SECTIONS: dict[str, tuple[type, dict[str, tuple[float, float, bool]]]] = {
    "line": (LineGeometry, {"length_m": _POSITIVE, "diameter_m": _POSITIVE}),
    "cylinder": (
        CylinderParams,
        {
            "a1_m2": _POSITIVE,
            "a2_m2": _POSITIVE,
            "v10_m3": _POSITIVE,
            "v20_m3": _POSITIVE,
            "c_internal_m3_per_s_pa": _NONNEG,
            "c_external_m3_per_s_pa": _NONNEG,
            "mass_kg": _POSITIVE,
            "damping_n_s_per_m": _NONNEG,
            "stiffness_n_per_m": _POSITIVE,
            "f_coulomb_n": _NONNEG,
            "v_coulomb_m_per_s": _POSITIVE,
            "b_load_n_s_per_m": _NONNEG,
            "f_external_n": (-math.inf, math.inf, False),
        },
    ),
    "valve": (
        ValveParams,
        {
            "tau_v_s": _POSITIVE,
            "k_i_m_per_ma": _POSITIVE,
            "k_q": _POSITIVE,
            "p_supply_pa": _POSITIVE,
            "p_return_pa": _NONNEG,
            "dp_transition_pa": _POSITIVE,
            "u_max_ma": _POSITIVE,
        },
    ),
    "sensors": (
        SensorParams,
        {f.name: _NONNEG for f in dataclasses.fields(SensorParams)},
    ),
}
_FLUID = {"beta_e_scale": _POSITIVE, "temperature_c": (-5.0, 60.0, False)}
_TOP = ("schema", "name", "fluid", "line", "cylinder", "valve", "sensors", "sampling")


def _value(v: Any, key: str, bounds: tuple[float, float, bool]) -> float:
    lo, hi, open_low = bounds
    x = schema.number(v, key, error=RigFileError)
    if (open_low and x <= lo) or x < lo or x > hi:
        low = f"> {lo:g}" if open_low else f">= {lo:g}"
        rule = low if math.isinf(hi) else f"{low} and <= {hi:g}"
        raise RigFileError(f"{x!r} is out of range: must be {rule}", key)
    return x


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
        changes["ts_s"] = _value(sampling["ts_s"], "sampling.ts_s", _POSITIVE)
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


def provenance(rig: Rig | None, estimator_method: str = DEFAULT_ESTIMATOR_METHOD) -> dict[str, str]:
    """What a gain file records of the rig it was tuned on (``provenance.rig``): its name,
    :func:`content_hash` and :func:`line_models`; None is the paper's rig."""
    rig = Rig() if rig is None else rig
    return {"name": rig.name, "hash": content_hash(rig), **line_models(rig, estimator_method)}


def gains_rig_warning(gain_provenance: Any, rig: Rig | None, gains_label: str) -> str | None:
    """One line when gains tuned on another rig are loaded onto ``rig`` (a warning,
    never a refusal), else None.  Gain files from before rig files record no rig: they were
    tuned on the paper's."""
    recorded = gain_provenance.get("rig") if isinstance(gain_provenance, dict) else None
    if not isinstance(recorded, dict) or "hash" not in recorded:
        recorded = provenance(None)
    here = provenance(rig)
    if recorded["hash"] == here["hash"]:
        return None
    # Gain files from before `fitted` lines record no line models: their truth lines were `jw`.
    was = recorded.get("truth_lines", f"jw, n = {DEFAULT_TRUTH_MODES}")
    same = was == here["truth_lines"]
    lines = "" if same else f" (truth lines {was}, here {here['truth_lines']})"
    return (
        f"warning: {gains_label} was tuned on rig {recorded.get('name', '?')!r} "
        f"({str(recorded['hash'])[:19]}), not on this one ({here['name']!r}, "
        f"{here['hash'][:19]}){lines}; its gains may not suit this rig"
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
