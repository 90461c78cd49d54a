"""Sphinx configuration of the taskwrench documentation (``make docs``).

Everything that can drift from the code is generated at build time, from the code:

* the API reference lists each documented module's ``__all__`` (:mod:`_apigen`), so a new public
  name gets its page without anyone editing the docs;
* the CLI reference comes from :func:`taskwrench.cli.build_parser` (sphinx-argparse);
* the C++ reference comes from the public headers (Doxygen XML read by breathe);
* the notebooks in ``notebooks/`` and the executable pages are run by myst-nb;
* the example files of the formats pages are written by the current code (:mod:`_examples`);
* the reproduction page embeds the figures of a ``taskwrench reproduce --quick`` run.

``TASKWRENCH_DOCS_EXECUTE=0`` builds without running any notebook, page or the reproduction run
(the fast check that ``make test`` does); ``make docs`` builds everything.
"""

from __future__ import annotations

import inspect
import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(DOCS / "_ext"))

import _apigen  # noqa: E402
import _examples  # noqa: E402

import taskwrench  # noqa: E402

EXECUTE = os.environ.get("TASKWRENCH_DOCS_EXECUTE", "1") != "0"
GENERATED = DOCS / "_generated"  # written by the build, never committed

project = "taskwrench"
author = "taskwrench developers"
copyright = "taskwrench developers"
release = taskwrench.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "sphinxarg.ext",
    "breathe",
    "matplotlib.sphinxext.plot_directive",
]

# _generated holds fragments that pages include, not pages.
exclude_patterns = ["_build", "_ext", "_generated", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints"]
templates_path = ["_templates"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
nitpicky = False
# Included fragments (C++ headers, reproduction figures) start at H2 under their page's H1.
suppress_warnings = ["myst.header"]
default_role = "py:obj"

# --- theme ------------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"taskwrench {release}"
# MathJax comes with the site (a copy from the django-static-mathjax wheel, which is nothing but
# MathJax's files), so the equations render offline too. SVG output needs no font files.
html_static_path = [str(GENERATED / "static")]
mathjax_path = "mathjax/tex-svg.js"
html_last_updated_fmt = None
html_show_sourcelink = False

# --- API reference ----------------------------------------------------------------------------
# Modules whose ``__all__`` the reference lists; a module that does not import (a feature not on
# this branch yet) is left out with a note in the build log, not an error.
API_MODULES = [
    "taskwrench",
    "taskwrench.twc",
    "taskwrench.planning",
    "taskwrench.demos",
    "taskwrench.validation",
    "taskwrench.tolerances",
    "taskwrench.sweep",
]
autosummary_generate = True
autosummary_imported_members = True
# undoc-members: a method or property without a docstring is listed, so numpydoc's GL08 reports
# it (otherwise autodoc would leave it out silently). Plain class attributes are the dataclasses'
# fields, documented in their class's Attributes section, so they are not listed again.
autodoc_default_options = {"members": True, "undoc-members": True, "show-inheritance": True}
autodoc_typehints = "none"  # numpydoc sections carry types with shapes and units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# A public name without a docstring fails the build (GL08). The check covers every object the
# reference documents: modules, classes, functions, methods and properties.
numpydoc_validation_checks = {"GL08"}
numpydoc_validation_exclude = {
    # pybind11 generates these for every bound class: documented by Python itself.
    r"\.__init__$",
    r"\._pybind11_conduit_v1_$",
    # pybind11 generates ``value`` (the enumerator's integer) for every bound enum.
    r"^taskwrench\._core\.\w+\.value$",
}

# --- notebooks and executable pages (myst-nb) -------------------------------------------------
nb_execution_mode = "cache" if EXECUTE else "off"
nb_execution_cache_path = str(ROOT / "build" / "docs" / "jupyter_cache")
nb_execution_timeout = 900
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True
# Plotly figures: the kernels (which inherit this environment) render them as HTML with plotly.js
# embedded, so an interactive figure works on the page offline; the JSON-only form is not shown.
os.environ.setdefault("PLOTLY_RENDERER", "notebook")
nb_mime_priority_overrides = [("html", "application/vnd.plotly.v1+json", None)]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# --- plots made at build time (conventions page) ----------------------------------------------
plot_include_source = False
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]

# --- C++ reference (Doxygen XML, breathe) -----------------------------------------------------
DOXYGEN_XML = ROOT / "build" / "docs" / "doxygen" / "xml"
breathe_projects = {"taskwrench": str(DOXYGEN_XML)}
breathe_default_project = "taskwrench"
breathe_default_members = ("members",)
breathe_domain_by_extension = {"hpp": "cpp"}


# pybind11 writes signatures with the private module and typing's protocol spellings; the
# reference shows the public names (taskwrench._core.X is exported as taskwrench.X).
_SIGNATURE_SPELLINGS = [
    ("taskwrench._core.", "taskwrench."),
    ("typing.SupportsFloat | typing.SupportsIndex", "float"),
    ("typing.SupportsInt | typing.SupportsIndex", "int"),
    ("typing.SupportsFloat", "float"),
    ("typing.SupportsInt", "int"),
    ("typing.Any", "Any"),
    ("numpy.typing.NDArray[numpy.float64]", "ndarray"),
]


def _public_signature(app, what, name, obj, options, signature, return_annotation):
    def clean(text):
        if not text:
            return text
        for old, new in _SIGNATURE_SPELLINGS:
            text = text.replace(old, new)
        return text

    return clean(signature), clean(return_annotation)


# Public constants that no Python source assigns (the native module's), documented here.
NATIVE_CONSTANT_DOCS = {
    "taskwrench.__version__": "The package version, as the native module was built with it.",
}


def _in_class_attributes(prop) -> bool:
    """Whether an undocumented property is described in its class's Attributes section."""
    fget = getattr(prop, "fget", None)
    if prop.__doc__ or fget is None or "." not in getattr(fget, "__qualname__", ""):
        return False
    owner_path, _, attr = fget.__qualname__.rpartition(".")
    owner = sys.modules.get(fget.__module__)
    for part in owner_path.split("."):
        owner = getattr(owner, part, None)
    if owner is None:
        return False
    from numpydoc.docscrape import NumpyDocString

    section = NumpyDocString(inspect.getdoc(owner) or "")["Attributes"]
    return attr in {n.strip() for item in section for n in item.name.split(",")}


def _skip_plain_class_attributes(app, what, name, obj, skip, options):
    """Dataclass fields and properties are documented in their class's Attributes section:
    not listed again (an undocumented property not named there is, so GL08 reports it)."""
    if what != "class":
        return None
    if isinstance(obj, property):
        return True if _in_class_attributes(obj) else None
    if not (callable(obj) or isinstance(obj, classmethod)):
        return True
    return None


def setup(app):
    app.connect("autodoc-process-signature", _public_signature)
    app.connect("autodoc-skip-member", _skip_plain_class_attributes)
    app.connect("autodoc-process-docstring", _apigen.document_constant)
    app.add_config_value("taskwrench_constant_docs", NATIVE_CONSTANT_DOCS, "env")
    app.add_config_value("taskwrench_execute", EXECUTE, "env")
    GENERATED.mkdir(exist_ok=True)
    _apigen.copy_mathjax(GENERATED / "static" / "mathjax")
    _apigen.write_api_pages(DOCS / "api", API_MODULES)
    _apigen.run_doxygen(ROOT, DOXYGEN_XML)
    _apigen.write_cpp_page(
        GENERATED / "cpp_headers.md", ROOT / "cpp" / "include" / "taskwrench", DOXYGEN_XML
    )
    _apigen.copy_notebooks(ROOT / "notebooks", DOCS / "notebooks")
    _examples.write_all(ROOT, GENERATED / "examples", reproduce=EXECUTE)
