"""Generated sources of the reference pages: API (from ``__all__``), C++ headers, notebooks.

Each writer rewrites a file only when its text changes, so an incremental build re-reads only
what moved.
"""

from __future__ import annotations

import importlib
import json
import re
import inspect
import shutil
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from sphinx.util import logging

log = logging.getLogger(__name__)


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


def _home(obj: object, here: str, documented: Sequence[str]) -> str:
    """The documented module whose page carries ``obj``: the longest documented prefix of the
    module that defines it (``taskwrench._core`` -> ``taskwrench``), else the importing module.
    Constants (no ``__module__``) live where they are exported."""
    defined = getattr(obj, "__module__", None)
    if not isinstance(defined, str) or not (inspect.isclass(obj) or callable(obj)):
        return here
    homes = [m for m in documented if defined == m or defined.startswith(m + ".")]
    return max(homes, key=len) if homes else here


def public_names(module_name: str) -> list[str]:
    """``module.__all__``; a module without one is an error (the reference lists exactly it)."""
    module = importlib.import_module(module_name)
    names = getattr(module, "__all__", None)
    if names is None:
        raise RuntimeError(f"{module_name} has no __all__: the API reference lists exactly it")
    return list(names)


def _api_text(obj: object) -> str:
    """The signature and docstring of a public object and, for a class, of its public members:
    where the native types it takes and returns are named."""
    parts = [inspect.getdoc(obj) or ""]
    try:
        parts.append(str(inspect.signature(obj)))
    except (TypeError, ValueError):
        pass
    if inspect.isclass(obj):
        for key, member in vars(obj).items():
            if not key.startswith("_"):
                parts.append(_api_text(getattr(member, "fget", member)))
    return "\n".join(parts)


def native_types(modules: Sequence[str]) -> dict[str, list[str]]:
    """Native classes (``taskwrench._core``) that the public API takes or returns but no
    ``__all__`` lists (``load_hand`` returns a ``HandModel``): per module, the ones its names
    are the first to mention, found in the signatures and docstrings of its ``__all__`` and then
    of those classes' own members (``PlanningObject.mesh`` is a ``TriangleMesh``). A native class
    whose name a public name already has is left out: the text means that one."""
    from taskwrench import _core

    exported = {
        getattr(importlib.import_module(m), a).__name__
        for m in modules
        for a in public_names(m)
        if hasattr(getattr(importlib.import_module(m), a), "__name__")
    }
    native = {
        n: c
        for n, c in vars(_core).items()
        if inspect.isclass(c) and not n.startswith("_") and n not in exported
    }
    found: dict[str, list[str]] = {}
    seen: set[str] = set()
    for m in modules:
        module = importlib.import_module(m)
        queue = [_api_text(getattr(module, a)) for a in public_names(m)]
        mine: list[str] = []
        while queue:
            text = queue.pop()
            for name, cls in native.items():
                if name not in seen and re.search(rf"\b{name}\b", text):
                    seen.add(name)
                    mine.append(name)
                    queue.append(_api_text(cls))
        if mine:
            found[m] = sorted(mine)
    return found


def write_api_pages(api_dir: Path, modules: Sequence[str]) -> list[str]:
    """One page per importable module of ``modules``: its docstring, then an autosummary table of
    the names it defines (each with a generated page) and one of the names it re-exports from
    another documented module (linking to their pages there). Returns the modules written."""
    present = []
    for name in modules:
        try:
            importlib.import_module(name)
        except ImportError as error:
            log.info(f"[taskwrench] API reference: {name} not importable ({error}); left out")
            stale = api_dir / f"{name}.rst"
            if stale.exists():
                stale.unlink()
            continue
        present.append(name)
    wanted: set[str] = set()
    natives = native_types(present)
    for name in present:
        module = importlib.import_module(name)
        own, reexported = [], []
        for attr in public_names(name):
            home = _home(getattr(module, attr), name, present)
            if home == name:
                own.append(attr)
            else:
                reexported.append(f"{home}.{attr}")
        lines = [
            name,
            "=" * len(name),
            "",
            f".. automodule:: {name}",
            "   :no-members:",
            "",
            f".. currentmodule:: {name}",
            "",
        ]
        if own:
            lines += [".. autosummary::", "   :toctree: generated", ""]
            lines += [f"   {a}" for a in own]
            lines.append("")
        if reexported:
            lines += [
                ".. rubric:: Also exported here",
                "",
                ".. autosummary::",
                "",
            ]
            # relative to the current module where possible (autosummary refuses its own prefix)
            lines += [f"   ~{a.removeprefix(name + '.')}" for a in reexported]
            lines.append("")
        if natives.get(name):
            lines += [
                ".. rubric:: Native types it takes or returns",
                "",
                ".. currentmodule:: taskwrench._core",
                "",
                ".. autosummary::",
                "   :toctree: generated",
                "",
            ]
            lines += [f"   {a}" for a in natives[name]]
            lines.append("")
        _write(api_dir / f"{name}.rst", "\n".join(lines))
        wanted.update(f"{name}.{a}.rst" for a in own)
        wanted.update(f"taskwrench._core.{a}.rst" for a in natives.get(name, []))
    # autosummary never deletes a page: one for a name no longer public would still be read.
    for stale in (api_dir / "generated").glob("*.rst"):
        if stale.name not in wanted:
            stale.unlink()
    return present


def _cpp_params(member) -> str:
    types = ("".join(p.find("type").itertext()).strip() for p in member.findall("param"))
    return ", ".join(" ".join(t.split()) for t in types)


def _doc_comment(name: str, obj: object) -> list[str] | None:
    """The ``#:`` comment (or string after the assignment) of a package constant, looked up in
    every loaded taskwrench module that holds the same object under the same name: constants are
    documented where they are assigned, not where they are re-exported."""
    from sphinx.pycode import ModuleAnalyzer
    from sphinx.errors import PycodeError

    attr = name.rsplit(".", 1)[-1]
    for modname, module in sorted(sys.modules.items()):
        if not modname.startswith("taskwrench") or getattr(module, attr, None) is not obj:
            continue
        try:
            docs = ModuleAnalyzer.for_module(modname).find_attr_docs()
        except PycodeError:
            continue
        if ("", attr) in docs:
            return [line for line in docs[("", attr)]]
    return None


def _value_line(obj: object) -> str:
    """The value, or for a long mapping its keys, as one line of reST."""
    text = repr(obj)
    if len(text) <= 200:
        return f"Value: ``{text}``"
    if isinstance(obj, dict):
        return "Keys: " + ", ".join(f"``{k!r}``" for k in obj)
    return f"A ``{type(obj).__name__}`` of {len(obj)} items." if hasattr(obj, "__len__") else ""


_REPORTED: set[str] = set()


def document_constant(app, what, name, obj, options, lines):
    """``autodoc-process-docstring`` for module constants: their own doc comment instead of their
    type's docstring, then their value (or keys); a constant with neither is reported, since a
    public name without documentation fails the build."""
    if what != "data":
        return
    doc = app.config.taskwrench_constant_docs.get(name) or _doc_comment(name, obj)
    if doc is None and name not in _REPORTED:
        _REPORTED.add(name)
        log.warning(
            f"{name}: a public constant without documentation (a #: comment above its assignment)",
            type="taskwrench",
            subtype="undocumented",
        )
    doc = doc or []
    lines[:] = [doc] if isinstance(doc, str) else list(doc)
    value = _value_line(obj)
    if value:
        lines += ["", value]


def _leading_comment(header: Path) -> list[str]:
    """The ``//`` comment block a header opens with (what the header is for; Doxygen skips it),
    without the tracker references that mean nothing to a reader of the site."""
    lines = []
    for line in header.read_text().splitlines():
        if line.startswith("#include") and not lines:
            continue
        if not line.startswith("//"):
            break
        lines.append(line[3:] if line.startswith("// ") else line[2:])
    text = "\n".join(lines)
    text = re.sub(r"\s*\(issue \d+[^)]*\)", "", text)
    text = re.sub(r",\s*issue \d+(?:,?\s*section \d+)?", "", text)
    return text.splitlines()


def write_cpp_page(out: Path, include_dir: Path, xml_dir: Path) -> None:
    """A MyST fragment with one section per public header, in name order: the classes it
    declares (``innerclass``) and the namespace members whose declaration is in it, each rendered
    once by breathe (a ``doxygenfile`` per header would repeat the whole namespace)."""
    import xml.etree.ElementTree as ET

    namespace_members: dict[str, list] = {}
    overloads: dict[str, int] = {}
    for ns_xml in sorted(xml_dir.glob("namespacetaskwrench*.xml")):
        ns = ET.parse(ns_xml).getroot().find("compounddef")
        ns_name = ns.findtext("compoundname")
        for member in ns.iter("memberdef"):
            where = Path(member.find("location").get("file", "")).name
            namespace_members.setdefault(where, []).append((ns_name, member))
            key = f"{ns_name}::{member.findtext('name')}"
            overloads[key] = overloads.get(key, 0) + 1
    directive = {
        "function": "doxygenfunction",
        "enum": "doxygenenum",
        "typedef": "doxygentypedef",
        "variable": "doxygenvariable",
        "define": "doxygendefine",
    }
    parts = []
    for header in sorted(include_dir.glob("*.hpp")):
        parts += [f"## `taskwrench/{header.name}`", ""]
        intro = _leading_comment(header)
        if intro:
            parts += ["```text", *intro, "```", ""]
        file_xml = xml_dir / (header.name.replace("_", "__").replace(".hpp", "_8hpp.xml"))
        entries = []
        if file_xml.is_file():
            compound = ET.parse(file_xml).getroot().find("compounddef")
            for inner in compound.findall("innerclass"):
                kind = "doxygenstruct" if inner.get("refid", "").startswith("struct") else (
                    "doxygenclass"
                )
                entries.append((kind, inner.text, [":members:", ":undoc-members:"]))
            for define in compound.iter("memberdef"):
                if define.get("kind") == "define":
                    entries.append(("doxygendefine", define.findtext("name"), []))
        for ns_name, member in namespace_members.get(header.name, []):
            kind = member.get("kind")
            if kind not in directive or kind == "define":
                continue
            name = f"{ns_name}::{member.findtext('name')}"
            if kind == "function" and overloads[name] > 1:
                name += f"({_cpp_params(member)})"
            entries.append((directive[kind], name, []))
        if not entries:
            parts += ["Declarations only used by the other headers.", ""]
        for kind, name, options in entries:
            parts += ["```{" + kind + "} " + name, ":project: taskwrench", *options, "```", ""]
    _write(out, "\n".join(parts))


def run_doxygen(root: Path, xml_dir: Path) -> None:
    """Doxygen XML of ``cpp/include/taskwrench`` into ``xml_dir`` (read by breathe). Doxygen
    comes from the Debian list (``make setup``)."""
    doxygen = shutil.which("doxygen")
    if doxygen is None:
        raise RuntimeError("doxygen is not installed: run `make setup` (debian-packages-docs.txt)")
    xml_dir.parent.mkdir(parents=True, exist_ok=True)
    config = "\n".join(
        [
            "PROJECT_NAME = taskwrench",
            f"INPUT = {root / 'cpp' / 'include' / 'taskwrench'}",
            "FILE_PATTERNS = *.hpp",
            f"STRIP_FROM_PATH = {root / 'cpp' / 'include'}",
            f"STRIP_FROM_INC_PATH = {root / 'cpp' / 'include'}",
            f"OUTPUT_DIRECTORY = {xml_dir.parent}",
            "XML_OUTPUT = xml",
            "GENERATE_XML = YES",
            "GENERATE_HTML = NO",
            "GENERATE_LATEX = NO",
            "EXTRACT_ALL = YES",
            "EXTRACT_PRIVATE = NO",
            "JAVADOC_AUTOBRIEF = YES",
            "QUIET = YES",
            "WARNINGS = NO",
            # Doxygen's own remarks (HTML-like text in comments) go to a file, not the build log.
            f"WARN_LOGFILE = {xml_dir.parent / 'doxygen-warnings.log'}",
            "WARN_IF_UNDOCUMENTED = NO",
            "ENABLE_PREPROCESSING = YES",
            "MACRO_EXPANSION = YES",
            "",
        ]
    )
    subprocess.run([doxygen, "-"], input=config, text=True, check=True, cwd=root)


def copy_mathjax(dst: Path) -> None:
    """MathJax 3's single-file TeX-to-SVG build into the site's static files."""
    import importlib.util

    spec = importlib.util.find_spec("mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("MathJax is not installed: run `make setup` (the docs extra)")
    src = Path(next(iter(spec.submodule_search_locations))) / "static" / "mathjax" / "es5"
    dst.mkdir(parents=True, exist_ok=True)
    target = dst / "tex-svg.js"
    if not target.exists() or target.read_bytes() != (src / "tex-svg.js").read_bytes():
        shutil.copyfile(src / "tex-svg.js", target)


def copy_notebooks(src: Path, dst: Path) -> None:
    """The notebooks of ``notebooks/`` (stored without outputs) as pages; myst-nb runs them."""
    dst.mkdir(parents=True, exist_ok=True)
    wanted = {p.name for p in src.glob("*.ipynb")}
    for old in dst.glob("*.ipynb"):
        if old.name not in wanted:
            old.unlink()
    for nb in sorted(src.glob("*.ipynb")):
        # Saved without outputs, a notebook has no language_info until a kernel runs it; the
        # copy gets Python's so that a build without execution still highlights its code.
        doc = json.loads(nb.read_text())
        doc.setdefault("metadata", {}).setdefault(
            "language_info", {"name": "python", "pygments_lexer": "ipython3"}
        )
        _write(dst / nb.name, json.dumps(doc, indent=1) + "\n")
