"""Rig logs: the CSV format a rig (or ``hydrajax simulate --log-out``) writes.

Format: a header row naming the columns, then one row per sample at the rig's sampling
period Ts::

    t_s,u_ma,x_p_m,p1s_pa,p2s_pa,force_n
    0.0,0.0,0.0,7500000.0,7500000.0,0.0
    0.01,0.1234,1.2e-07,7501234.5,7498765.5,12.5
    ...

=========  ========================================================================
t_s        sample time, s: increasing by Ts from row to row (any start)
u_ma       valve command applied during the period, mA (within +-u_max)
x_p_m      piston displacement as the displacement sensor reads it, m
p1s_pa     valve-port pressure of line A as its transducer reads it, Pa (gauge)
p2s_pa     the same for line B, Pa
force_n    load-cell force, N (optional)
=========  ========================================================================

SI units, as everywhere in hydrajax; the columns may come in any order; other columns are
refused (a misspelt ``force_n`` would otherwise be silently missing).  Several files are
several experiments.  :func:`read_log` refuses a bad log with one line naming the file and
the row (:class:`LogError`, a ``ValueError``).
"""

from __future__ import annotations

import csv
import difflib
import io
import math
import os
from typing import Any, NamedTuple

import numpy as np

from hydrajax import files

REQUIRED_COLUMNS: tuple[str, ...] = ("t_s", "u_ma", "x_p_m", "p1s_pa", "p2s_pa")
OPTIONAL_COLUMNS: tuple[str, ...] = ("force_n",)
COLUMNS: tuple[str, ...] = REQUIRED_COLUMNS + OPTIONAL_COLUMNS
PERIOD_RTOL = 1e-3
"""Allowed deviation of a time step from Ts, relative to Ts (10 us at 10 ms: a log printed
with 6 decimals of a second passes, a skipped or doubled sample does not)."""
MIN_ROWS = 2


class LogError(ValueError):
    """A log file that breaks the format; the message is one line naming file and row."""


class Log(NamedTuple):
    """One experiment's log (numpy arrays of shape (K,), SI).

    Attributes:
        t_s, u_ma, x_p_m, p1s_pa, p2s_pa: the required columns.
        force_n: the load cell, or None when the log has no ``force_n`` column.
        source: the file it was read from ("" when built in memory).
    """

    t_s: np.ndarray
    u_ma: np.ndarray
    x_p_m: np.ndarray
    p1s_pa: np.ndarray
    p2s_pa: np.ndarray
    force_n: np.ndarray | None = None
    source: str = ""


def log_from_trajectory(traj: Any, with_force: bool = True) -> Log:
    """What a rig logs of a simulated run (a ``closed_loop.Trajectory``, leaves (K,)).

    The sensed signals (``x_p_meas_m``, ``p1s_meas_pa``, ``p2s_meas_pa``: noise,
    quantisation and sensor faults included, NaN where a sensor dropped out), the applied
    (saturated) command ``u_ma`` and the true force as the load cell (no load-cell noise
    is modelled).
    """
    arr = lambda x: np.asarray(x, dtype=float)  # noqa: E731
    return Log(
        t_s=arr(traj.t_s),
        u_ma=arr(traj.u_ma),
        x_p_m=arr(traj.x_p_meas_m),
        p1s_pa=arr(traj.p1s_meas_pa),
        p2s_pa=arr(traj.p2s_meas_pa),
        force_n=arr(traj.force_n) if with_force else None,
    )


def format_log(log: Log) -> str:
    """The CSV text of ``log`` (``repr`` of each float: read back bit for bit)."""
    names = list(REQUIRED_COLUMNS) + (["force_n"] if log.force_n is not None else [])
    cols = [np.asarray(getattr(log, n), dtype=float) for n in names]
    n = cols[0].shape[0]
    if any(c.shape != (n,) for c in cols):
        raise ValueError(f"log columns must all have shape ({n},)")
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(names)
    for k in range(n):
        writer.writerow([repr(float(c[k])) for c in cols])
    return buf.getvalue()


def write_log(path: str | os.PathLike[str], log: Log) -> None:
    """Write ``log`` to ``path`` as CSV, atomically (``hydrajax.files``)."""
    files.write_text(path, format_log(log))


def _header(row: list[str], where: str) -> dict[str, int]:
    names = [c.strip() for c in row]
    index: dict[str, int] = {}
    for i, name in enumerate(names):
        if name in index:
            raise LogError(f"{where}: line 1: column {name!r} appears twice")
        if name not in COLUMNS:
            close = difflib.get_close_matches(name, COLUMNS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise LogError(
                f"{where}: line 1: unknown column {name!r}{hint}; the columns are "
                f"{', '.join(REQUIRED_COLUMNS)} and optionally {', '.join(OPTIONAL_COLUMNS)}"
            )
        index[name] = i
    missing = [c for c in REQUIRED_COLUMNS if c not in index]
    if missing:
        raise LogError(
            f"{where}: line 1: missing column{'s' if len(missing) > 1 else ''} "
            f"{', '.join(missing)} (header: {','.join(names)})"
        )
    return index


def parse_log(text: str, ts_s: float = 0.01, u_max_ma: float = 10.0, source: str = "") -> Log:
    """Parse and validate the CSV text of a log (see :func:`read_log`)."""
    where = source or "<log>"
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or not any(c.strip() for c in rows[0]):
        raise LogError(f"{where}: empty file; expected a header row {','.join(COLUMNS)}")
    index = _header(rows[0], where)
    values: list[list[float]] = []
    for line, row in enumerate(rows[1:], start=2):
        if not any(c.strip() for c in row):
            raise LogError(f"{where}: line {line}: empty row")
        if len(row) != len(rows[0]):
            raise LogError(f"{where}: line {line}: {len(row)} cells, the header has {len(rows[0])}")
        parsed = []
        for name, i in index.items():
            cell = row[i].strip()
            if not cell:
                raise LogError(f"{where}: line {line}: column {name}: empty cell")
            try:
                v = float(cell)
            except ValueError:
                raise LogError(
                    f"{where}: line {line}: column {name}: {cell!r} is not a number"
                ) from None
            if math.isnan(v):
                raise LogError(f"{where}: line {line}: column {name}: NaN")
            if math.isinf(v):
                raise LogError(f"{where}: line {line}: column {name}: {cell!r} is not finite")
            parsed.append(v)
        values.append(parsed)
    if len(values) < MIN_ROWS:
        raise LogError(
            f"{where}: {len(values)} data row(s); a log needs at least {MIN_ROWS} samples"
        )
    data = dict(zip(index, np.asarray(values, dtype=float).T, strict=True))
    _check_time(data["t_s"], ts_s, where)
    over = np.flatnonzero(np.abs(data["u_ma"]) > u_max_ma * (1.0 + 1e-12))
    if over.size:
        k = int(over[0])
        raise LogError(
            f"{where}: line {k + 2}: column u_ma: {data['u_ma'][k]:g} mA is outside the "
            f"current limit +-{u_max_ma:g} mA"
        )
    return Log(
        t_s=data["t_s"],
        u_ma=data["u_ma"],
        x_p_m=data["x_p_m"],
        p1s_pa=data["p1s_pa"],
        p2s_pa=data["p2s_pa"],
        force_n=data.get("force_n"),
        source=source,
    )


def _check_time(t: np.ndarray, ts_s: float, where: str) -> None:
    dt = np.diff(t)
    back = np.flatnonzero(dt <= 0.0)
    if back.size:
        k = int(back[0]) + 1  # the offending row (0-based data index)
        raise LogError(
            f"{where}: line {k + 2}: column t_s: {t[k]:g} s does not increase "
            f"(previous row {t[k - 1]:g} s)"
        )
    off = np.flatnonzero(np.abs(dt - ts_s) > PERIOD_RTOL * ts_s)
    if off.size:
        k = int(off[0]) + 1
        raise LogError(
            f"{where}: line {k + 2}: column t_s: step {dt[k - 1]:.6g} s from the previous "
            f"row, expected the sampling period {ts_s:g} s"
        )


def read_log(path: str | os.PathLike[str], ts_s: float = 0.01, u_max_ma: float = 10.0) -> Log:
    """Read and validate one log file.

    Args:
        path: the CSV file.
        ts_s: the rig's sampling period, s (every time step must equal it to
            ``PERIOD_RTOL``).
        u_max_ma: the valve's current limit, mA (|u_ma| must not exceed it).

    Returns:
        :class:`Log`.

    Raises:
        LogError: unreadable file, missing / unknown / repeated column, a non-numeric,
            empty, NaN or infinite cell, an empty row, fewer than 2 rows, time not
            increasing or not at the period, a command outside the limit; the message
            names the file and the line (the header is line 1).
    """
    source = os.fspath(path)
    try:
        with open(source, encoding="utf-8", newline="") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise LogError(f"{source}: cannot read log ({reason})") from None
    return parse_log(text, ts_s, u_max_ma, source)
