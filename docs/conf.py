"""Sphinx configuration of the ancf-rail documentation (``pip install ".[docs]"``).

Build: ``sphinx-build -W -b html docs docs/_build/html`` (warnings are errors).
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.abspath(".."))

project = "ancf-rail"
author = "the ancf-rail developers"
copyright = "2026, the ancf-rail developers"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py",
                    "auto_examples/*.zip", "auto_examples/*.json", "auto_examples/*.md5",
                    "**.codeobj.json"]
root_doc = "index"

autosummary_generate = True
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header", "autosummary.import_cycle"]



def _write_api_pages() -> None:
    """One reference page per package, listing its ``__all__`` (the curated public API)."""
    import importlib
    import inspect

    here = os.path.dirname(os.path.abspath(__file__))
    for pkg in ("ancf", "track", "contact"):
        mod = importlib.import_module(pkg)
        summary = (mod.__doc__ or pkg).strip().splitlines()[0]
        lines = [pkg, "=" * len(pkg), "", summary, "", f".. currentmodule:: {pkg}", ""]
        for name in sorted(getattr(mod, "__all__", [])):
            obj = getattr(mod, name)
            # a name re-exported from another package is documented there
            home = getattr(obj, "__module__", pkg) or pkg
            extra = [] if home.split(".")[0] == pkg else ["   :no-index:"]
            if inspect.isclass(obj):
                kind = "exception" if issubclass(obj, BaseException) else "class"
                lines += [f".. auto{kind}:: {name}", *extra, ""]
            elif callable(obj):
                lines += [f".. autofunction:: {name}", *extra, ""]
            elif inspect.ismodule(obj):
                continue
            else:
                lines += [f".. autodata:: {name}", "   :no-value:", ""]
        text = "\n".join(lines)
        path = os.path.join(here, f"api_{pkg}.rst")
        old = open(path).read() if os.path.exists(path) else None
        if old != text:
            with open(path, "w") as f:
                f.write(text)


_write_api_pages()

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    # the examples are research scripts (argparse, several seconds each): render their
    # source and docstring; run them with `python examples/NAME.py` (each test imports one)
    "plot_gallery": "False",
    "filename_pattern": r"^$",
    "download_all_examples": False,
    "min_reported_time": 10**9,
    "write_computation_times": False,
}

html_theme = "alabaster"
html_static_path: list[str] = []
