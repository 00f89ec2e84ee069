"""The package's structure, read from the source (the AST of every module of rotlib).

The layout is described in rotlib/_kernels/__init__.py and book/api.md: public
modules validate and dispatch; private modules below them (``_batch``, ``_kernels``,
``_validate``, ``_numerics``) hold the arithmetic. Imports point down only.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "rotlib"
MODULES = {
    ".".join(("rotlib",) + p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__"): p
    for p in sorted(ROOT.rglob("*.py"))
}
PUBLIC = {m for m in MODULES if not any(part.startswith("_") for part in m.split(".")[1:])}
# The layers, top to bottom; a module may import only modules of a lower layer
# (or of its own, inside the _kernels package).
LAYER = {"public": 4, "rotlib._validate": 3, "rotlib._batch": 3, "kernels": 2, "rotlib._numerics": 1}


def _layer(mod: str) -> int:
    if mod in PUBLIC or mod == "rotlib":
        return LAYER["public"]
    if mod.startswith("rotlib._kernels"):
        return LAYER["kernels"]
    return LAYER[mod]


def _imports(mod: str) -> list[tuple[str, str | None, int]]:
    """(imported module, imported name or None, line) for every rotlib import in ``mod``."""
    path = MODULES[mod]
    tree = ast.parse(path.read_text(), str(path))
    package = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, None, node.lineno) for a in node.names if a.name.split(".")[0] == "rotlib"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "rotlib":
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                if sub in MODULES:  # "from . import so3" imports a module
                    out.append((sub, None, node.lineno))
                else:
                    out.append((target, a.name, node.lineno))
    return out


def test_the_modules_are_found():
    assert {"rotlib.so3", "rotlib.quaternion", "rotlib._kernels.quaternion", "rotlib._batch"} <= set(MODULES)


@pytest.mark.parametrize("mod", sorted(PUBLIC))
def test_no_public_module_imports_a_private_name_of_another_public_module(mod):
    for target, name, line in _imports(mod):
        if target in PUBLIC and target != mod and name is not None:
            assert not name.startswith("_"), f"{mod}:{line} imports the private name {name} of {target}"


@pytest.mark.parametrize("mod", sorted(MODULES))
def test_imports_point_down(mod):
    for target, _, line in _imports(mod):
        if target == "rotlib" or target == mod:
            continue
        lo, hi = _layer(target), _layer(mod)
        same_kernel_pkg = target.startswith("rotlib._kernels") and mod.startswith("rotlib._kernels")
        assert lo < hi or same_kernel_pkg or (lo == hi == LAYER["public"]), (
            f"{mod}:{line} imports {target}: imports must point down "
            "(public -> _batch/_validate -> _kernels -> _numerics)"
        )


def test_no_import_cycle():
    graph = {m: {t for t, _, _ in _imports(m) if t in MODULES and t != m} for m in MODULES}
    # the package __init__ imports its submodules; submodules never import it back
    for m, deps in graph.items():
        assert "rotlib" not in deps or m == "rotlib", f"{m} imports the package rotlib itself"
    state: dict[str, int] = {}

    def visit(m: str, path: list[str]) -> None:
        state[m] = 1
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                raise AssertionError("import cycle: " + " -> ".join(path + [m, d]))
            if d not in state:
                visit(d, path + [m])
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [])


def test_the_cycle_detector_finds_a_cycle(monkeypatch):
    """The check above can fail: a planted cycle between two kernels is reported."""
    real = _imports

    def planted(mod):
        extra = [("rotlib._kernels.euler", None, 1)] if mod == "rotlib._kernels.quaternion" else []
        return real(mod) + extra

    monkeypatch.setitem(globals(), "_imports", planted)
    with pytest.raises(AssertionError, match="import cycle"):
        test_no_import_cycle()


def test_no_lambda_kernels_and_no_foreign_document_cited():
    for mod, path in MODULES.items():
        text = path.read_text()
        assert "CONVENTIONS" not in text, f"{mod} cites a document that is not in the repository"
        assert "noqa: E731" not in text, f"{mod} assigns a lambda"
