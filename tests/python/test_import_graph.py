"""No module of ``python/taskwrench`` imports, directly or through others, a module that imports
it back (issue 19, sec. 3).

The graph is read statically with :mod:`ast` from the source files, so it holds every import the
code can run, not only the ones a test happened to reach. What counts as an edge ``A -> B``:

* every ``import``/``from ... import`` of a taskwrench module in A, **including the ones inside
  functions**: a function-local import is still a dependency of A on B, only a deferred one, and
  deferring it is the usual way a circle is hidden rather than removed (both circles of the issue
  were function-local on one side). Imports under ``if TYPE_CHECKING:`` do not count: they never
  run and exist for annotations only.
* ``from P import name`` is an edge to the submodule ``P.name`` when that is a module, else to
  the package ``P`` (its ``__init__``).
* importing ``a.b.c`` also runs the ``__init__`` of the packages ``a`` and ``a.b``: those count
  as edges too, except for the packages that contain A itself (they are initialised before A
  runs, so a package re-exporting its submodules is not a circle). A submodule that takes a name
  from its own package (``from taskwrench.twc import X`` in ``twc/files.py``) is an explicit
  edge to that ``__init__`` and does count.

Run this file as a script to print every cycle, with and without the function-local imports.
"""

from __future__ import annotations

import ast
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path

PACKAGE = "taskwrench"
SOURCE = Path(__file__).resolve().parents[2] / "python" / PACKAGE


@dataclass(frozen=True)
class Edge:
    """One import of ``target`` by ``source`` at ``line``; ``local`` when inside a function."""

    source: str
    target: str
    line: int
    local: bool


def module_files(root: Path, package: str) -> dict[str, Path]:
    """Dotted module name -> source file for every module of the package at ``root``: the ``.py``
    files, and the native modules (known by their ``.pyi`` stub), which import nothing of ours."""
    out = {}
    for path in sorted([*root.rglob("*.py"), *root.rglob("*.pyi")]):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out.setdefault(".".join([package, *parts]), path)
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.Module):
    """(node, inside a function) for every import statement, skipping ``if TYPE_CHECKING:``."""

    def walk(node: ast.AST, local: bool):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child.test):
                for sub in child.orelse:  # the else branch does run
                    yield from walk(ast.Module(body=[sub], type_ignores=[]), local)
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                yield child, local
            inner = local or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            yield from walk(child, inner)

    yield from walk(tree, False)


def import_edges(modules: dict[str, Path], package: str) -> list[Edge]:
    """Every edge of the import graph between the modules (see the module docstring)."""
    edges = []
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        # The packages that contain this module (for a package: itself and its parents).
        own = name.split(".") if is_package else name.split(".")[:-1]
        containing = {".".join(own[:i]) for i in range(1, len(own) + 1)}
        if path.suffix != ".py":
            continue  # a stub: its imports are for annotations only
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node, local in _imports(tree):
            explicit: list[str] = []
            if isinstance(node, ast.Import):
                explicit = [a.name for a in node.names]
            else:
                if node.level:
                    base = own[: len(own) - (node.level - 1)]
                    mod = ".".join(base + ([node.module] if node.module else []))
                else:
                    mod = node.module or ""
                for a in node.names:
                    sub = f"{mod}.{a.name}"
                    explicit.append(sub if sub in modules else mod)
            for target in explicit:
                if target != package and not target.startswith(package + "."):
                    continue
                parts = target.split(".")
                implied = [".".join(parts[:i]) for i in range(1, len(parts))]
                for t in [*implied, target]:
                    if t not in modules or t == name:
                        continue
                    if t in containing and t != target:
                        continue  # an enclosing package, initialised before this module runs
                    edges.append(Edge(name, t, node.lineno, local))
    return edges


def strongly_connected(nodes: list[str], edges: list[Edge]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), sorted."""
    succ: dict[str, set[str]] = {n: set() for n in nodes}
    for e in edges:
        succ[e.source].add(e.target)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(succ[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(nodes) + 100))
    try:
        for n in sorted(nodes):
            if n not in index:
                visit(n)
    finally:
        sys.setrecursionlimit(limit)
    return sorted(out)


def shortest_cycle(component: list[str], edges: list[Edge]) -> list[Edge]:
    """A shortest cycle through the component's first module, as the imports that close it."""
    inside = set(component)
    by_source: dict[str, list[Edge]] = {}
    for e in sorted(edges, key=lambda e: (e.source, e.target, e.line)):
        if e.source in inside and e.target in inside:
            by_source.setdefault(e.source, []).append(e)
    start = component[0]
    came: dict[str, Edge] = {}
    queue = deque([start])
    while queue:
        v = queue.popleft()
        for e in by_source.get(v, []):
            if e.target == start:
                path = [e]
                while path[0].source != start:
                    path.insert(0, came[path[0].source])
                return path
            if e.target not in came:
                came[e.target] = e
                queue.append(e.target)
    raise AssertionError(f"{component} is not a cycle")  # pragma: no cover


def describe(component: list[str], edges: list[Edge], root: Path, modules: dict[str, Path]) -> str:
    """The circle as ``a -> b -> a`` with the file:line of each import, and the component's other
    modules when the shortest cycle does not pass through all of them."""
    cycle = shortest_cycle(component, edges)
    names = " -> ".join([cycle[0].source, *(e.target for e in cycle)])
    where = "; ".join(
        f"{modules[e.source].relative_to(root.parent)}:{e.line}"
        + (" (in a function)" if e.local else "")
        for e in cycle
    )
    rest = sorted(set(component) - {e.source for e in cycle})
    return f"{names}  [{where}]" + (f" (the circle also holds {', '.join(rest)})" if rest else "")


def cycles(root: Path, package: str, *, local: bool = True) -> list[str]:
    """Every import circle of the package at ``root``, described (empty when there is none)."""
    modules = module_files(root, package)
    edges = [e for e in import_edges(modules, package) if local or not e.local]
    return [describe(c, edges, root, modules) for c in strongly_connected(list(modules), edges)]


def test_no_module_of_the_package_imports_itself_back():
    assert SOURCE.is_dir(), SOURCE
    found = cycles(SOURCE, PACKAGE)
    assert not found, "import circles (function-local imports included):\n" + "\n".join(found)


def _write(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        path = root / "pkg" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root / "pkg"


def test_the_checker_finds_circles_through_functions_and_packages(tmp_path):
    # A package re-exporting its submodules is not a circle; one through a function-local import,
    # through a relative import and through a package __init__ are.
    pkg = _write(
        tmp_path,
        {
            "__init__.py": "from pkg.a import f\nfrom pkg.sub import g\n",
            "a.py": "from pkg import b\n\ndef f():\n    return b\n",
            "b.py": "def h():\n    from pkg.a import f\n    return f\n",
            "sub/__init__.py": "from .x import g\n",
            "sub/x.py": "def g():\n    from pkg.c import k\n    return k\n",
            "c.py": "from pkg.sub.y import z\nk = 1\n",
            "sub/y.py": "z = 2\n",
            "leaf.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import pkg.d\n",
            "d.py": "import pkg.leaf\n",
        },
    )
    found = cycles(pkg, "pkg")
    assert found == [
        "pkg.a -> pkg.b -> pkg.a  [pkg/a.py:1; pkg/b.py:2 (in a function)]",
        "pkg.c -> pkg.sub -> pkg.sub.x -> pkg.c  "
        "[pkg/c.py:1; pkg/sub/__init__.py:1; pkg/sub/x.py:2 (in a function)]",
    ]
    # Module-level imports only: both circles close through a function.
    assert cycles(pkg, "pkg", local=False) == []


def test_the_checker_reads_the_real_package():
    # Guards the test above against reading nothing: known edges of the package are present.
    modules = module_files(SOURCE, PACKAGE)
    edges = {(e.source, e.target) for e in import_edges(modules, PACKAGE)}
    assert ("taskwrench.twc", "taskwrench.twc.cluster") in edges
    assert ("taskwrench.cli.reproduce", "taskwrench.experiments") in edges
    assert len(modules) > 50 and len(edges) > 100


if __name__ == "__main__":
    for title, local in (("module-level imports only", False), ("with function-local", True)):
        found = cycles(SOURCE, PACKAGE, local=local)
        print(f"{title}: {len(found)} circle(s)")
        for c in found:
            print("  " + c)
