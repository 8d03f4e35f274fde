"""``python -m hydrajax ...``: the same entry point as the ``hydrajax`` command."""

from hydrajax.cli import main

raise SystemExit(main())
