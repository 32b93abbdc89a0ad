"""Print the largest modules and functions of ``src/hfwr`` (issue 12: no module over 700 lines,
no function over 100 lines of code, docstrings excluded).

    python tools/size_report.py [--top N] [--check]

Module size is the file's line count. Function size counts the lines of a ``def`` (nested
definitions included) that hold code: blank lines, comment-only lines and the docstring are not
counted. ``--check`` exits 1 when a limit is exceeded.
"""

from __future__ import annotations

import argparse
import ast
import io
import sys
import tokenize
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "src" / "hfwr"
MODULE_LIMIT = 700
FUNCTION_LIMIT = 100


def _code_lines(source: str) -> set[int]:
    """Line numbers that carry a token other than a comment, newline or indentation."""
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT}
    lines: set[int] = set()
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type not in skip:
            lines.update(range(tok.start[0], tok.end[0] + 1))
    return lines


def _docstring_lines(node: ast.AST) -> set[int]:
    body = getattr(node, "body", None)
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        if isinstance(body[0].value.value, str):
            return set(range(body[0].lineno, (body[0].end_lineno or body[0].lineno) + 1))
    return set()


def functions(path: Path) -> list[tuple[int, str]]:
    """(code lines, qualified name) of every function in ``path``."""
    source = path.read_text("utf-8")
    tree = ast.parse(source)
    code = _code_lines(source)
    out: list[tuple[int, str]] = []

    def visit(node: ast.AST, prefix: str) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                span = set(range(child.lineno, (child.end_lineno or child.lineno) + 1))
                docs: set[int] = set()
                for sub in ast.walk(child):
                    if isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                        docs |= _docstring_lines(sub)
                n = len((span & code) - docs)
                out.append((n, f"{prefix}{child.name}"))
                visit(child, f"{prefix}{child.name}.")
            elif isinstance(child, ast.ClassDef):
                visit(child, f"{prefix}{child.name}.")

    visit(tree, "")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--top", type=int, default=10, help="rows per table")
    parser.add_argument("--check", action="store_true", help="exit 1 above a limit")
    args = parser.parse_args(argv)
    files = sorted(ROOT.rglob("*.py"))
    modules = sorted(
        ((len(p.read_text("utf-8").splitlines()), str(p.relative_to(ROOT))) for p in files),
        reverse=True,
    )
    funcs = sorted(
        ((n, f"{p.relative_to(ROOT)}:{name}") for p in files for n, name in functions(p)),
        reverse=True,
    )
    print(f"largest modules (limit {MODULE_LIMIT} lines)")
    for n, name in modules[: args.top]:
        print(f"  {n:5d}  {name}{'  OVER' if n > MODULE_LIMIT else ''}")
    print(f"largest functions (limit {FUNCTION_LIMIT} lines of code, docstrings excluded)")
    for n, name in funcs[: args.top]:
        print(f"  {n:5d}  {name}{'  OVER' if n > FUNCTION_LIMIT else ''}")
    over = [m for m in modules if m[0] > MODULE_LIMIT] + [f for f in funcs if f[0] > FUNCTION_LIMIT]
    print(f"{len(over)} over the limits")
    return 1 if (args.check and over) else 0


if __name__ == "__main__":
    sys.exit(main())
