"""The text cites what the repository holds: docs/model.md sections, not an external spec,
an issue tracker or the history of the work.

Two checks over README.md, docs/ (pages, hooks, scripts), mkdocs.yml, pyproject.toml,
.ci/run, hydrajax/, tests/, experiments/ (*.py, *.md, *.yaml; not experiments/results/) and
tuning/ (*.py, *.yaml):

* no history or external-document words (a numbered work period or tracker number, ``SPEC``
  with a section number, ``PERF_NOTES``): each hit is listed as file:line;
* every ``model.md §k`` citation (also ``§k-m``, ``§k, §m``) names a section that exists as a
  ``## k.`` heading of docs/model.md.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
THIS = Path(__file__).resolve()

FORBIDDEN = [
    re.compile(p, re.IGNORECASE)
    for p in (
        r"\bsession \d",
        r"\bissues? \d+",
        r"\bticket",
        r"\bsprint",
        r"SPEC \d",
        r"PERF_NOTES",
    )
]

# "model.md §3", "model.md §2-6", "model.md §7, §15", "model.md §14 and §16"; a citation
# may wrap onto the next line of a comment or a string ("model.md\n# §15").
_SEP = r'[\s#"]+'
_ONE = r"§\d+(?:-\d+)?"
CITATION = re.compile(rf"model\.md{_SEP}({_ONE}(?:(?:,|and|or|{_SEP})+{_ONE})*)")


def _scanned_files() -> list[Path]:
    files = [ROOT / "README.md"]
    files += sorted(
        p for p in (ROOT / "docs").rglob("*") if p.suffix in (".md", ".py", ".js", ".yml")
    )
    files += [ROOT / "mkdocs.yml", ROOT / "pyproject.toml", ROOT / ".ci" / "run"]
    files += sorted(p for p in (ROOT / "hydrajax").rglob("*") if p.suffix in (".py", ".yaml"))
    files += sorted((ROOT / "tests").rglob("*.py"))
    results = ROOT / "experiments" / "results"
    files += sorted(
        p
        for p in (ROOT / "experiments").rglob("*")
        if p.suffix in (".py", ".md", ".yaml") and results not in p.parents
    )
    files += sorted(p for p in (ROOT / "tuning").glob("*") if p.suffix in (".py", ".yaml"))
    return [p for p in files if p.is_file() and p.resolve() != THIS]


def _lines(path: Path):
    text = path.read_text(encoding="utf-8", errors="replace")
    yield from enumerate(text.splitlines(), start=1)


def _model_sections() -> set[int]:
    text = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    return {int(m.group(1)) for m in re.finditer(r"^## (\d+)\.", text, flags=re.MULTILINE)}


def test_no_history_or_external_document_words():
    hits = []
    for path in _scanned_files():
        for number, line in _lines(path):
            for pattern in FORBIDDEN:
                m = pattern.search(line)
                if m:
                    where = path.relative_to(ROOT)
                    hits.append(f"{where}:{number}: {m.group(0)!r} in {line.strip()[:120]}")
                    break
    assert not hits, "history / external-document words:\n" + "\n".join(hits)


def test_model_md_citations_name_existing_sections():
    sections = _model_sections()
    assert sections, "docs/model.md has no '## k.' headings"
    bad = []
    for path in _scanned_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        for m in CITATION.finditer(text):
            numbers = []
            # A range "§2-6" cites every section from 2 to 6.
            for part in re.finditer(r"§(\d+)(?:-(\d+))?", m.group(1)):
                lo = int(part.group(1))
                hi = int(part.group(2)) if part.group(2) else lo
                numbers += list(range(lo, hi + 1)) if hi >= lo else [lo, hi]
            missing = sorted({n for n in numbers if n not in sections})
            if missing:
                line = text.count("\n", 0, m.start()) + 1
                cited = " ".join(m.group(0).split())
                bad.append(f"{path.relative_to(ROOT)}:{line}: {cited!r} names {missing}")
    assert not bad, "model.md citations of sections that do not exist:\n" + "\n".join(bad)
