"""C code export of a tuned controller (``hydrajax export``, docs/deployment.md).

One module per job:

* :mod:`hydrajax.export.tables`: the constants the C code needs, evaluated by the JAX
  code itself: the gains, the rig's nominal data and the front-end matrices tabulated
  over depth;
* :mod:`hydrajax.export.codegen`: writes ``hydrajax_ctrl.h``, ``hydrajax_ctrl.c`` (the
  templates under ``export/c/``) and the generated ``hydrajax_ctrl_constants.h`` with its
  provenance;
* :mod:`hydrajax.export.runtime`: builds the exported code with the system C compiler and
  drives it from Python (ctypes), the reference runtime of the parity tests;
* :mod:`hydrajax.export.loop`: the JAX plant closed around the C controller;
* :mod:`hydrajax.export.parity`: how closely the C controller reproduces the JAX one;
* :mod:`hydrajax.export.statespace`: the controller linearised at an operating point.
"""

from hydrajax.export.codegen import ExportError, export_c
from hydrajax.export.tables import DEFAULT_DEPTHS_M, ExportTables, export_tables

__all__ = ["DEFAULT_DEPTHS_M", "ExportError", "ExportTables", "export_c", "export_tables"]
