"""The one way hydrajax writes a file: atomically (temp file in the same folder + rename).

Every output (gain YAML, tuning config, checkpoint, CSV log, report, figure, sweep table)
goes through :func:`write_bytes`, so a reader, a resumed job or a SIGKILL sees the old file
or the new one, never half of one.  A crash can leave a hidden ``.NAME.*.tmp`` next to the
target, never a truncated target.

fsync policy (stated once, here): the temp file is fsynced before the rename, and the
folder after it where the platform allows opening a folder.  That costs a few ms per file,
which is nothing next to a simulation, and makes a written gain file survive a power cut.

New files get the permissions a plain ``open()`` would give (0666 minus the umask;
``mkstemp`` makes 0600); an existing target keeps its mode.
"""

from __future__ import annotations

import contextlib
import io
import os
import pathlib
import tempfile
from typing import Any

PathLike = str | os.PathLike

PNG_DPI = 110
"""Default resolution of figures written by :func:`write_figure`."""


def _mode_for(path: pathlib.Path) -> int:
    if path.exists():
        return path.stat().st_mode & 0o777
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_bytes(path: PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see the module docstring).

    Args:
        path: target file; its folder must exist.
        data: the complete new content.
    """
    path = pathlib.Path(path)
    folder = path.parent if str(path.parent) else pathlib.Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            with contextlib.suppress(OSError, AttributeError):  # no fchmod on some platforms
                os.fchmod(f.fileno(), _mode_for(path))
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    # Make the rename itself durable; not every platform can open a folder.
    with contextlib.suppress(OSError, AttributeError):
        dir_fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)


def write_text(path: PathLike, text: str) -> None:
    """Write UTF-8 ``text`` to ``path`` atomically (newlines as given, no translation)."""
    write_bytes(path, text.encode("utf-8"))


def write_npz(path: PathLike, arrays: dict[str, Any]) -> None:
    """``numpy.savez`` of ``arrays`` to ``path`` atomically (checkpoints)."""
    import numpy as np

    buf = io.BytesIO()
    np.savez(buf, **arrays)
    write_bytes(path, buf.getvalue())


def write_figure(
    fig: Any, path: PathLike, *, dpi: int = PNG_DPI, max_bytes: int | None = None
) -> None:
    """Save a matplotlib figure as PNG to ``path`` atomically.

    Args:
        fig: a ``matplotlib.figure.Figure`` (e.g. from :func:`hydrajax.plotting.figure`).
        path: target ``.png`` file.
        dpi: resolution.
        max_bytes: if given, the resolution is lowered (x0.85 a step, not below 50 dpi)
            until the PNG fits: committed figures stay small.
    """
    while True:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        data = buf.getvalue()
        if max_bytes is None or len(data) <= max_bytes or dpi <= 50:
            break
        dpi = int(dpi * 0.85)
    write_bytes(path, data)
