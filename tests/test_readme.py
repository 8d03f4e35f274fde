"""README's Python API example runs, and gives the indices of the matching CLI call."""

from __future__ import annotations

import json
import pathlib
import re
import shlex

import pytest

from hydrajax import cli

ROOT = pathlib.Path(__file__).resolve().parents[1]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def blocks(text: str) -> list[tuple[str, str]]:
    """(language, code) of every fenced block, in order."""
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(text)]


def cli_call_after(all_blocks: list[tuple[str, str]], index: int) -> list[str]:
    """argv of the first ``hydrajax simulate`` bash block after block ``index``."""
    for lang, code in all_blocks[index + 1 :]:
        joined = code.replace("\\\n", " ")
        if lang == "bash" and "hydrajax simulate" in joined:
            line = next(x for x in joined.splitlines() if x.strip().startswith("hydrajax"))
            return shlex.split(line)[1:]
    raise AssertionError("no `hydrajax simulate` block after the Python example")


# slow: (25 s): a 20 s closed loop through the Python API and the CLI; the API's own tests
# (test_api.py) stay
@pytest.mark.slow
def test_readme_python_example_matches_the_cli(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)  # the example names files relative to the repository
    all_blocks = blocks((ROOT / "README.md").read_text(encoding="utf-8"))
    python = [i for i, (lang, _) in enumerate(all_blocks) if lang == "python"]
    assert python, "README has no ```python block"
    namespace: dict = {}
    for i in python:
        exec(compile(all_blocks[i][1], f"README.md python block {i}", "exec"), namespace)
    result = namespace["result"]
    capsys.readouterr()  # the example's prints
    argv = cli_call_after(all_blocks, python[0])
    assert cli.main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report["metrics"]) == set(result.metrics)
    for key, value in result.metrics.items():
        # Acceptance: 1e-9 (the CLI calls hydrajax.run itself: the same bits in practice).
        assert report["metrics"][key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
    assert report["healthy"] == result.health.healthy
    assert result.health.healthy  # the README says so
