"""A compiled yardstick for the JAX plant: the same rhs and RK4 period in numba.

``hydrajax bench`` asks how far JAX is from what this CPU does on this model.  The answer
needs a hand-written, compiled version of exactly the same arithmetic: the plant vector
field of ``hydrajax.physics.plant.rhs`` (spool, metering edges with the smooth signed
root of model.md §4, two eq. (2) modal lines, chamber continuity, piston and load), integrated
by classical RK4 with ``n_substeps`` substeps per sampling period and the command held
(ZOH), open loop, from the rest state.  The modal matrices, the rest state and every
parameter come from the JAX plant (``build_plant``, ``equilibrium_state``): they are
computed once per depth, outside the time loop, in both codes (``open_loop_start``); only
the time loop is re-implemented, and only the time loops are timed.

Two kernels, both ``@njit(fastmath=False)`` (IEEE arithmetic, no reassociation, so the
result can be compared with JAX to ~1e-12):

* ``run_one``: one trajectory, one core;
* ``run_batch``: trajectories in parallel with ``prange`` (all cores numba's thread pool
  has; ``numba.set_num_threads`` limits it).

numba is an optional extra (``pip install -e ".[bench]"``); without it
:func:`numba_available` is False and the benchmark's ``vs_numba`` entry is null.

State vector of one trajectory (``n`` modes per line): [x_v, x_p, v_p, P_1c, P_2c,
line A modes (n x [P_i, Q_i]), line B modes (n x [P_i, Q_i])].
"""

from __future__ import annotations

import importlib.util
from typing import Any

import numpy as np

from hydrajax.physics import plant as plant_mod
from hydrajax.simulate import open_loop_start

# Order of the scalars in ``consts`` (one row per trajectory).
CONSTS = (
    "tau_v_s",
    "k_i_m_per_ma",
    "k_q",
    "p_supply_pa",
    "p_return_pa",
    "dp_transition_pa",
    "u_max_ma",
    "a1_m2",
    "a2_m2",
    "v10_m3",
    "v20_m3",
    "c_internal",
    "c_external",
    "mass_kg",
    "damping",
    "stiffness",
    "f_coulomb_n",
    "v_coulomb",
    "b_load",
    "f_external_n",
    "beta_e_pa",
)


def numba_available() -> bool:
    """Whether the optional ``numba`` extra is installed."""
    return importlib.util.find_spec("numba") is not None


def plant_arrays(params: plant_mod.PlantParams) -> dict[str, np.ndarray]:
    """The numbers the compiled loop needs, from the JAX plant of B parameter sets.

    Args:
        params: B plants (leading axis B on every leaf).

    Returns:
        ``consts`` (B, len(CONSTS)), ``a`` and ``bg`` (B, n, 2, 2) of the eq. (2) modal
        line, ``x0`` (B, 5 + 4 n) the rest state, as float64 numpy arrays.
    """
    plants, x0 = open_loop_start(params)
    v, c, f = params.valve, params.cylinder, params.fluid
    cols = [
        v.tau_v_s,
        v.k_i_m_per_ma,
        v.k_q,
        v.p_supply_pa,
        v.p_return_pa,
        v.dp_transition_pa,
        v.u_max_ma,
        c.a1_m2,
        c.a2_m2,
        c.v10_m3,
        c.v20_m3,
        c.c_internal_m3_per_s_pa,
        c.c_external_m3_per_s_pa,
        c.mass_kg,
        c.damping_n_s_per_m,
        c.stiffness_n_per_m,
        c.f_coulomb_n,
        c.v_coulomb_m_per_s,
        c.b_load_n_s_per_m,
        c.f_external_n,
        f.beta_e_pa,
    ]
    b = x0.x_p_m.shape[0]
    consts = np.stack([np.broadcast_to(np.asarray(x, np.float64), (b,)) for x in cols], axis=1)
    state = np.concatenate(
        [
            np.stack([np.asarray(x0.x_v_m), np.asarray(x0.x_p_m), np.asarray(x0.v_p_m_per_s)], 1),
            np.stack([np.asarray(x0.p1c_pa), np.asarray(x0.p2c_pa)], 1),
            np.asarray(x0.line_a).reshape(b, -1),
            np.asarray(x0.line_b).reshape(b, -1),
        ],
        axis=1,
    )
    return {
        "consts": np.ascontiguousarray(consts),
        "a": np.ascontiguousarray(np.asarray(plants.line_eq2.a, np.float64)),
        "bg": np.ascontiguousarray(np.asarray(plants.line_eq2.bg, np.float64)),
        "x0": np.ascontiguousarray(state.astype(np.float64)),
    }


_KERNELS: dict[str, Any] = {}


def kernels() -> dict[str, Any]:
    """The compiled ``run_one`` / ``run_batch`` (built on first use; needs numba)."""
    if _KERNELS:
        return _KERNELS
    if not numba_available():
        raise RuntimeError('numba is not installed: pip install -e ".[bench]"')
    import numba

    # cache: the compiled kernels are kept beside this file (numba's own cache), so a second
    # benchmark or test process skips numba's ~15 s compile.
    njit = numba.njit(fastmath=False, cache=True)

    @njit
    def rhs(y, u, k, a, bg, out):
        # The same data flow and operation order as physics.plant.rhs (model.md §6).
        n = a.shape[0]
        tau_v, k_i, k_q, p_s, p_0, dp_t = k[0], k[1], k[2], k[3], k[4], k[5]
        a1, a2, v10, v20, c_i, c_e = k[7], k[8], k[9], k[10], k[11], k[12]
        mass, damp, stiff, f_c, v_c, b_load, f_ext, beta = (
            k[13],
            k[14],
            k[15],
            k[16],
            k[17],
            k[18],
            k[19],
            k[20],
        )
        x_v, x_p, v_p, p1c, p2c = y[0], y[1], y[2], y[3], y[4]
        ia, ib = 5, 5 + 2 * n
        # Line outputs: sums of the modal states (eq. 3); line B's flow output is -Q_2c.
        p1s = 0.0
        q1c = 0.0
        p2s = 0.0
        mq2c = 0.0
        for i in range(n):
            p1s += y[ia + 2 * i]
            q1c += y[ia + 2 * i + 1]
            p2s += y[ib + 2 * i]
            mq2c += y[ib + 2 * i + 1]
        q2c = -mq2c
        # Metering edges (eq. 13-14) with the smooth signed root dp / (dp^2 + dp_t^2)^(1/4).
        if x_v >= 0.0:
            dp1 = p_s - p1s
            dp2 = p2s - p_0
        else:
            dp1 = p1s - p_0
            dp2 = p_s - p2s
        r1 = dp1 * (1.0 / np.sqrt(np.sqrt(dp1 * dp1 + dp_t * dp_t)))
        r2 = dp2 * (1.0 / np.sqrt(np.sqrt(dp2 * dp2 + dp_t * dp_t)))
        q1s = k_q * x_v * r1
        q2s = k_q * x_v * r2
        # Modal lines, eq. (9): inputs [P_1c, Q_1s] and [P_2c, -Q_2s].
        for i in range(n):
            pa, qa = y[ia + 2 * i], y[ia + 2 * i + 1]
            out[ia + 2 * i] = (
                a[i, 0, 0] * pa + a[i, 0, 1] * qa + bg[i, 0, 0] * p1c + bg[i, 0, 1] * q1s
            )
            out[ia + 2 * i + 1] = (
                a[i, 1, 0] * pa + a[i, 1, 1] * qa + bg[i, 1, 0] * p1c + bg[i, 1, 1] * q1s
            )
            pb, qb = y[ib + 2 * i], y[ib + 2 * i + 1]
            out[ib + 2 * i] = (
                a[i, 0, 0] * pb + a[i, 0, 1] * qb + bg[i, 0, 0] * p2c + bg[i, 0, 1] * (-q2s)
            )
            out[ib + 2 * i + 1] = (
                a[i, 1, 0] * pb + a[i, 1, 1] * qb + bg[i, 1, 0] * p2c + bg[i, 1, 1] * (-q2s)
            )
        # Chambers (eq. 12), piston and load (eq. 11).
        v1 = v10 + a1 * x_p
        v2 = v20 - a2 * x_p
        leak = c_i * (p1c - p2c)
        out[3] = beta / v1 * (q1c - a1 * v_p - leak - c_e * p1c)
        out[4] = beta / v2 * (-q2c + a2 * v_p + leak - c_e * p2c)
        force = a1 * p1c - a2 * p2c
        f_load = f_c * np.tanh(v_p / v_c) + b_load * v_p + f_ext
        out[2] = (force - (damp * v_p + stiff * x_p) - f_load) / mass
        out[1] = v_p
        out[0] = (k_i * u - x_v) / tau_v

    @njit
    def run_one(x0, u_seq, k, a, bg, ts_s, n_substeps, force_out):
        # Force at the sampling instants, before u[j] acts (as simulate_open_loop).
        m = x0.shape[0]
        y = x0.copy()
        k1 = np.empty(m)
        k2 = np.empty(m)
        k3 = np.empty(m)
        k4 = np.empty(m)
        tmp = np.empty(m)
        dt = ts_s / n_substeps
        u_max = k[6]
        for j in range(u_seq.shape[0]):
            force_out[j] = k[7] * y[3] - k[8] * y[4]
            u = min(max(u_seq[j], -u_max), u_max)
            for _ in range(n_substeps):
                rhs(y, u, k, a, bg, k1)
                for i in range(m):
                    tmp[i] = y[i] + 0.5 * dt * k1[i]
                rhs(tmp, u, k, a, bg, k2)
                for i in range(m):
                    tmp[i] = y[i] + 0.5 * dt * k2[i]
                rhs(tmp, u, k, a, bg, k3)
                for i in range(m):
                    tmp[i] = y[i] + dt * k3[i]
                rhs(tmp, u, k, a, bg, k4)
                for i in range(m):
                    y[i] = y[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])

    @numba.njit(fastmath=False, parallel=True, cache=True)
    def run_batch(x0, u_seq, k, a, bg, ts_s, n_substeps, force_out):
        for b in numba.prange(x0.shape[0]):
            run_one(x0[b], u_seq[b], k[b], a[b], bg[b], ts_s, n_substeps, force_out[b])

    _KERNELS.update(rhs=rhs, run_one=run_one, run_batch=run_batch)
    return _KERNELS


def simulate_force(
    arrays: dict[str, np.ndarray],
    u_ma: np.ndarray,
    ts_s: float,
    n_substeps: int,
    parallel: bool = True,
) -> np.ndarray:
    """Open-loop force (B, K) of the compiled plant under commands ``u_ma`` (B, K).

    ``arrays`` from :func:`plant_arrays`; ``parallel``: ``run_batch`` (prange over the
    trajectories) or ``run_one`` called trajectory after trajectory on one core.
    """
    if isinstance(n_substeps, bool) or int(n_substeps) != n_substeps or n_substeps < 1:
        raise ValueError(f"n_substeps must be an integer >= 1, got {n_substeps!r}")
    u = np.ascontiguousarray(np.asarray(u_ma, np.float64))
    b = arrays["x0"].shape[0]
    if u.ndim != 2 or u.shape[0] != b:
        raise ValueError(f"u_ma must be (B, K) with B = {b} plants, got shape {u.shape}")
    k = kernels()
    out = np.empty(u.shape)
    args = (arrays["x0"], u, arrays["consts"], arrays["a"], arrays["bg"])
    if parallel:
        k["run_batch"](*args, float(ts_s), int(n_substeps), out)
    else:
        for i in range(b):
            k["run_one"](*(x[i] for x in args), float(ts_s), int(n_substeps), out[i])
    return out
