"""Calibration of a rig file from logged runs: least squares through the simulator.

Given a rig file, its working depth and one or more logs (``hydrajax.logs``: the applied
command and the sensed x_p, P_1s, P_2s, optionally the load cell), :func:`calibrate` fits
chosen rig parameters theta so that the **open-loop** simulation driven by each log's
command reproduces its measurements:

    min_theta  sum_e sum_c sum_k ((y_c,e,k(theta) - y~_c,e,k) / sigma_c)^2

* Parameters are the rig file's dotted keys (``fluid.beta_e_scale``, ``valve.k_q``,
  ``cylinder.f_coulomb_n``, ...; :data:`FITTABLE`), fitted in log coordinates
  z = log(value), so every value stays positive.  A key that is 0 in the rig file starts at
  :data:`START_IF_ZERO` (log coordinates cannot start at 0).
* Every experiment starts at rest (``physics.plant.equilibrium_state``) at the force its
  log begins with (the load cell if logged, else A_1 P_1s - A_2 P_2s of the first row:
  at rest the lines carry no flow, so valve-port and chamber pressures agree).
* sigma_c, the noise level of channel c, is not known beforehand: the first solve uses the
  spread of each logged channel, each later one the residual RMS of the previous solve
  (iteratively reweighted least squares, :data:`REWEIGHT_ROUNDS`).  At the end each
  weighted residual has unit variance, so the Gauss-Newton covariance is
  Cov(z) = (J^T J)^-1 with J = d r / d z (forward mode, one JVP per parameter), and the
  standard error of a value is value * sqrt(Cov_ii) (delta method).  That assumes white
  residuals; quantised or model-mismatched channels are not, and the errors are then
  optimistic.
* Identifiability: a parameter whose sensitivity column is (numerically) zero, whose
  relative standard error exceeds :data:`MAX_RELATIVE_SE`, or that correlates with another
  beyond :data:`MAX_CORRELATION` is reported as not identifiable from these logs (a
  constant command excites nothing: every column is zero).
* Solver: Levenberg-Marquardt (Marquardt's diagonal scaling, Nielsen's damping update)
  on one jitted residual program and one jitted ``jax.jacfwd`` of it (one JVP per
  parameter, ``SimConfig(adjoint="autodiff")`` so that forward mode runs through the RK4
  substeps).  Why not ``optimistix.LevenbergMarquardt``, the obvious choice: measured
  on this model (2 experiments x 4 s, 4 parameters, 2 cores), optimistix spent ~245 s
  compiling its solve (its step differentiates the model in both modes inside one while
  loop) and 1.5 s per step; the two programs here compile in ~32 s together and a step
  costs one Jacobian (1.9 s) -- the 2-minute budget rules optimistix out for now.  The
  loop is 30 lines of numpy on a P x P system (:func:`levenberg_marquardt`).

Friction: the Coulomb law F_c tanh(v / v_s) uses the rig file's v_s
(``cylinder.v_coulomb_m_per_s``), held fixed.  Below v_s the law is a damper F_c / v_s, so
v_s sets how F_c shows in the logs; with ``scenarios.COULOMB_SMOOTHING_S_PER_KG``'s v_s
proportional to F_c it would be a fixed 1e5 N s/m damper whatever F_c, and F_c could not
be fitted (measured: the fit ran off to 8 kN with correlation 1.000).  Explicit RK4 needs
F_c h / (m v_s) below about 2.8; :func:`calibrate` reports a fit that breaks the
:data:`FRICTION_STIFFNESS_LIMIT` margin.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import time
from collections.abc import Sequence
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from hydrajax import logs as logs_mod
from hydrajax import rig as rig_mod
from hydrajax.physics import plant as plant_mod
from hydrajax.physics.plant import PlantParams
from hydrajax.simulate import SimConfig, simulate_open_loop

CHANNELS: tuple[str, ...] = ("x_p_m", "p1s_pa", "p2s_pa", "force_n")
"""The logged channels the fit compares (force only where the log has it)."""

FITTABLE: tuple[str, ...] = (
    "fluid.beta_e_scale",
    "valve.k_q",
    "valve.tau_v_s",
    "valve.k_i_m_per_ma",
    "valve.p_supply_pa",
    "cylinder.stiffness_n_per_m",
    "cylinder.f_coulomb_n",
    "cylinder.damping_n_s_per_m",
    "cylinder.mass_kg",
    "cylinder.c_internal_m3_per_s_pa",
    "cylinder.c_external_m3_per_s_pa",
    "cylinder.b_load_n_s_per_m",
    "cylinder.v10_m3",
    "cylinder.v20_m3",
    "line.length_m",
    "line.diameter_m",
)
"""Rig-file keys :func:`calibrate` can fit (positive quantities: log coordinates)."""

START_IF_ZERO: dict[str, float] = {
    "cylinder.f_coulomb_n": 10.0,  # N: ~0.03 % of the paper rig's stall force
    "cylinder.damping_n_s_per_m": 1.0,  # N s/m
    "cylinder.c_internal_m3_per_s_pa": 1e-14,  # m^3/(s Pa): 0.15 ml/s at 15 MPa
    "cylinder.c_external_m3_per_s_pa": 1e-14,
    "cylinder.b_load_n_s_per_m": 1.0,
}
"""Start value of a fitted key that the rig file sets to 0."""

CALIBRATION_SUBSTEPS = SimConfig().n_substeps
"""RK4 substeps per period of the fits: the plant's own 40, so the fitted model is the one
the other commands simulate.  30 (``experiments/substep_study.py``'s accuracy floor) was
measured on the worked example: 100 s against 103 s for the whole command (compiling
dominates) and the same estimates to within a tenth of their standard errors, so nothing
to gain."""

REWEIGHT_ROUNDS = 3
"""Solves: the first with each channel's spread as its sigma, then the residual RMS.  Two
re-weightings moved sigma by < 1 % in the worked example (experiments/calibration.py)."""

MAX_CORRELATION = 0.95  # |rho| above this is "not identifiable from these logs"
MAX_RELATIVE_SE = 0.5
"""Relative standard error above which a value is called not identifiable (a 1-sigma band
reaching half the value says the logs hardly constrain it)."""

FRICTION_STIFFNESS_LIMIT = 1.4
"""F_c h / (m v_s) above which a fitted friction is reported: half RK4's stability bound
(the margin ``scenarios.COULOMB_SMOOTHING_S_PER_KG`` keeps too)."""

ZERO_SENSITIVITY = 1e-9
"""A Jacobian column whose norm is below this (in weighted residual per unit log-value,
against the largest column) is zero: the logs do not depend on that parameter."""


class CalibrationError(ValueError):
    """Calibration input that cannot be used (unknown key, logs of another rig, ...)."""


class Experiments(NamedTuple):
    """Logs padded to one length, stacked (leaves (E, K)); ``mask`` marks real samples."""

    u_ma: jnp.ndarray
    measured: jnp.ndarray  # (E, C, K) in CHANNELS order
    has: jnp.ndarray  # (E, C) 1.0 where the log has the channel
    mask: jnp.ndarray  # (E, K)
    force0_n: jnp.ndarray  # (E,) starting force


def check_names(names: Sequence[str]) -> tuple[str, ...]:
    """The fit's keys, validated (:class:`CalibrationError` naming the first bad one)."""
    out = []
    for name in names:
        if name not in FITTABLE:
            import difflib

            close = difflib.get_close_matches(name, FITTABLE, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise CalibrationError(
                f"{name!r} cannot be fitted{hint}; fittable keys: {', '.join(FITTABLE)}"
            )
        if name in out:
            raise CalibrationError(f"{name!r} is listed twice")
        out.append(name)
    if not out:
        raise CalibrationError("nothing to fit: give at least one key")
    return tuple(out)


def rig_value(rig: rig_mod.Rig, name: str) -> float:
    """The value of dotted key ``name`` in ``rig``."""
    section, key = name.split(".")
    if section == "fluid":
        return float(getattr(rig, key))
    return float(getattr(getattr(rig, section), key))


def with_values(rig: rig_mod.Rig, values: dict[str, float]) -> rig_mod.Rig:
    """``rig`` with the dotted keys of ``values`` replaced (plain floats)."""
    changes: dict[str, Any] = {}
    for name, v in values.items():
        section, key = name.split(".")
        if section == "fluid":
            changes[key] = float(v)
        else:
            current = changes.get(section, getattr(rig, section))
            changes[section] = dataclasses.replace(current, **{key: float(v)})
    return dataclasses.replace(rig, **changes)


def friction_stiffness(rig: rig_mod.Rig, f_coulomb_n: float, n_substeps: int) -> float:
    """F_c h / (m v_s): the Coulomb law's slope times the RK4 substep (explicit RK4 is
    stable below ~2.8 on the real axis)."""
    h = float(rig.ts_s) / n_substeps
    cyl = rig.cylinder
    return float(f_coulomb_n) * h / (float(cyl.mass_kg) * float(cyl.v_coulomb_m_per_s))


def plant_of(rig: rig_mod.Rig, names: tuple[str, ...], values, depth_m) -> PlantParams:
    """The rig's plant at ``depth_m`` with the fitted keys set to ``values`` (traceable)."""
    template = rig.template()
    beta_scale = rig.beta_e_scale
    for name, v in zip(names, values, strict=True):
        section, key = name.split(".")
        if section == "fluid":
            beta_scale = v
        else:
            part = dataclasses.replace(getattr(template, section), **{key: v})
            template = dataclasses.replace(template, **{section: part})
    return rig_mod.plant_at(depth_m, template, beta_scale, rig.temperature_c)


def stack_logs(logs: Sequence[logs_mod.Log], rig: rig_mod.Rig) -> Experiments:
    """Pad the logs to the longest (masked) and stack them."""
    n = max(len(log.t_s) for log in logs)
    u = np.zeros((len(logs), n))
    y = np.zeros((len(logs), len(CHANNELS), n))
    has = np.zeros((len(logs), len(CHANNELS)))
    mask = np.zeros((len(logs), n))
    f0 = np.zeros(len(logs))
    a1, a2 = float(rig.cylinder.a1_m2), float(rig.cylinder.a2_m2)
    for e, log in enumerate(logs):
        k = len(log.t_s)
        u[e, :k] = log.u_ma
        mask[e, :k] = 1.0
        for c, name in enumerate(CHANNELS):
            col = getattr(log, name)
            if col is not None:
                y[e, c, :k] = col
                has[e, c] = 1.0
        f0[e] = (
            log.force_n[0] if log.force_n is not None else a1 * log.p1s_pa[0] - a2 * log.p2s_pa[0]
        )
    return Experiments(*(jnp.asarray(a) for a in (u, y, has, mask, f0)))


def simulate_logs(
    plant: PlantParams, exps: Experiments, ts_s: float, n_substeps: int | None = None
) -> jnp.ndarray:
    """(E, C, K) simulated channels of every experiment (open loop, from rest)."""
    config = SimConfig(ts_s=ts_s, adjoint="autodiff")
    if n_substeps is not None:
        config = dataclasses.replace(config, n_substeps=int(n_substeps))

    def one(u, f0):
        built = plant_mod.build_plant(plant)
        x0 = plant_mod.equilibrium_state(built, f0)
        out = simulate_open_loop(plant, u, config, state0=x0).outputs
        return jnp.stack([getattr(out, name) for name in CHANNELS])

    return jax.vmap(one)(exps.u_ma, exps.force0_n)


def _without_position_offset(y: jnp.ndarray, mask: jnp.ndarray) -> jnp.ndarray:
    """(E, C, K) channels with each experiment's mean x_p (over its samples) removed."""
    x = y[:, 0]
    mean = jnp.sum(x * mask, axis=1, keepdims=True) / jnp.sum(mask, axis=1, keepdims=True)
    return y.at[:, 0].set(x - mean)


def _residuals(z, args):
    rig, names, depth_m, ts_s, exps, n_substeps, sigma = args
    sim = simulate_logs(plant_of(rig, names, jnp.exp(z), depth_m), exps, ts_s, n_substeps)
    weight = exps.has[:, :, None] * exps.mask[:, None, :] / sigma[None, :, None]
    # A displacement sensor's zero is arbitrary (and the start force, read from one noisy
    # sample, would put a false static x_p = F_0 / k into the fit): x_p is compared with
    # its mean removed, so only its motion counts.
    sim = _without_position_offset(sim, exps.mask)
    measured = _without_position_offset(exps.measured, exps.mask)
    r = (sim - measured) * weight
    # A diverged simulation is a large residual, not a NaN that poisons the solver.
    return jnp.where(jnp.isfinite(r), r, 1e6).reshape(-1)


def _channel_rms(r: np.ndarray, exps: Experiments, sigma: np.ndarray) -> np.ndarray:
    """Unweighted residual RMS per channel (SI), over the samples that channel has."""
    r = r.reshape(exps.measured.shape) * sigma[None, :, None]
    w = np.asarray(exps.has)[:, :, None] * np.asarray(exps.mask)[:, None, :]
    n = np.maximum(w.sum(axis=(0, 2)), 1.0)
    return np.sqrt((r**2).sum(axis=(0, 2)) / n)


def log_hash(log: logs_mod.Log) -> str:
    """sha256 of a log's CSV text (``logs.format_log``): what the fitted rig records."""
    return "sha256:" + hashlib.sha256(logs_mod.format_log(log).encode()).hexdigest()


def levenberg_marquardt(
    residuals,
    jacobian,
    z0: np.ndarray,
    max_steps: int = 50,
    xtol: float = 1e-8,
    ftol: float = 1e-10,
) -> tuple[np.ndarray, int]:
    """Minimise ||r(z)||^2 from ``z0``; ``residuals`` / ``jacobian`` map z to r / dr/dz.

    Marquardt's scaled damping (A + lam diag(A)) dz = -J^T r with Nielsen's update of lam
    from the gain ratio rho = actual / predicted decrease.  Stops when a step moves z by
    less than ``xtol`` (absolute: z are log-values, so relative in the values) or lowers
    the cost by less than ``ftol`` of itself.

    Returns:
        (z, accepted steps).
    """
    z = np.asarray(z0, dtype=float)
    r = residuals(z)
    cost = float(r @ r)
    jac = jacobian(z)
    lam, nu, accepted = 1e-3, 2.0, 0
    for _ in range(max_steps):
        a = jac.T @ jac
        g = jac.T @ r
        d = np.maximum(np.diag(a), 1e-12 * max(float(np.max(np.diag(a))), 1e-300))
        step = np.linalg.solve(a + lam * np.diag(d), -g)
        r_new = residuals(z + step)
        cost_new = float(r_new @ r_new) if np.all(np.isfinite(r_new)) else math.inf
        predicted = float(step @ (lam * d * step - g))
        rho = (cost - cost_new) / predicted if predicted > 0.0 else -1.0
        if rho > 0.0:
            z, r, accepted = z + step, r_new, accepted + 1
            done = np.max(np.abs(step)) < xtol or (cost - cost_new) <= ftol * cost
            cost = cost_new
            if done:
                break
            jac = jacobian(z)
            lam *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
        else:
            lam *= nu
            nu *= 2.0
            if lam > 1e16:  # no step lowers the cost: a (local) minimum
                break
    return z, accepted


def calibrate(
    rig: rig_mod.Rig,
    depth_m: float,
    logs: Sequence[logs_mod.Log],
    names: Sequence[str],
    *,
    max_steps: int = 50,
    n_substeps: int | None = None,
    progress=None,
) -> dict[str, Any]:
    """Fit ``names`` of ``rig`` to ``logs`` (module docstring).

    Args:
        rig: the rig file to start from (its values are the start).
        depth_m: the working depth of every log, m.
        logs: experiments (``logs.read_log``), each at the rig's sampling period.
        names: dotted rig-file keys to fit (:data:`FITTABLE`).
        max_steps: Levenberg-Marquardt steps per solve (:func:`levenberg_marquardt`).
        n_substeps: RK4 substeps per period (default :data:`CALIBRATION_SUBSTEPS`).
        progress: a callable taking one line of text, or None.

    Returns:
        {"rig": the fitted Rig, "names", "start", "fitted", "standard_error",
        "correlation" (P x P), "identifiable" {name: bool}, "problems" [lines: a value
        not identifiable (kept at its start), a friction the substep cannot carry],
        "warnings" [lines: |correlation| above :data:`MAX_CORRELATION`],
        "cost_before", "cost_after" (mean squared weighted residual, the final weights),
        "residual_rms" {channel: [before, after]}, "sigma" {channel}, "steps",
        "wall_s", "simulated_before", "simulated_after" (E, C, K) arrays}.
    """
    names = check_names(names)
    n_substeps = CALIBRATION_SUBSTEPS if n_substeps is None else int(n_substeps)
    if not logs:
        raise CalibrationError("no logs given")
    t0 = time.perf_counter()
    say = progress or (lambda text: None)
    start = np.array([rig_value(rig, n) or START_IF_ZERO.get(n, 0.0) for n in names])
    if np.any(start <= 0.0):
        bad = names[int(np.flatnonzero(start <= 0.0)[0])]
        raise CalibrationError(f"{bad} is 0 in the rig file: give it a positive start value")
    exps = stack_logs(logs, rig)
    ts_s = float(rig.ts_s)
    has = np.asarray(exps.has).astype(bool)
    spread = np.array(
        [
            np.std(np.asarray(exps.measured)[:, c][np.asarray(exps.mask) > 0])
            if has[:, c].any()
            else 1.0
            for c in range(len(CHANNELS))
        ]
    )
    sigma = np.where(spread > 0.0, spread, 1.0)
    z0 = jnp.log(jnp.asarray(start))
    static = (rig, names, float(depth_m), ts_s, exps, n_substeps)

    def fn(z, s):
        return _residuals(z, (*static, s))

    res_jit = jax.jit(fn)
    jac_jit = jax.jit(jax.jacfwd(fn))

    def residuals(z, s):
        return res_jit(jnp.asarray(z), jnp.asarray(s))

    z = np.asarray(z0)
    steps = 0
    for round_ in range(REWEIGHT_ROUNDS):
        sig_round = jnp.asarray(sigma)
        z, n_steps = levenberg_marquardt(
            lambda zz, s=sig_round: np.asarray(res_jit(jnp.asarray(zz), s)),
            lambda zz, s=sig_round: np.asarray(jac_jit(jnp.asarray(zz), s)),
            z,
            max_steps=max_steps,
        )
        steps += n_steps
        rms = _channel_rms(np.asarray(residuals(z, sigma)), exps, sigma)
        say(
            f"calibrate: solve {round_ + 1}/{REWEIGHT_ROUNDS}: {n_steps} LM steps, "
            f"{time.perf_counter() - t0:.1f} s"
        )
        sigma = np.where(has.any(axis=0) & (rms > 0.0), rms, sigma)
    sig = jnp.asarray(sigma)
    r_after = np.asarray(residuals(z, sig))
    jac = np.asarray(jac_jit(jnp.asarray(z), sig))  # (N, P)
    n_used = int(np.sum(has[:, :, None] * np.asarray(exps.mask)[:, None, :]))
    fitted = np.exp(np.asarray(z))
    col = np.linalg.norm(jac, axis=0)
    dead = col <= ZERO_SENSITIVITY * max(float(col.max()), 1e-300)
    info = jac.T @ jac
    problems: list[str] = []
    with np.errstate(divide="ignore", invalid="ignore"):
        live = ~dead
        cov = np.full((len(names), len(names)), np.inf)
        if live.any():
            sub = np.linalg.pinv(info[np.ix_(live, live)], rcond=1e-12)
            cov[np.ix_(live, live)] = sub
        sd_z = np.sqrt(np.where(np.diag(cov) >= 0.0, np.diag(cov), np.inf))
        corr = cov / np.outer(sd_z, sd_z)
    corr[~np.isfinite(corr)] = np.nan
    np.fill_diagonal(corr, 1.0)
    se = fitted * sd_z
    identifiable = {}
    for i, name in enumerate(names):
        ok = True
        if dead[i]:
            problems.append(f"{name}: the logs do not depend on it (zero sensitivity)")
            ok = False
        elif not sd_z[i] < MAX_RELATIVE_SE:
            size = f"{100 * sd_z[i]:.0f} % of" if sd_z[i] < 10 else f"{sd_z[i]:.2g} times"
            problems.append(
                f"{name}: standard error {size} the value: not identifiable from these logs"
            )
            ok = False
        identifiable[name] = ok
    warnings: list[str] = []
    for i, name in enumerate(names):
        for j in range(i + 1, len(names)):
            if np.isfinite(corr[i, j]) and abs(corr[i, j]) > MAX_CORRELATION:
                warnings.append(
                    f"{name} and {names[j]}: correlation {corr[i, j]:+.3f} (|rho| > "
                    f"{MAX_CORRELATION}): these logs fix mainly a combination of the two; "
                    "each alone is known only to its standard error"
                )
    # A value the logs do not determine is not reported as fitted: it keeps its start.
    for i, name in enumerate(names):
        if not identifiable[name]:
            fitted[i] = start[i]
    if "cylinder.f_coulomb_n" in names:
        f_c = float(fitted[names.index("cylinder.f_coulomb_n")])
        stiff = friction_stiffness(
            with_values(rig, dict(zip(names, fitted, strict=True))), f_c, n_substeps
        )
        if stiff > FRICTION_STIFFNESS_LIMIT:
            problems.append(
                f"cylinder.f_coulomb_n: {f_c:.4g} N with v_s = "
                f"{float(rig.cylinder.v_coulomb_m_per_s):g} m/s gives F_c h / (m v_s) = "
                f"{stiff:.2f} > {FRICTION_STIFFNESS_LIMIT}: the RK4 substep chatters; raise "
                "cylinder.v_coulomb_m_per_s in the rig file or the substeps"
            )
    r0 = np.asarray(residuals(z0, sig))
    # The simulated channels, read back from the weighted residuals (r sigma / w + y~ where
    # a channel is logged): no third program to compile.
    w = np.asarray(exps.has)[:, :, None] * np.asarray(exps.mask)[:, None, :]
    shape = exps.measured.shape
    measured = np.asarray(exps.measured)
    sim_before = np.where(w > 0, measured + r0.reshape(shape) * sigma[None, :, None], np.nan)
    sim_after = np.where(w > 0, measured + r_after.reshape(shape) * sigma[None, :, None], np.nan)
    rms_before = _channel_rms(r0, exps, sigma)
    rms_after = _channel_rms(r_after, exps, sigma)
    present = [c for c in range(len(CHANNELS)) if has[:, c].any()]
    fitted_rig = with_values(rig, dict(zip(names, (float(v) for v in fitted), strict=True)))
    if not any(identifiable.values()):
        problems.append("nothing is identifiable from these logs: the rig file is unchanged")
    return {
        "rig": fitted_rig,
        "names": names,
        "depth_m": float(depth_m),
        "start": dict(zip(names, (float(v) for v in start), strict=True)),
        "fitted": dict(zip(names, (float(v) for v in fitted), strict=True)),
        "standard_error": dict(zip(names, (float(v) for v in se), strict=True)),
        "correlation": corr,
        "identifiable": identifiable,
        "problems": problems,
        "warnings": warnings,
        "cost_before": float(np.sum(r0**2) / max(n_used, 1)),
        "cost_after": float(np.sum(r_after**2) / max(n_used, 1)),
        "residual_rms": {CHANNELS[c]: [float(rms_before[c]), float(rms_after[c])] for c in present},
        "sigma": {CHANNELS[c]: float(sigma[c]) for c in present},
        "steps": steps,
        "samples": n_used,
        "wall_s": time.perf_counter() - t0,
        "log_hashes": [log_hash(log) for log in logs],
        "log_sources": [log.source for log in logs],
        "simulated_before": sim_before,
        "simulated_after": sim_after,
        "measured": np.asarray(exps.measured),
        "mask": np.asarray(exps.mask),
        "has": has,
    }
