"""Open an ``hfwr explore`` page in headless Chromium: screenshot, console errors, sliders.

    python tools/check_explore.py explore.html [--screenshot docs/explore_screenshot.png]

Debian's ``chromium`` (``apt-get install -y chromium``) loads a copy of the page with a small
script appended that moves both sliders once the document is idle (so the page's own
callbacks run) and logs a marker with the curve it then shows. Chromium runs with every
outside connection refused (a proxy on a closed local port), so a page that tried to load
anything from the network would log an error. The console goes to stderr
(``--enable-logging=stderr``); a console line with "Uncaught", "Error" or "Failed" is an error.
Exit status 0 when there is none and the marker was logged.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

MARKER = "hfwr-explore-ok"
ERROR = re.compile(r"Uncaught|Error|error|Failed|failed")
CONSOLE = re.compile(r":CONSOLE[:(\]]")

PROBE = (
    """
<script>
(function () {
  function probe() {
    const doc = window.Bokeh && Bokeh.documents && Bokeh.documents[0];
    if (!doc) { setTimeout(probe, 100); return; }
    const p = doc.get_model_by_name("power_slider");
    const c = doc.get_model_by_name("case_slider");
    p.value = Math.min(2, p.end); c.value = Math.min(1, c.end);
    setTimeout(function () {  // CustomJS callbacks run asynchronously
      const lift = doc.get_model_by_name("curves").data["lift_g"];
      console.log("MARKER " + p.title + " | " + c.title + " | lift[1] = " + lift[1]);
    }, 500);
  }
  setTimeout(probe, 200);
})();
</script>
""".replace("MARKER", MARKER)
)

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--proxy-server=127.0.0.1:9",
    "--enable-logging=stderr",
    "--v=0",
    "--window-size=1000,900",
    "--virtual-time-budget=6000",
]


def chromium() -> str | None:
    """The Chromium executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


def check_page(html: Path, screenshot: Path, timeout_s: float = 120.0) -> tuple[list[str], str]:
    """(console errors, the marker line or "") of ``html`` opened in headless Chromium, the
    screenshot written to ``screenshot``."""
    exe = chromium()
    if exe is None:
        raise FileNotFoundError("chromium not found: apt-get install -y chromium")
    with tempfile.TemporaryDirectory(prefix="hfwr-chromium-") as tmp:
        page = Path(tmp) / "page.html"
        text = html.read_text("utf-8")
        head, sep, tail = text.rpartition("</body>")  # the page's own, not one in a script
        page.write_text(head + PROBE + sep + tail if sep else text + PROBE, "utf-8")
        proc = subprocess.run(
            [
                exe,
                *FLAGS,
                f"--user-data-dir={tmp}/profile",
                f"--screenshot={screenshot.resolve()}",
                page.as_uri(),
            ],
            capture_output=True,
            text=True,
            timeout=timeout_s,
            check=False,
        )
    console = [ln for ln in proc.stderr.splitlines() if CONSOLE.search(ln)]
    errors = [ln for ln in console if ERROR.search(ln)]
    marker = next((ln for ln in console if MARKER in ln), "")
    return errors, marker


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("html", type=Path)
    ap.add_argument("--screenshot", type=Path, default=Path("explore_screenshot.png"))
    args = ap.parse_args(argv)
    errors, marker = check_page(args.html, args.screenshot)
    for line in errors:
        print(f"console error: {line}")
    print(marker or "the sliders' probe did not run")
    print(f"screenshot: {args.screenshot}")
    return 0 if marker and not errors else 1


if __name__ == "__main__":
    sys.exit(main())
