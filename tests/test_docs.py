"""The documentation site (docs/, mkdocs.yml): it builds strictly, its commands are the
parsers' commands and its examples run (test_history_words.py checks its words)."""

from __future__ import annotations

import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
FENCE = re.compile(r"^```(\w*)[^\n]*\n(.*?)^```", re.MULTILINE | re.DOTALL)
INLINE = re.compile(r"`(hydrajax [^`]+)`")
HEREDOC = re.compile(r"<<-?\s*'?(\w+)'?")
SHELL = ("bash", "sh", "shell", "console")
"""How the work was organised has no place in the docs: the pages speak of the project."""


def pages() -> list[pathlib.Path]:
    return sorted(DOCS.rglob("*.md"))


def blocks(path: pathlib.Path, languages: tuple[str, ...]) -> list[str]:
    """The fenced code blocks of ``path`` in one of ``languages``, in order."""
    text = path.read_text(encoding="utf-8")
    return [m.group(2) for m in FENCE.finditer(text) if m.group(1) in languages]


def shell_commands(script: str) -> list[list[str]]:
    """Commands of a shell block as word lists: continuations joined, heredoc bodies and
    comments dropped, split at ``&&``, ``||``, ``;`` and ``|`` outside quotes."""
    lines, out, end = script.replace("\\\n", " ").splitlines(), [], None
    for line in lines:
        if end is not None:
            end = None if line.strip() == end else end
            continue
        m = HEREDOC.search(line)
        if m:
            end = m.group(1)
            line = line[: m.start()]
        lexer = shlex.shlex(line, posix=True, punctuation_chars=True)
        lexer.whitespace_split = True
        lexer.commenters = "#"
        command: list[str] = []
        for word in lexer:
            if word in ("&&", "||", ";", "|", "&"):
                out.append(command)
                command = []
            elif not word.startswith(">"):
                command.append(word)
        out.append(command)
    return [c for c in out if c]


def hydrajax_argv(words: list[str]) -> list[str] | None:
    """argv after ``hydrajax`` of a command (leading ``VAR=value`` words skipped), or None."""
    while words and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*=.*", words[0]):
        words = words[1:]
    if words[:1] != ["hydrajax"]:
        return None
    return words[1:]


def documented_commands() -> list[tuple[str, bool, list[str]]]:
    """(page, complete, argv) of every ``hydrajax`` command the pages show: in a shell
    block (complete: it must run as written) or in an inline code span (a fragment that
    prose completes, so required arguments may be missing)."""
    found = []
    for page in pages():
        name = str(page.relative_to(DOCS))
        for block in blocks(page, SHELL):
            for command in shell_commands(block):
                argv = hydrajax_argv(command)
                if argv is not None:
                    found.append((name, True, argv))
        for span in INLINE.findall(page.read_text(encoding="utf-8")):
            # Spans with placeholders ("[--flag]", "a|b", "...", "<kind>") are prose.
            if not re.search(r"[\[\]|<>]|\.\.\.", span):
                found.append((name, False, shlex.split(span)[1:]))
    return found


class _UsageError(Exception):
    pass


def test_every_documented_command_parses(monkeypatch):
    """Each ``hydrajax ...`` command the pages show is accepted by the parser it names
    (``build_parser`` imports the command modules but computes nothing)."""
    from hydrajax.cli import build_parser
    from hydrajax.cli.common import CliParser

    def error(self, message):
        raise _UsageError(message)

    monkeypatch.setattr(CliParser, "error", error)  # subparsers share the class
    commands = documented_commands()
    assert len(commands) > 30, "the pages show fewer commands than expected: extraction broke"
    bad = []
    for page, complete, argv in commands:
        # --devices is checked against this machine's device count; any count parses here.
        argv = ["1" if i and argv[i - 1] == "--devices" else word for i, word in enumerate(argv)]
        try:
            build_parser(argv).parse_args(argv)
        except SystemExit as exc:  # --help: prints and exits 0
            if exc.code != 0:
                bad.append(f"{page}: hydrajax {shlex.join(argv)}: exit {exc.code}")
        except _UsageError as exc:
            if complete or "arguments are required" not in str(exc):
                bad.append(f"{page}: hydrajax {shlex.join(argv)}: {exc}")
    assert not bad, "\n".join(bad)


DOCS_TOOLS_MISSING = 'the docs tools are not installed: pip install -e ".[docs]"'


def _mkdocs_available() -> None:
    for module in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python"):
        pytest.importorskip(module, reason=DOCS_TOOLS_MISSING)


# Not slow: the build takes ~6 s (the CLI hook imports the command modules; mkdocstrings
# reads the source statically).
def test_site_builds_strictly(tmp_path):
    _mkdocs_available()
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    # The generated parts are there: every command's help, the figures, the included table.
    cli_page = (site / "cli" / "index.html").read_text(encoding="utf-8")
    from hydrajax.cli import COMMANDS

    for command in COMMANDS:
        assert f"usage: hydrajax {command}" in cli_page, command
    assert (site / "repo/experiments/results/pareto/pareto.png").is_file()
    verify = (site / "tuning-and-verification" / "index.html").read_text(encoding="utf-8")
    assert "robust EFABC (<code>tuned_efabc.yaml</code>)" in verify
    assert "hydrajax.api.run" in (site / "api" / "index.html").read_text(encoding="utf-8")


def _hydrajax_on_path(tmp_path: pathlib.Path) -> dict[str, str]:
    """Environment whose ``hydrajax`` is this checkout's, run by this interpreter."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    shim = bin_dir / "hydrajax"
    shim.write_text(f'#!/bin/sh\nexec {shlex.quote(sys.executable)} -m hydrajax "$@"\n')
    shim.chmod(0o755)
    path = f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"
    pythonpath = os.pathsep.join(p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p)
    return {**os.environ, "PATH": path, "PYTHONPATH": pythonpath}


# slow: (~1 min with a warm compilation cache, ~3 min cold on 2 cores): the tutorial's ten
# CLI calls in subprocesses, each compiling its programs (a quick robust tune alone ~80 s)
@pytest.mark.slow
def test_own_rig_tutorial_runs_as_written(tmp_path):
    if shutil.which("bash") is None:
        pytest.skip("the tutorial's blocks are bash")
    script = "\n".join(blocks(DOCS / "tutorials" / "own-rig.md", SHELL))
    assert "hydrajax calibrate" in script and "hydrajax verify" in script
    proc = subprocess.run(
        ["bash", "-euo", "pipefail", "-c", script],
        cwd=tmp_path,
        env=_hydrajax_on_path(tmp_path),
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    study = tmp_path / "my_rig_study"
    fitted = yaml.safe_load((study / "my_rig_fit.yaml").read_text())
    record = fitted["calibration"]["fitted"]
    # The page says the fit lands near the stand-in rig's 0.85 and 4.6e7 N/m: 2 % and 5 %
    # leave room for the noise of 2 s logs, far less than the 15 % the fit has to move.
    assert record["fluid.beta_e_scale"]["value"] == pytest.approx(0.85, rel=0.02)
    assert record["cylinder.stiffness_n_per_m"]["value"] == pytest.approx(4.6e7, rel=0.05)
    assert fitted["uncertainty"]["depth_m"] == [2000.0, 4000.0]  # kept from my_rig.yaml
    gains = yaml.safe_load((study / "my_efabc.yaml").read_text())
    assert gains["controller"] == "efabc"
    assert (study / "verify_my_rig" / "report.md").is_file()


# slow: (~6 s warm, under a minute cold): the tour's Python blocks in a fresh interpreter,
# one closed-loop run compiled and one differentiated
@pytest.mark.slow
def test_getting_started_python_blocks_run(tmp_path):
    code = blocks(DOCS / "getting-started.md", ("python",))
    assert code, "getting-started.md has no python block"
    # A fresh interpreter starts JAX in float32: the first block must switch to float64.
    assert "jax_enable_x64" in code[0].splitlines()[0]
    # The blocks name a gain file relative to the repository root, as the page runs them.
    gains = tmp_path / "tuning" / "results"
    gains.mkdir(parents=True)
    shutil.copy(ROOT / "tuning" / "results" / "tuned_efabc.yaml", gains)
    (tmp_path / "tour.py").write_text("\n\n".join(code), encoding="utf-8")
    proc = subprocess.run(
        [sys.executable, "tour.py"],
        cwd=tmp_path,
        env=_hydrajax_on_path(tmp_path),
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    out = proc.stdout
    assert "M_e_n" in out
    for name in ("kp", "ki", "w0"):
        line = next(x for x in out.splitlines() if x.startswith(f"d loss / d {name}:"))
        value = float(line.split(":")[1])
        assert value == value and abs(value) < float("inf"), line  # finite, not NaN
