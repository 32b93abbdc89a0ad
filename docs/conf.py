"""Sphinx configuration of the hfwr documentation site (``make docs``; docs/about.md says why).

The build is nitpicky and treats every warning as an error (``-W --keep-going -n``): a broken
reference, an undocumented public name (``tools/check_docstrings.py``) or a page left out of
the table of contents fails it. Generated at build time, never typed: the configuration
reference (:func:`hfwr.config.reference.markdown`), the CLI reference (a walk over the typer
app) and the Python API pages (one per public module, from ``__all__``).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import hfwr  # noqa: E402

project = "hfwr"
author = "the hfwr developers"
copyright = "2026, the hfwr developers"
release = hfwr.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3 from the package, not a CDN: the site works offline
    "numpydoc",
    "myst_nb",
    "hfwr_docs",
]

root_doc = "index"
exclude_patterns = ["_build", "_ext", "conf.py", "Thumbs.db", ".DS_Store", "examples/README.md"]
templates_path = ["_templates"]
nitpicky = True
# No network at build time (no intersphinx): references into Python, numpy, xarray, scipy, ...
# are not checked. Every reference into hfwr is (hfwr_docs resolves re-exported names).
nitpick_ignore_regex = [
    (r"py:.*", r"(builtins|typing|typing_extensions|collections|pathlib|os|io|types|abc|enum)"
     r"(\..*)?"),
    (r"py:.*", r"(dataclasses|concurrent|multiprocessing|threading|contextlib|datetime)(\..*)?"),
    (r"py:.*", r"(numpy|np|numpy\.typing|npt|xarray|xr|scipy|pandas|pydantic|pydantic_core)"
     r"(\..*)?"),
    (r"py:.*", r"(matplotlib|mpl|plt|typer|click|rich|dask|distributed|numba|bokeh|h5py)(\..*)?"),
    (r"py:.*", r"(SALib|pymoo|neuralfoil|filelock|platformdirs|annotated_types|tomllib)(\..*)?"),
    (r"py:.*", r"(Path|PathLike|Any|Callable|Iterable|Iterator|Sequence|Mapping|Literal|Self)"),
    (r"py:.*", r"(int|float|str|bool|bytes|dict|list|tuple|set|frozenset|object|type|None)"),
    (r"py:.*", r"(complex|slice|range|callable|Exception|ValueError|TypeError|KeyError)"),
    (r"py:.*", r"(OSError|RuntimeError|KeyboardInterrupt|NotImplementedError|Ellipsis)"),
    (r"py:.*", r"(array_like|array-like|ArrayLike|NDArray|ndarray|Dataset|DataArray|Figure)"),
    (r"py:.*", r"(Axes|Client|Future|Executor|optional|default|scalar|sequence|mapping)"),
    (r"py:.*", r"(FieldInfo|BaseModel|ValidationError|TextIO|IO|Generator|Console|Table)"),
    # private names (and type variables) of hfwr that no public name resolves to
    (r"py:.*", r"hfwr(\.\w+)*\._\w+(\.\w+)*"),
]

# autodoc / numpydoc
autodoc_typehints = "signature"
autodoc_member_order = "bysource"
autodoc_preserve_defaults = True
autodoc_default_options = {"show-inheritance": False}
autosummary_generate = False  # hfwr_docs writes the API pages itself (one per public module)
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_attributes_as_param_list = False  # attributes are targets (:attr:`folder`)
numpydoc_validation_checks: set[str] = set()

# MyST (Markdown pages as they are) and myst-nb (the jupytext notebooks of examples/)
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
# The notebooks run in the test suite (tests/test_examples.py); the site runs them too, at the
# reduced size the test uses, so every page shows its figures and tables.
nb_execution_mode = os.environ.get("HFWR_DOCS_EXECUTE", "force")
nb_execution_timeout = 300
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True
os.environ.setdefault("HFWR_EXAMPLE_SMALL", "1")
# The notebook kernels' own profile (in the build folder): ipykernel would log, once per
# kernel, that its local TCP sockets are unencrypted, which reads like a warning of the build.
_profile = HERE / "_build" / "ipython" / "profile_default"
_profile.mkdir(parents=True, exist_ok=True)
(_profile / "ipython_kernel_config.py").write_text('c.IPKernelApp.log_level = "ERROR"\n')
os.environ["IPYTHONDIR"] = str(_profile.parent)

# The theme
html_theme = "pydata_sphinx_theme"
html_title = f"hfwr {release}"
html_theme_options = {
    "navigation_depth": 3,
    "show_toc_level": 2,
    "navbar_align": "left",
    "header_links_before_dropdown": 4,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path: list[str] = []
html_show_sourcelink = False
suppress_warnings: list[str] = []
