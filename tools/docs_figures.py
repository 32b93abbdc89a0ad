"""Regenerate docs/figures (the figures the README embeds) and docs/report_screenshot.png from
a fresh ``hfwr reproduce`` (``make figures``).

    python tools/docs_figures.py [--out reproduce-out] [--no-screenshot]

Copies :data:`hfwr.output.reproduce.DOC_FIGURES` into docs/figures, writes
docs/figures/figures.json (the numbers they draw, :func:`docs_figure_data`; the test suite
compares both with its own run), and, when Debian's ``chromium`` is installed, a headless
screenshot of report.html (1280 px wide, the first 2000 px) to docs/report_screenshot.png.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def screenshot(page: Path, png: Path, width: int = 1280, height: int = 2000) -> bool:
    """A headless-chromium screenshot of ``page``; False when chromium is not installed."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        return False
    with tempfile.TemporaryDirectory() as profile:
        subprocess.run(
            [
                exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", f"--user-data-dir={profile}",
                f"--screenshot={png}", f"--window-size={width},{height}", page.resolve().as_uri(),
            ],
            check=True, capture_output=True, timeout=120,
        )  # fmt: skip
    return png.exists()


def main(argv: list[str] | None = None) -> int:
    from hfwr.config import load_config
    from hfwr.output.reproduce import DOC_FIGURES, docs_figure_data, reproduce

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reproduce-out")
    parser.add_argument("--no-screenshot", action="store_true")
    args = parser.parse_args(argv)
    reproduce(load_config(), args.out)
    target = DOCS / "figures"
    target.mkdir(parents=True, exist_ok=True)
    for stem in DOC_FIGURES:
        shutil.copyfile(args.out / f"{stem}.png", target / f"{stem}.png")
        print(f"wrote {target / stem}.png")
    data = json.dumps(docs_figure_data(args.out), indent=1, sort_keys=True)
    (target / "figures.json").write_text(data + "\n", encoding="utf-8")
    print(f"wrote {target / 'figures.json'}")
    if not args.no_screenshot:
        shot = DOCS / "report_screenshot.png"
        if screenshot(args.out / "report.html", shot):
            print(f"wrote {shot}")
        else:
            print("chromium not installed: docs/report_screenshot.png left as it is")
    return 0


if __name__ == "__main__":
    sys.exit(main())
