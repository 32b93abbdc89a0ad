"""List what changed between two copies of the regression fixtures (review aid).

    python tests/regression/diff.py OLD_DIR [NEW_DIR]   # NEW_DIR default: tests/regression

Prints, per fixture file, every key path whose value changed beyond 1e-12 relative (list
indices collapsed to ``[*]``, with how many entries changed and the largest relative change),
every key added and every key removed. Exit status 0; read the list.
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
REL = 1e-12


def _pattern(path: str) -> str:
    """A key path with its list indices collapsed: ``.points[3].x`` -> ``.points[*].x``."""
    return re.sub(r"\[\d+\]", "[*]", path)


def _is_number(x: Any) -> bool:
    return isinstance(x, float | int) and not isinstance(x, bool)


def walk(old: Any, new: Any, path: str, out: dict[str, dict[str, Any]]) -> None:
    """Record differences between ``old`` and ``new`` under ``path``."""
    key = _pattern(path)
    if isinstance(old, dict) and isinstance(new, dict):
        for k in old.keys() | new.keys():
            sub = f"{path}.{k}"
            if k not in new or k not in old:
                kind = "removed" if k not in new else "added"
                out[kind][_pattern(sub)] = out[kind].get(_pattern(sub), 0) + 1
            else:
                walk(old[k], new[k], sub, out)
    elif isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new, strict=True)):
            walk(a, b, f"{path}[{i}]", out)
    elif _is_number(old) and _is_number(new):
        if not math.isclose(old, new, rel_tol=REL, abs_tol=1e-13):
            rel = abs(new - old) / max(abs(old), abs(new), 1e-300)
            rec = out["changed"].setdefault(key, {"n": 0, "max_rel": 0.0})
            rec["n"] += 1
            rec["max_rel"] = max(rec["max_rel"], rel)
    elif old != new:
        rec = out["changed"].setdefault(key, {"n": 0, "max_rel": float("nan")})
        rec["n"] += 1


def main(argv: list[str]) -> int:
    old_dir = Path(argv[0])
    new_dir = Path(argv[1]) if len(argv) > 1 else HERE
    for name in sorted(p.name for p in new_dir.glob("*.json")):
        out: dict[str, dict[str, Any]] = defaultdict(dict)
        old = json.loads((old_dir / name).read_text())
        new = json.loads((new_dir / name).read_text())
        walk(old, new, "", out)
        print(f"== {name}: {'unchanged' if not out else ''}")
        for k, v in sorted(out["changed"].items()):
            print(f"  changed {k}: {v['n']} values, max relative change {v['max_rel']:.3g}")
        for k, n in sorted(out["added"].items()):
            print(f"  added   {k} ({n})")
        for k, n in sorted(out["removed"].items()):
            print(f"  removed {k} ({n})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
