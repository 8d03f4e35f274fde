"""``hydrajax export --format statespace``: the controller linearised at an operating point
agrees with a finite-difference linearisation of the JAX controller; the .npz and the
optional python-control model carry the names."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from hydrajax import cli, gains_io
from hydrajax.export import statespace as ssm

GAINS = "tuning/results/tuned_efabc.yaml"

# Agreement of the exact (jacfwd) and the finite-difference linearisations, in scaled
# units (each state, input and output divided by a typical magnitude), relative to the
# largest scaled entry: the acceptance figure.  Central differences with a step of 1e-6
# of the typical magnitude have a truncation error ~1e-12 and a rounding error ~1e-10.
FD_TOL = 1e-6


def _typical(names):
    """A typical magnitude per named signal, from its unit (the FD step and the scaling)."""
    out = []
    for n in names:
        if n.endswith("flow_m3_per_s"):
            out.append(1e-6)
        elif n.endswith("_pa") or n.endswith("pressure_pa"):
            out.append(1e6)
        elif n.endswith("_m_per_s2"):
            out.append(1.0)
        elif n.endswith("_m_per_s"):
            out.append(1e-4)
        elif n in ("x4f_m", "x4_hat_m"):
            out.append(1e-6)
        elif n.endswith("_m"):
            out.append(1e-4)
        elif n.endswith("_n_s"):
            out.append(1e2)
        elif n.endswith("_n_per_s") or n.endswith("_n"):
            out.append(1e3)
        elif n == "theta4_hat":
            out.append(1e9)
        elif n == "theta5_hat":
            out.append(1e5)
        elif n.endswith("_per_s"):
            out.append(1e2)
        elif n == "u_ma":
            out.append(1.0)
        else:
            raise AssertionError(f"no typical magnitude for {n}")
    return np.asarray(out)


@pytest.fixture(scope="module")
def linearised():
    params = gains_io.load_gains(GAINS).params
    op, model = ssm.operating_point(params, None, 4500.0, 2000.0, 2.0)
    ss = ssm.linearise(params, at=(op, model))
    return params, ss, op, model


def test_statespace_matches_finite_differences_of_the_jax_controller(linearised):
    params, ss, op, model = linearised
    f = jax.jit(ssm.step_function(params, model, op.state))
    sx, sw, sy = _typical(ss.states), _typical(ss.inputs), _typical(ss.outputs)
    x0, w0 = jnp.asarray(op.x), jnp.asarray(op.w)
    fd_a, fd_c = np.zeros_like(ss.a), np.zeros_like(ss.c)
    fd_b, fd_d = np.zeros_like(ss.b), np.zeros_like(ss.d)
    # The spool estimate at rest is a rounding residue (-6e-20 m here), and the metering
    # edges switch at 0 (eq. 14; the line-drop correction reads them): jax.jacfwd takes
    # the side the residue is on, and a central difference would average the two sides
    # (0.43748 against 0.43744 for d x4 / d x4).  Along x4 the difference is one-sided,
    # second order, towards that side.
    spool = ss.states.index("x4_hat_m")
    for j in range(x0.size):
        h = 1e-6 * sx[j]
        if j == spool:
            h = h if float(x0[j]) >= 0.0 else -h
            x1, y1 = f(x0.at[j].add(h), w0)
            x2, y2 = f(x0.at[j].add(2 * h), w0)
            xz, yz = f(x0, w0)
            fd_a[:, j] = (-3 * np.asarray(xz) + 4 * np.asarray(x1) - np.asarray(x2)) / (2 * h)
            fd_c[:, j] = (-3 * np.asarray(yz) + 4 * np.asarray(y1) - np.asarray(y2)) / (2 * h)
            continue
        xp, yp = f(x0.at[j].add(h), w0)
        xm, ym = f(x0.at[j].add(-h), w0)
        fd_a[:, j] = (np.asarray(xp) - np.asarray(xm)) / (2 * h)
        fd_c[:, j] = (np.asarray(yp) - np.asarray(ym)) / (2 * h)
    for j in range(w0.size):
        h = 1e-6 * sw[j]
        xp, yp = f(x0, w0.at[j].add(h))
        xm, ym = f(x0, w0.at[j].add(-h))
        fd_b[:, j] = (np.asarray(xp) - np.asarray(xm)) / (2 * h)
        fd_d[:, j] = (np.asarray(yp) - np.asarray(ym)) / (2 * h)
    for exact, fd, rows, cols in (
        (ss.a, fd_a, sx, sx),
        (ss.b, fd_b, sx, sw),
        (ss.c, fd_c, sy, sx),
        (ss.d, fd_d, sy, sw),
    ):
        scale = cols[None, :] / rows[:, None]
        e, g = exact * scale, fd * scale
        assert np.max(np.abs(e - g)) <= FD_TOL * max(1.0, np.max(np.abs(e)))
    # Not a trivial model: the command depends on the force reference and on the readings.
    assert abs(ss.d[0, ss.inputs.index("force_ref_n")]) > 0
    assert np.any(ss.d[0, :3] != 0)


def test_statespace_sample_period_names_and_operating_point(linearised):
    params, ss, op, _ = linearised
    assert ss.dt_s == 0.01
    assert ss.a.shape == (len(ss.states), len(ss.states))
    assert ss.b.shape == (len(ss.states), len(ss.inputs)) and ss.d.shape == (4, 5)
    assert ss.inputs == ("x_p_m", "p1s_pa", "p2s_pa", "force_ref_n", "force_ref_rate_n_per_s")
    assert ss.outputs[0] == "u_ma" and len(set(ss.states)) == len(ss.states)
    # The rig holds 2000 N: the estimated force at the operating point is that force (the
    # pipeline model is exact at DC), within 1 N of settling residue.
    assert abs(ss.y_op[1] - 2000.0) < 1.0


def test_cli_writes_npz_with_names(tmp_path, capsys):
    out = tmp_path / "ss"
    code = cli.main(
        [
            "export",
            "--gains",
            GAINS,
            "--out",
            str(out),
            "--format",
            "statespace",
            "--depth-m",
            "4500",
            "--force-n",
            "2000",
            "--settle-s",
            "2",
        ]
    )
    capsys.readouterr()
    assert code == 0
    data = np.load(out / "controller_ss.npz")
    assert data["A"].shape[0] == len(data["states"]) and float(data["dt_s"]) == 0.01
    assert list(data["inputs"])[:3] == ["x_p_m", "p1s_pa", "p2s_pa"]
    import json

    prov = json.loads(str(data["provenance"]))
    assert prov["operating_point"] == {"depth_m": 4500.0, "force_n": 2000.0, "settle_s": 2.0}
    assert prov["gains"]["path"] == GAINS
    # The file reads back as the same model.
    back = ssm.load_npz(out / "controller_ss.npz")
    assert np.array_equal(back.a, data["A"]) and back.states == tuple(data["states"])


def test_python_control_statespace_has_the_same_matrices(linearised):
    control = pytest.importorskip("control", reason="python-control not installed (optional)")
    _, ss, _, _ = linearised
    sys = ssm.to_control(ss)  # load_control(path) is the same from a written .npz
    assert np.array_equal(sys.A, ss.a) and np.array_equal(sys.D, ss.d)
    assert sys.dt == ss.dt_s and list(sys.input_labels) == list(ss.inputs)
    assert isinstance(sys, control.StateSpace)
