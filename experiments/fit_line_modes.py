"""Fit the `fitted` modal line (model.md §3) and report it against `jw` and the exact line.

Run once; it writes

* ``hydrajax/physics/line_fitted.npz``: the coefficient table the library interpolates
  (dimensionless, a smooth function of the dissipation number Dn);
* ``experiments/results/line_fitted.md``: the issue's error table for `jw` and `fitted`
  (n = 2/4/6/8/16 at 44, 93, 298 cSt), first-peak errors and passivity/stability checks;
* ``experiments/results/line_fitted.png``: the four eq. (1) entries, exact vs `jw` vs
  `fitted` (n = 6), at the three viscosities.

Usage: ``python experiments/fit_line_modes.py [--report-only]`` (about 2-4 min on 2 cores
for the table; ``--report-only`` reuses the committed table).

Method (the derivation is in the docstring of ``hydrajax.physics.line``).  Everything is
dimensionless: lambda = s l / c, pressures in Pa, flows as Z0 Q, so the exact eq. (1)
matrix is H(lambda; Dn) = [[sech G, -sqrt(N) tanh G], [tanh G / sqrt(N), sech G]] with
G = lambda sqrt(N(lambda / Dn)).

1. Acoustic blocks: the exact poles of the blocked line, G(p_i)^2 = -((i - 1/2) pi)^2,
   by Newton from the lossless p_i = j (i - 1/2) pi; each block's A_i is the real 2x2 with
   eigenvalues p_i, conj(p_i) and the exact modal shape v_i = [w_i sigma_i, p_i] as
   eigenvector (the exact residue of H at p_i is rank one, v_i u_i^T).
2. Friction block (n >= 3 only, it replaces the n-th acoustic mode): A = r I with r at the
   first viscous singularity of N, lambda = -Dn j_{2,1}^2 (I2 = 0): a real pole with a full
   2x2 residue that carries what no finite set of acoustic modes represents (the
   frequency-dependent friction's slow, non-modal part, up to 17 % of |H| at 44 cSt).
3. Residues: with the A_i fixed the response sum_i (lambda I - A_i)^-1 BG_i is linear in
   the BG_i, and each input column decouples.  Per column: weighted least squares on
   |H_modal - H| / max|H| over theta = omega l / c in (0, 2 pi] (weight 1; covers 0.5-200
   Hz at every depth: 200 Hz is theta = 4.8 at c = 907 m/s) and (2 pi, n_a pi] (weight
   0.003, keeps the out-of-band modes tame), a 1e-10 ridge toward the exact residues, the
   DC gain as an equality constraint and Re Z >= margin (impedance entry of that column)
   on a dense grid to 1e4 as inequalities (LSI by NNLS, Lawson and Hanson).
"""

from __future__ import annotations

import argparse
import io
import pathlib
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
from scipy import optimize, special

jax.config.update("jax_enable_x64", True)

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hydrajax import files, plotting  # noqa: E402
from hydrajax.physics import line  # noqa: E402
from hydrajax.physics.fluid import FluidProps  # noqa: E402

TABLE_PATH = ROOT / "hydrajax" / "physics" / "line_fitted.npz"
RESULTS = ROOT / "experiments" / "results"
N_MAX = 16
DN_MIN, DN_MAX, DN_POINTS = 0.01, 0.4, 41
BAND_THETA = 2.0 * np.pi  # weight-1 fit band, theta = omega l / c
OUT_WEIGHT = 0.003  # weight of (2 pi, n_a pi]
RIDGE = 1e-10  # toward the exact residues (friction block: toward 0)
MARGIN = 0.01  # Re Z >= MARGIN * Re Z_exact / (1 + (theta / theta_top)^2) on the grid
NUS = (44e-6, 93e-6, 298e-6)
NS = (2, 4, 6, 8, 16)
ENTRIES = (("P_d/P_u", 0, 0), ("P_d/Q_d", 0, 1), ("Q_u/P_u", 1, 0), ("Q_u/Q_d", 1, 1))


def exact_dimless(lam: np.ndarray, dn: float) -> np.ndarray:
    """Exact eq. (1) matrix in (P, Z0 Q) units at lambda = s l / c, shape (F, 2, 2).

    scipy's scaled Bessel functions (the library's own series/Hankel N agrees to 1e-10,
    tests/test_line.py); numpy here so that no grid size triggers a JAX compilation.
    """
    z = np.sqrt(np.asarray(lam, dtype=complex) / dn)
    r = np.sqrt(special.ive(0, z) / special.ive(2, z))
    g = lam * r
    sech, tanh = 1.0 / np.cosh(g), np.tanh(g)
    return np.stack([np.stack([sech, -r * tanh], -1), np.stack([tanh / r, sech], -1)], -2)


_acoustic_jit = jax.jit(line.fitted_acoustic_blocks, static_argnums=1)


def acoustic_blocks(dn: float, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact poles p_i (m,), blocks A_i (m, 2, 2) and exact residue blocks 2 Re K_i."""
    a, p, k = _acoustic_jit(jnp.asarray(dn), m)
    return np.asarray(a), np.asarray(p), 2.0 * np.asarray(k).real


def resolvent(lam: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(lambda I - A_i)^-1, shape (F, n, 2, 2)."""
    return np.linalg.inv(lam[:, None, None, None] * np.eye(2) - a[None])


def blocks_for(dn: float, n: int, a_ac: np.ndarray, bg_ac: np.ndarray):
    """Feedback blocks and the ridge targets of the n-block model (friction block if n >= 3)."""
    n_a = line.fitted_acoustic_count(n)
    a, bg0 = a_ac[:n_a], bg_ac[:n_a]
    if n_a < n:
        r = float(line.fitted_friction_pole(jnp.asarray(dn)))
        a = np.concatenate([a, r * np.eye(2)[None]])
        bg0 = np.concatenate([bg0, np.zeros((1, 2, 2))])
    return a, bg0, n_a


def least_squares_with_constraints(e_mat, f_vec, c_eq, d_eq, g_in, h_in):
    """min ||E x - f|| s.t. C x = d, G x >= h (Lawson and Hanson, ch. 23: LSI -> LDP -> NNLS).

    The equalities are eliminated with a null-space basis, x = x_p + Z t; with E Z = Q R,
    z = R t - Q^T f turns the problem into least distance min ||z|| s.t. A z >= b, whose
    solution is z = -r[:-1] / r[-1], r = [A^T; b^T] u - e_last for the NNLS solution u >= 0.
    Where the unconstrained solution is feasible (most cases) the constraints are inert.
    """
    x_p = np.linalg.lstsq(c_eq, d_eq, rcond=None)[0]
    _, _, vt = np.linalg.svd(c_eq)
    z_basis = vt[c_eq.shape[0] :].T  # null space of C
    if z_basis.shape[1] == 0:  # n = 1: the DC gain fixes every residue
        return x_p
    q, r = np.linalg.qr(e_mat @ z_basis)
    f_t = f_vec - e_mat @ x_p
    t_free = np.linalg.solve(r, q.T @ f_t)
    if np.all(g_in @ (x_p + z_basis @ t_free) >= h_in):
        return x_p + z_basis @ t_free
    r_inv = np.linalg.inv(r)
    a_ldp = g_in @ z_basis @ r_inv
    b_ldp = h_in - g_in @ x_p - a_ldp @ (q.T @ f_t)
    k = a_ldp.shape[1]
    e_nnls = np.concatenate([a_ldp.T, b_ldp[None, :]])
    f_nnls = np.zeros(k + 1)
    f_nnls[-1] = 1.0
    u, _ = optimize.nnls(e_nnls, f_nnls, maxiter=50 * e_nnls.shape[1])
    res = e_nnls @ u - f_nnls
    z = -res[:k] / res[k]
    t = r_inv @ (z + q.T @ f_t)
    return x_p + z_basis @ t


def fit_residues(dn: float, n: int, a_ac: np.ndarray, bg_ac: np.ndarray) -> np.ndarray:
    """BG_i (n, 2, 2) for one Dn and block count (steps 1-3 of the module docstring)."""
    a, bg0, n_a = blocks_for(dn, n, a_ac, bg_ac)
    theta_top = max(BAND_THETA, n_a * np.pi)
    nf = 500
    th = np.linspace(0.0, BAND_THETA, nf + 1)[1:]
    w = np.ones(nf)
    if theta_top > BAND_THETA:
        th = np.concatenate([th, np.linspace(BAND_THETA, theta_top, nf + 1)[1:]])
        w = np.concatenate([w, OUT_WEIGHT * np.ones(nf)])
    h = exact_dimless(1j * th, dn)
    res = resolvent(1j * th, a)
    scale = np.abs(h[:nf]).max(axis=0)
    # Passivity grid: dense to beyond the top mode, then logarithmic to 1e4.
    th_c = np.concatenate(
        [
            np.linspace(1e-3, theta_top + 4 * np.pi, 60 * (n_a + 6)),
            np.logspace(np.log10(theta_top + 4 * np.pi), 4, 300),
        ]
    )
    h_c = exact_dimless(1j * th_c, dn)
    res_c = resolvent(1j * th_c, a)
    a_inv = np.linalg.inv(a)
    dc = np.array([[1.0, -8.0 * dn], [0.0, 1.0]])
    bg = np.zeros((n, 2, 2))
    for col in range(2):
        rows, rhs = [], []
        for k in range(2):
            m = res[:, :, k, :].reshape(th.size, 2 * n) * (w / scale[k, col])[:, None]
            y = h[:, k, col] * w / scale[k, col]
            rows += [m.real, m.imag]
            rhs += [y.real, y.imag]
        m = np.concatenate(rows) / np.sqrt(nf)
        y = np.concatenate(rhs) / np.sqrt(nf)
        x0 = bg0[:, :, col].reshape(2 * n)
        c_eq = -np.concatenate(list(a_inv), axis=1)  # DC: -sum A_i^-1 BG_i[:, col]
        # Impedance entry of this column: Q_d input -> -P_d/Q_d; P_u input -> Q_u/P_u.
        k_z, sign = (1, 1.0) if col == 0 else (0, -1.0)
        g_in = sign * res_c[:, :, k_z, :].reshape(th_c.size, 2 * n).real
        z_ex = sign * h_c[:, k_z, col].real
        margin = MARGIN * z_ex / (1.0 + (th_c / theta_top) ** 2)
        e_mat = np.concatenate([m, np.sqrt(RIDGE) * np.eye(2 * n)])
        f_vec = np.concatenate([y, np.sqrt(RIDGE) * x0])
        x = least_squares_with_constraints(e_mat, f_vec, c_eq, dc[:, col], g_in, margin)
        viol = np.min(g_in @ x - margin)
        if viol < -1e-9 and n > 1:
            print(f"  warning: Dn {dn:.4g} n {n} col {col}: passivity margin short by {viol:.2e}")
        bg[:, :, col] = x.reshape(n, 2)
    return bg


def build_table() -> None:
    log_dn = np.linspace(np.log(DN_MIN), np.log(DN_MAX), DN_POINTS)
    a_tab = np.zeros((DN_POINTS, N_MAX - 1, 2, 2))
    bg_tab = {n: np.zeros((DN_POINTS, n, 2, 2)) for n in range(1, N_MAX + 1)}
    t0 = time.time()
    for j, ld in enumerate(log_dn):
        dn = float(np.exp(ld))
        a_ac, _, bg_ac = acoustic_blocks(dn, N_MAX)
        a_tab[j] = a_ac[: N_MAX - 1]
        for n in range(1, N_MAX + 1):
            bg_tab[n][j] = fit_residues(dn, n, a_ac, bg_ac)
        print(f"Dn {dn:.4f} done ({time.time() - t0:.0f} s)", flush=True)
    buf = io.BytesIO()  # compressed, then written by the one atomic writer
    np.savez_compressed(
        buf,
        log_dn=log_dn,
        a_acoustic=a_tab,
        **{f"bg_{n}": bg_tab[n] for n in range(1, N_MAX + 1)},
    )
    files.write_bytes(TABLE_PATH, buf.getvalue())
    print(f"wrote {TABLE_PATH.relative_to(ROOT)}")


# ----------------------------------------------------------------------------------------
# Report: the table for both methods, peaks, stability, passivity, figure
# ----------------------------------------------------------------------------------------


def consts(nu: float) -> line.LineConstants:
    f = FluidProps(p_amb_pa=0.0, nu_m2_per_s=nu, beta_e_pa=7e8, rho_kg_per_m3=850.0)
    return line.line_constants(f, line.LineGeometry())


def errors(nu: float, n: int, method: str, f_hz: np.ndarray) -> np.ndarray:
    c = consts(nu)
    s = 2j * np.pi * f_hz
    h = np.asarray(line.exact_transfer_eq1(s, c))
    m = np.asarray(line.modal_transfer(s, line.modal_line_eq1(c, n, method)))
    return np.abs(m - h).max(axis=0) / np.abs(h).max(axis=0)


def peak_error(nu: float, n: int, method: str) -> float:
    c = consts(nu)
    f = np.linspace(1.0, 130.0, 6001)
    s = 2j * np.pi * f
    f_ex, _ = line.first_peak(f, np.abs(np.asarray(line.exact_transfer_eq1(s, c))[:, 0, 0]))
    m = line.modal_line_eq1(c, n, method)
    f_m, _ = line.first_peak(f, np.abs(np.asarray(line.modal_transfer(s, m))[:, 0, 0]))
    return f_m / f_ex - 1.0


def passivity(nu: float, n: int, method: str) -> tuple[float, float]:
    """(min Re(-P_d/Q_d) / R, min Re(Q_u/P_u) R) on a dense grid 0-100 kHz; max Re(pole)."""
    c = consts(nu)
    r = float(c.resistance_pa_s_per_m3)
    f = np.concatenate([np.linspace(1e-3, 5e3, 50001), np.logspace(np.log10(5e3), 5, 2000)])
    m = line.modal_line_eq1(c, n, method)
    h = np.asarray(line.modal_transfer(2j * np.pi * f, m))
    z = min(np.min(-h[:, 0, 1].real) / r, np.min(h[:, 1, 0].real) * r)
    poles = np.linalg.eigvals(np.asarray(m.a))
    return z, float(np.max(poles.real))


def report() -> None:
    f_hz = np.linspace(0.5, 200.0, 4000)
    lines_md = [
        "# Modal line `jw` vs `fitted` against the exact line",
        "",
        "Made by `python experiments/fit_line_modes.py`; its table is",
        "`hydrajax/physics/line_fitted.npz`.",
        "beta_e 7e8 Pa, rho 850 kg/m^3, l 3.474 m, d 4 mm. Error = max_f |H_modal - H_exact| /",
        "max_f |H_exact| over 0.5-200 Hz (4000 points), per entry of eq. (1), in %; first peak =",
        "relative error of the first resonance frequency of |P_d/P_u|.",
        "",
        "| nu | method | n | first peak | P_d/P_u | P_d/Q_d | Q_u/P_u | Q_u/Q_d |",
        "|---|---|---|---|---|---|---|---|",
    ]
    checks = []
    for nu in NUS:
        for method in ("jw", "fitted"):
            for n in NS:
                e = 100 * errors(nu, n, method, f_hz)
                pk = 100 * peak_error(nu, n, method)
                z, pmax = passivity(nu, n, method)
                checks.append((nu, method, n, z, pmax))
                cells = " | ".join(f"{e[i, j]:.2f}" for _, i, j in ENTRIES)
                lines_md.append(f"| {nu * 1e6:.0f} cSt | {method} | {n} | {pk:+.2f} % | {cells} |")
    lines_md += [
        "",
        "Stability and passivity on a dense grid (0-5 kHz every 0.1 Hz, then log to 100 kHz):",
        "min Re Z over the two impedance entries, normalised (Re(-P_d/Q_d)/R, Re(Q_u/P_u) R),",
        "and the largest real part of a pole (rad/s).",
        "",
        "| nu | method | n | min Re Z (normalised) | max Re(pole), rad/s |",
        "|---|---|---|---|---|",
    ]
    for nu, method, n, z, pmax in checks:
        lines_md.append(f"| {nu * 1e6:.0f} cSt | {method} | {n} | {z:+.3e} | {pmax:.1f} |")
    out = RESULTS / "line_fitted.md"
    files.write_text(out, "\n".join(lines_md) + "\n")
    print("\n".join(lines_md))
    print(f"wrote {out.relative_to(ROOT)}")
    figure()


def figure() -> None:
    f = np.linspace(0.5, 200.0, 800)
    s = 2j * np.pi * f
    fig = plotting.figure((13, 8), layout="tight")
    axes = fig.subplots(3, 4, sharex=True)
    for row, nu in enumerate(NUS):
        c = consts(nu)
        h = np.asarray(line.exact_transfer_eq1(s, c))
        hj = np.asarray(line.modal_transfer(s, line.modal_line_eq1(c, 6, "jw")))
        hf = np.asarray(line.modal_transfer(s, line.modal_line_eq1(c, 6, "fitted")))
        for col, (name, i, j) in enumerate(ENTRIES):
            ax = axes[row, col]
            ax.semilogy(f, np.abs(h[:, i, j]), "k-", lw=2.0, label="exact")
            ax.semilogy(f, np.abs(hj[:, i, j]), "C1--", lw=1.2, label="jw, n = 6")
            ax.semilogy(f, np.abs(hf[:, i, j]), "C0:", lw=1.6, label="fitted, n = 6")
            if row == 0:
                ax.set_title(f"|{name}|")
            if col == 0:
                ax.set_ylabel(f"{nu * 1e6:.0f} cSt")
            if row == 2:
                ax.set_xlabel("f, Hz")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Eq. (1) entries (SI), exact vs jw vs fitted, n = 6")
    out = RESULTS / "line_fitted.png"
    plotting.save(fig, out, dpi=70)
    print(f"wrote {out.relative_to(ROOT)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--report-only", action="store_true", help="reuse the committed table")
    args = parser.parse_args()
    if not args.report_only:
        build_table()
    line.clear_fitted_table_cache()
    report()


if __name__ == "__main__":
    main()
