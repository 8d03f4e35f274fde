"""The package's import graph: floors without cycles or upward arrows (STYLE 6).

Read from the source with ``ast`` (function-level imports included), so a lazy import
cannot hide an upward arrow.  Nothing is imported or run.
"""

from __future__ import annotations

import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1] / "hydrajax"

# Floors, bottom first.  A module may import from its own floor or below, never above.
FLOORS: tuple[tuple[str, ...], ...] = (
    (
        "hydrajax",
        "hydrajax._pytree",
        "hydrajax.files",
        "hydrajax.interrupt",  # stop requests of long jobs, on the standard library alone
        "hydrajax.plotting",
        "hydrajax.schema",
        "hydrajax.logs",
        "hydrajax.sharding",  # batch-axis utilities on jax alone (the open loop uses them too)
        "hydrajax.xla_flags",  # compiler options, on the standard library alone
    ),
    ("hydrajax.physics",),
    ("hydrajax.integrate", "hydrajax.adjoint", "hydrajax.faults", "hydrajax.simulate"),
    ("hydrajax.control",),
    (
        "hydrajax.references",
        "hydrajax.metrics",
        "hydrajax.health",
        "hydrajax.excitation",
        "hydrajax.closed_loop",
        "hydrajax.scenarios",
        "hydrajax.specs",
        "hydrajax.rig",
    ),
    ("hydrajax.gains_io",),
    ("hydrajax.tune",),
    ("hydrajax.studies", "hydrajax.api", "hydrajax.analysis", "hydrajax.export"),
    ("hydrajax.cli", "hydrajax.__main__"),
)


def _module_name(path: pathlib.Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: pathlib.Path) -> set[str]:
    """Every hydrajax module ``path`` imports (absolute names), at any nesting level."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    modules = {_module_name(p) for p in ROOT.rglob("*.py")}
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            # ``from hydrajax import gains_io`` imports the module hydrajax.gains_io; the
            # package itself counts only where a name is taken from its __init__.
            subs = {f"{base}.{a.name}" for a in node.names}
            found.update(subs & modules)
            if subs - modules:
                found.add(base)
    return {m for m in found if m in modules and m != name}


GRAPH = {_module_name(p): _imports(p) for p in sorted(ROOT.rglob("*.py"))}


def _floor(module: str) -> int:
    best, floor = -1, None
    for i, prefixes in enumerate(FLOORS):
        for prefix in prefixes:
            matches = module == prefix or module.startswith(prefix + ".")
            if matches and len(prefix) > best:
                best, floor = len(prefix), i
    assert floor is not None, f"{module} is on no floor: add it to FLOORS"
    return floor


def test_every_module_is_on_a_floor():
    for module in GRAPH:
        _floor(module)


def test_no_import_points_upward():
    # The package root is imported by everyone for __version__ only: it sits at the bottom
    # and must import nothing at import time (checked by test_root_imports_nothing_eagerly).
    upward = [
        f"{m} (floor {_floor(m)}) imports {d} (floor {_floor(d)})"
        for m, deps in GRAPH.items()
        for d in deps
        if m != "hydrajax" and _floor(d) > _floor(m)
    ]
    assert not upward, "\n".join(upward)


def test_only_the_cli_imports_the_cli():
    outside = [
        f"{m} imports {d}"
        for m, deps in GRAPH.items()
        for d in deps
        if d.startswith("hydrajax.cli") and not m.startswith(("hydrajax.cli", "hydrajax.__main__"))
    ]
    assert not outside, "\n".join(outside)


@pytest.mark.parametrize(
    "layer", ["hydrajax.control", "hydrajax.tune", "hydrajax.cli", "hydrajax.studies"]
)
def test_physics_imports_nothing_above_it(layer):
    bad = [
        f"{m} imports {d}"
        for m, deps in GRAPH.items()
        if m.startswith("hydrajax.physics")
        for d in deps
        if d.startswith(layer)
    ]
    assert not bad, "\n".join(bad)


def test_faults_depends_on_physics_only():
    # Plus the integrator it hooks into and the pytree helper (floors 0-2).
    assert all(_floor(d) <= _floor("hydrajax.faults") for d in GRAPH["hydrajax.faults"])
    assert not any(d.startswith("hydrajax.control") for d in GRAPH["hydrajax.faults"])


def test_no_import_cycle():
    # Depth-first search over the module graph; a back edge is a cycle.
    state: dict[str, int] = {}
    cycles: list[list[str]] = []

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for d in sorted(GRAPH.get(m, ())):
            # A package imports its own submodules' names legitimately (re-export); a
            # submodule importing its package's __init__ is the edge that would close it.
            if state.get(d) == 1:
                cycles.append([*path, m, d])
            elif d not in state:
                visit(d, [*path, m])
        state[m] = 2

    for m in GRAPH:
        if m not in state:
            visit(m, [])
    assert not cycles, "\n".join(" -> ".join(c) for c in cycles)


def test_private_names_are_not_used_across_modules():
    # bench and the CLI use public functions only: no ``mod._name`` access to
    # another hydrajax module's private function.
    # NamedTuple's own API (_fields, _replace, ...) is public: its underscore only keeps it
    # clear of field names (the Python documentation of collections.namedtuple).
    namedtuple_api = {"_fields", "_replace", "_asdict", "_make", "_field_defaults"}
    offenders = []
    for path in ROOT.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        aliases = {
            a.asname or a.name
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("hydrajax")
            for a in node.names
        }
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Attribute)
                and node.attr.startswith("_")
                and not node.attr.startswith("__")
                and node.attr not in namedtuple_api
                and isinstance(node.value, ast.Name)
                and node.value.id in aliases
            ):
                offenders.append(
                    f"{path.relative_to(ROOT)}:{node.lineno} {node.value.id}.{node.attr}"
                )
    assert not offenders, "\n".join(offenders)


def _lazy_exports() -> dict[str, str]:
    """The package root's ``_EXPORTS`` (public name -> defining module), read with ast."""
    tree = ast.parse((ROOT / "__init__.py").read_text(encoding="utf-8"))
    for node in tree.body:
        target = node.target if isinstance(node, ast.AnnAssign) else None
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target = node.targets[0]
        if isinstance(target, ast.Name) and target.id == "_EXPORTS":
            return ast.literal_eval(node.value)
    raise AssertionError("hydrajax/__init__.py defines no _EXPORTS")


def _top_level_names(module: str) -> set[str]:
    """Names a module defines or imports at its top level."""
    path = ROOT.parent / (module.replace(".", "/") + ".py")
    if not path.exists():
        path = ROOT.parent / module.replace(".", "/") / "__init__.py"
    names: set[str] = set()
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.FunctionDef | ast.ClassDef):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.ImportFrom):
            names.update(a.asname or a.name for a in node.names)
    return names


def test_root_imports_nothing_eagerly():
    # ``import hydrajax`` (done by gains_io and tune.report for __version__) must stay
    # free: the public names are imported by the root's __getattr__ on first use only.
    tree = ast.parse((ROOT / "__init__.py").read_text(encoding="utf-8"))
    eager = [
        a.name if isinstance(node, ast.Import) else (node.module or "")
        for node in tree.body
        if isinstance(node, ast.Import | ast.ImportFrom)
        for a in node.names
    ]
    assert set(eager) <= {"__future__", "importlib", "typing"}, eager
    assert GRAPH["hydrajax"] == set()


def test_root_lazy_exports_are_library_names_below_the_cli():
    # The lazy face is a floor of its own, at the top of the library (with hydrajax.api):
    # each name must exist where it points, and never in the CLI.
    top = _floor("hydrajax.api")
    for name, module in _lazy_exports().items():
        assert module in GRAPH, f"{name}: no module {module}"
        assert _floor(module) <= top and not module.startswith("hydrajax.cli"), (name, module)
        assert name in _top_level_names(module), f"{module} defines no {name}"
