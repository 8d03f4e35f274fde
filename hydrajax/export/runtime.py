"""Reference runtime of the exported C controller: build it, drive it from Python (ctypes).

    ctrl = CController.build("exported/")        # gcc -std=c99 -O2 -shared
    ctrl.init(depth_m, m0)                       # m0 = (x_p_m, p1s_pa, p2s_pa)
    u_ma, diag = ctrl.step((x, p1, p2), f_ref_n, f_ref_rate_n_per_s)
    out = ctrl.replay(depth_m, x_p_m, p1s_pa, p2s_pa, f_ref_n, f_ref_rate_n_per_s)

The state is an opaque buffer of ``hj_state_size()`` bytes, so Python never mirrors the
C struct layout; ``hj_meas`` and ``hj_diag`` are mirrored field by field (their order is
the header's).
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import pathlib
import shutil
import subprocess
import tempfile
from typing import NamedTuple

import numpy as np

WARNING_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
"""What the exported code must compile cleanly with (tests/test_export_c.py)."""


class Meas(ctypes.Structure):
    _fields_ = [
        ("x_p_m", ctypes.c_double),
        ("p1s_pa", ctypes.c_double),
        ("p2s_pa", ctypes.c_double),
    ]


DIAG_FIELDS = (
    "force_pipeline_n",
    "force_valve_port_n",
    "p1c_hat_pa",
    "p2c_hat_pa",
    "v_hat_m_per_s",
    "d_hat_m_per_s2",
    "u_raw_ma",
    "k1f_per_s",
    "k2f_per_s",
    "theta4_hat",
    "theta5_hat",
)


class Diag(ctypes.Structure):
    _fields_ = [(name, ctypes.c_double) for name in DIAG_FIELDS] + [("flags", ctypes.c_uint)]


# hj_diag.flags bits (hydrajax_ctrl.h).
FLAG_SATURATED = 0x01
FLAG_HELD = 0x02
FLAG_NONFINITE = 0x04
FLAG_OUT_OF_RANGE = 0x08
FLAG_REF_HELD = 0x10
FLAG_NOT_READY = 0x20
FLAG_COMMAND_ZEROED = 0x40


class Replay(NamedTuple):
    """The exported controller's commands and diagnostics over a measurement stream."""

    u_ma: np.ndarray
    diag: dict[str, np.ndarray]
    flags: np.ndarray


def compiler() -> str | None:
    """The system C compiler (``$CC``, else gcc, else cc), or None."""
    for name in (os.environ.get("CC"), "gcc", "cc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def compile_checked(
    src_dir: str | os.PathLike[str], extra: tuple[str, ...] = ()
) -> subprocess.CompletedProcess:
    """Compile ``hydrajax_ctrl.c`` to an object file with ``WARNING_FLAGS`` and -O2 (the
    warnings check); returns the finished process (``returncode``, ``stderr``)."""
    cc = compiler()
    if cc is None:
        raise FileNotFoundError("no C compiler found ($CC, gcc, cc)")
    src = pathlib.Path(src_dir)
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [
            cc,
            *WARNING_FLAGS,
            "-O2",
            *extra,
            "-c",
            str(src / "hydrajax_ctrl.c"),
            "-o",
            str(pathlib.Path(tmp) / "hj.o"),
        ]
        return subprocess.run(cmd, capture_output=True, text=True, check=False)


def build_shared(
    src_dir: str | os.PathLike[str], out: str | os.PathLike[str] | None = None
) -> pathlib.Path:
    """Build the exported code as a shared library (``-std=c99 -O2``, warnings as errors)."""
    cc = compiler()
    if cc is None:
        raise FileNotFoundError("no C compiler found ($CC, gcc, cc)")
    src = pathlib.Path(src_dir)
    if out is None:
        # Named by the sources' content: the dynamic loader keeps a library loaded by its
        # path, so a rebuilt export under the old name would load the old code.
        digest = hashlib.sha256()
        for name in ("hydrajax_ctrl.h", "hydrajax_ctrl.c", "hydrajax_ctrl_constants.h"):
            digest.update((src / name).read_bytes())
        out = src / f"libhydrajax_ctrl-{digest.hexdigest()[:16]}.so"
    lib = pathlib.Path(out)
    cmd = [
        cc,
        *WARNING_FLAGS,
        "-O2",
        "-fPIC",
        "-shared",
        str(src / "hydrajax_ctrl.c"),
        "-o",
        str(lib),
        "-lm",
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise RuntimeError(f"building the exported controller failed: {proc.stderr.strip()}")
    return lib


class CController:
    """One instance of the exported controller, in a shared library."""

    def __init__(self, lib_path: str | os.PathLike[str]):
        self.lib = ctypes.CDLL(str(lib_path))
        self.lib.hj_state_size.restype = ctypes.c_ulong
        self.lib.hj_init.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.POINTER(Meas)]
        self.lib.hj_init.restype = ctypes.c_int
        self.lib.hj_set_depth.argtypes = [ctypes.c_void_p, ctypes.c_double]
        self.lib.hj_set_depth.restype = ctypes.c_int
        self.lib.hj_step.argtypes = [
            ctypes.c_void_p,
            ctypes.POINTER(Meas),
            ctypes.c_double,
            ctypes.c_double,
            ctypes.POINTER(Diag),
        ]
        self.lib.hj_step.restype = ctypes.c_double
        self.state_size_bytes = int(self.lib.hj_state_size())
        self._state = ctypes.create_string_buffer(self.state_size_bytes)
        self._meas = Meas()
        self._diag = Diag()

    @classmethod
    def build(cls, src_dir: str | os.PathLike[str]) -> CController:
        """Compile the export in ``src_dir`` and load it."""
        return cls(build_shared(src_dir))

    def init(self, depth_m: float, m0) -> int:
        """``hj_init``; ``m0`` = (x_p_m, p1s_pa, p2s_pa).  Returns its code."""
        meas = Meas(*(float(v) for v in m0))
        return int(self.lib.hj_init(self._state, float(depth_m), ctypes.byref(meas)))

    def set_depth(self, depth_m: float) -> int:
        return int(self.lib.hj_set_depth(self._state, float(depth_m)))

    def front_end_matrices(self, nz: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Phi, Gamma_prev, Gamma_now) held in the state now (``nz`` = HJ_NZ): the
        arrays that open ``hj_state`` (z, w_prev, phi, gamma_prev, gamma_now: doubles,
        no padding between them)."""
        raw = np.frombuffer(self._state.raw, dtype=np.float64, count=nz + 3 + nz * nz + 6 * nz)
        i = nz + 3
        phi = raw[i : i + nz * nz].reshape(nz, nz).copy()
        i += nz * nz
        g_prev = raw[i : i + 3 * nz].reshape(nz, 3).copy()
        g_now = raw[i + 3 * nz : i + 6 * nz].reshape(nz, 3).copy()
        return phi, g_prev, g_now

    def step(self, m, f_ref_n: float, f_ref_rate_n_per_s: float) -> tuple[float, dict[str, float]]:
        """``hj_step``: (command in mA, diagnostics with ``flags``)."""
        self._meas.x_p_m, self._meas.p1s_pa, self._meas.p2s_pa = (float(v) for v in m)
        u = self.lib.hj_step(
            self._state,
            ctypes.byref(self._meas),
            float(f_ref_n),
            float(f_ref_rate_n_per_s),
            ctypes.byref(self._diag),
        )
        diag = {name: getattr(self._diag, name) for name in DIAG_FIELDS}
        diag["flags"] = int(self._diag.flags)
        return float(u), diag

    def replay(self, depth_m, x_p_m, p1s_pa, p2s_pa, f_ref_n, f_ref_rate_n_per_s) -> Replay:
        """Open-loop replay of a logged stream: init at the first sample, then one step per
        sample (the first step repeats the first sample, as the closed loop does)."""
        x, p1, p2 = (np.asarray(a, dtype=np.float64) for a in (x_p_m, p1s_pa, p2s_pa))
        r, rd = np.asarray(f_ref_n, np.float64), np.asarray(f_ref_rate_n_per_s, np.float64)
        n = x.size
        self.init(depth_m, (x[0], p1[0], p2[0]))
        u = np.empty(n)
        flags = np.empty(n, dtype=np.int64)
        diag = {name: np.empty(n) for name in DIAG_FIELDS}
        for k in range(n):
            u[k], dk = self.step((x[k], p1[k], p2[k]), r[k], rd[k])
            flags[k] = dk["flags"]
            for name in DIAG_FIELDS:
                diag[name][k] = dk[name]
        return Replay(u, diag, flags)
