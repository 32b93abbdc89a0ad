"""Every public name of hfwr has a docstring: the check ``make docs`` and the test suite run.

    python tools/check_docstrings.py          # exit 1 and the list of what is missing

A *public module* is any module of the ``hfwr`` package no part of whose dotted name starts
with an underscore. Each must have a module docstring and one ``__all__`` (assigned once), and
every name in ``__all__`` a docstring of its own:

- a function or class: its ``__doc__`` (a dataclass's generated ``Name(field, ...)`` or an
  enum's inherited text does not count);
- data (a constant, a registry, a type alias): an attribute docstring where it is assigned,
  i.e. a string literal on the line after the assignment or a ``#:`` comment before it or at
  the end of its line, as Sphinx's autodoc reads them. A name imported from another module is
  looked up where it is assigned.

The same inventory tells the documentation site where each name is documented
(:func:`home_of`): in the module that defines it when that module is public and exports it,
otherwise in the shallowest public module that exports it (a package re-exporting a private
module's names).
"""

from __future__ import annotations

import ast
import importlib
import importlib.util
import inspect
import pkgutil
import sys
import textwrap
from dataclasses import dataclass, field, is_dataclass
from enum import Enum
from functools import cache
from pathlib import Path
from types import ModuleType
from typing import Any

__all__ = [
    "Inventory",
    "data_docstrings",
    "data_origin",
    "inventory",
    "is_public",
    "main",
    "module_imports",
    "own_docstring",
    "public_modules",
]


def is_public(modname: str) -> bool:
    """No part of the dotted name starts with an underscore."""
    return not any(part.startswith("_") for part in modname.split("."))


def public_modules(package: str = "hfwr") -> list[str]:
    """The public modules of ``package`` (itself first), sorted."""
    pkg = importlib.import_module(package)
    names = [package]
    for info in pkgutil.walk_packages(pkg.__path__, f"{package}."):
        if is_public(info.name):
            names.append(info.name)
    return sorted(names)


@cache
def _tree(modname: str) -> ast.Module | None:
    spec = importlib.util.find_spec(modname)
    if spec is None or spec.origin is None or not spec.origin.endswith(".py"):
        return None
    return ast.parse(Path(spec.origin).read_text("utf-8"))


@cache
def _source_lines(modname: str) -> list[str]:
    spec = importlib.util.find_spec(modname)
    assert spec is not None and spec.origin is not None
    return Path(spec.origin).read_text("utf-8").splitlines()


def _targets(node: ast.stmt) -> list[str]:
    if isinstance(node, ast.Assign):
        return [t.id for t in node.targets if isinstance(t, ast.Name)]
    if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
        return [node.target.id]
    alias = getattr(ast, "TypeAlias", None)  # the `type X = ...` statement, Python 3.12+
    if alias is not None and isinstance(node, alias) and isinstance(node.name, ast.Name):
        return [node.name.id]
    return []


@cache
def data_docstrings(modname: str) -> dict[str, str]:
    """``{name: docstring}`` of the module-level assignments of ``modname`` that have one."""
    tree = _tree(modname)
    if tree is None:
        return {}
    lines = _source_lines(modname)
    docs: dict[str, str] = {}
    body = tree.body
    for i, node in enumerate(body):
        names = _targets(node)
        if not names:
            continue
        text = ""
        after = body[i + 1] if i + 1 < len(body) else None
        if (
            isinstance(after, ast.Expr)
            and isinstance(after.value, ast.Constant)
            and isinstance(after.value.value, str)
        ):
            text = after.value.value
        if not text:
            end = lines[node.end_lineno - 1] if node.end_lineno else ""
            if "#:" in end:
                text = end.split("#:", 1)[1]
        if not text:
            comments = []
            j = node.lineno - 2
            while j >= 0 and lines[j].lstrip().startswith("#:"):
                comments.insert(0, lines[j].lstrip()[2:])
                j -= 1
            text = textwrap.dedent("\n".join(comments))
        if text.strip():
            for name in names:
                docs[name] = text.strip()
    return docs


def _resolve_relative(modname: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    is_package = (_origin(modname) or "").endswith("__init__.py")
    parts = modname.split(".")
    base = parts if is_package else parts[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _origin(modname: str) -> str | None:
    spec = importlib.util.find_spec(modname)
    return None if spec is None else spec.origin


@cache
def module_imports(modname: str) -> dict[str, str]:
    """``{local name: "module.name"}`` of every ``from X import name`` in ``modname``,
    including those under ``if TYPE_CHECKING:`` (what annotations refer to)."""
    tree = _tree(modname)
    if tree is None:
        return {}
    found: dict[str, str] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            source = _resolve_relative(modname, node)
            for alias in node.names:
                found[alias.asname or alias.name] = f"{source}.{alias.name}"
    return found


def data_origin(modname: str, name: str) -> str:
    """The module where ``name`` of ``modname`` is assigned (following ``from X import``)."""
    seen = set()
    while (modname, name) not in seen:
        seen.add((modname, name))
        tree = _tree(modname)
        if tree is None:
            return modname
        if any(name in _targets(node) for node in tree.body):
            return modname
        target = module_imports(modname).get(name)
        if target is None:
            return modname
        modname, name = target.rsplit(".", 1)
    return modname


def _is_data(obj: Any) -> bool:
    return not (inspect.isclass(obj) or inspect.isroutine(obj) or inspect.ismodule(obj))


def own_docstring(obj: Any) -> str:
    """The docstring ``obj`` has of its own ("" for a generated or inherited one)."""
    if inspect.isclass(obj):
        doc = obj.__dict__.get("__doc__") or ""
        if is_dataclass(obj) and doc.startswith(f"{obj.__name__}("):
            return ""  # the dataclass decorator's signature text
        if issubclass(obj, Enum) and doc in ("An enumeration.", Enum.__doc__):
            return ""
        return doc.strip()
    return (getattr(obj, "__doc__", None) or "").strip()


@dataclass
class Inventory:
    """What the public API holds and where each name is documented.

    Attributes
    ----------
    modules : list of str
        The public modules, sorted.
    exports : dict
        ``{module: [(name, kind), ...]}`` for each module's ``__all__``; kind is ``"function"``,
        ``"class"``, ``"exception"``, ``"data"`` or ``"module"``.
    homes : dict
        ``{(module, name): "home.module"}``: where ``module.name`` is documented.
    canonical : dict
        ``{"defining.module.qualname": "home.module.name"}`` for classes and functions, so that
        a reference by the defining (possibly private) path finds the documented one.
    problems : list of str
        One line per public module or name without a docstring (or module without
        ``__all__``).
    """

    modules: list[str] = field(default_factory=list)
    exports: dict[str, list[tuple[str, str]]] = field(default_factory=dict)
    homes: dict[tuple[str, str], str] = field(default_factory=dict)
    canonical: dict[str, str] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)


def _kind(obj: Any) -> str:
    if inspect.ismodule(obj):
        return "module"
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if inspect.isroutine(obj):
        return "function"
    return "data"


def _defined_in(modname: str, name: str, obj: Any) -> str:
    if _is_data(obj):
        return data_origin(modname, name)
    return getattr(obj, "__module__", modname) or modname


def inventory(package: str = "hfwr") -> Inventory:
    """The public modules of ``package``, their exports, documented homes and problems."""
    inv = Inventory(modules=public_modules(package))
    mods: dict[str, ModuleType] = {m: importlib.import_module(m) for m in inv.modules}
    for modname, mod in mods.items():
        if not (mod.__doc__ or "").strip():
            inv.problems.append(f"{modname}: module docstring")
        tree = _tree(modname)
        assigned = [n for n in (tree.body if tree else []) if "__all__" in _targets(n)]
        if len(assigned) > 1:
            inv.problems.append(f"{modname}: __all__ assigned {len(assigned)} times")
        names = getattr(mod, "__all__", None)
        if names is None:
            inv.problems.append(f"{modname}: no __all__")
            names = []
        inv.exports[modname] = [(n, _kind(getattr(mod, n))) for n in names]
    exporters: dict[tuple[str, str], list[str]] = {}
    for modname, entries in inv.exports.items():
        for name, kind in entries:
            obj = getattr(mods[modname], name)
            if kind == "module":
                continue
            origin = _defined_in(modname, name, obj)
            qual = name if _is_data(obj) else getattr(obj, "__qualname__", name)
            exporters.setdefault((origin, qual), []).append(modname)
    for (origin, qual), where in exporters.items():
        home = origin if origin in where else min(where, key=lambda m: (m.count("."), m))
        for modname in where:
            inv.homes[(modname, qual.split(".")[-1])] = home
        inv.canonical[f"{origin}.{qual}"] = f"{home}.{qual.split('.')[-1]}"
    for modname, entries in inv.exports.items():
        for name, kind in entries:
            if kind == "module" or inv.homes.get((modname, name)) != modname:
                continue
            obj = getattr(mods[modname], name)
            if kind == "data":
                origin = data_origin(modname, name)
                if name not in data_docstrings(origin):
                    where = "" if origin == modname else f" (assigned in {origin})"
                    inv.problems.append(f"{modname}.{name}: data without a docstring{where}")
            elif not own_docstring(obj):
                inv.problems.append(f"{modname}.{name}: {kind} without a docstring")
    return inv


def main(argv: list[str] | None = None) -> int:
    """Print every public module or name without a docstring; 1 if there is any."""
    del argv
    problems = inventory().problems
    for line in problems:
        print(line)
    if problems:
        print(f"{len(problems)} public names need a docstring (tools/check_docstrings.py)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
