"""MkDocs hook: serve committed result figures from their repository paths.

The figures a study writes live next to its results (``experiments/results/...png``,
``tuning/results/...png``) and are committed there.  Copying them into ``docs/`` would
duplicate binary files that change whenever a study is rerun, so instead a page links a
figure as ``repo/<path in the repository>`` (``../repo/...`` from a page in a subfolder)
and this hook adds exactly the figures the pages link to the site, read from the
repository at build time.  A linked figure that does not exist is a warning, which
``mkdocs build --strict`` turns into a failed build.
"""

from __future__ import annotations

import logging
import pathlib
import re

from mkdocs.structure.files import File, Files

PREFIX = "repo/"
FIGURE_LINK = re.compile(r"\(\s*(?:\.\./)*repo/((?:experiments|tuning)/results/[\w./-]+\.png)\s*\)")
"""A markdown link target ``(repo/experiments/results/x.png)`` (``../`` allowed)."""

log = logging.getLogger("mkdocs.hooks.repo_figures")


def linked_figures(docs_dir: pathlib.Path) -> list[str]:
    """Repository paths of every figure a page links through ``repo/``, sorted."""
    found: set[str] = set()
    for page in docs_dir.rglob("*.md"):
        found.update(FIGURE_LINK.findall(page.read_text(encoding="utf-8")))
    return sorted(found)


def on_files(files: Files, config) -> Files:
    """MkDocs event: add the linked figures to the site's files."""
    docs_dir = pathlib.Path(config["docs_dir"]).resolve()
    root = pathlib.Path(config["config_file_path"]).resolve().parent
    for path in linked_figures(docs_dir):
        source = root / path
        if not source.is_file():
            log.warning("a page links figure %s, which is not in the repository", path)
            continue
        files.append(File.generated(config, PREFIX + path, abs_src_path=str(source)))
    return files
