"""Bad command-line arguments through the real entry point, in a subprocess (issue 17).

Every case must end with exit status 2, exactly one line on stderr (``error: ...``) that names
the option or field, no traceback, and nothing written. The cases run one after the other in
one subprocess (the console script's ``main`` with ``sys.argv`` set), so the table costs one
interpreter start. Configuration-file cases have their own table (tests of hfwr.config).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

# (id, arguments, a word the error line must contain)
CASES: list[tuple[str, list[str], str]] = [
    # item 10: non-finite and absurd numbers
    ("point omega nan", ["point", "-p", "15", "-r", "0.5", "--omega", "nan"], "--omega"),
    ("point omega inf", ["point", "-p", "15", "-r", "0.5", "--omega", "inf"], "--omega"),
    ("point omega 1e309", ["point", "-p", "15", "-r", "0.5", "--omega", "1e309"], "--omega"),
    ("motor omega nan", ["motor", "--throttle", "50", "--omega", "nan"], "--omega"),
    ("point power 1e308", ["point", "-p", "1e308", "-r", "0.5"], "--power"),
    ("power power 1e308", ["power", "-p", "1e308", "-r", "0.5"], "--power"),
    ("sweep power 1e308", ["sweep", "-p", "1e308"], "--power"),
    ("sweep power nan", ["sweep", "-p", "nan"], "--power"),
    ("sweep workers 0", ["sweep", "--workers", "0"], "--workers"),
    ("sweep workers -1", ["sweep", "--workers", "-1"], "--workers"),
    ("sweep workers 1000", ["sweep", "--workers", "1000"], "--workers"),
    # item 12: the scheduler and figure suffixes, checked before anything is solved
    ("scheduler garbage", ["sweep", "--scheduler", "garbage"], "--scheduler"),
    ("scheduler bad port", ["sweep", "--scheduler", "tcp://host:99999"], "--scheduler"),
    ("security alone", ["sweep", "--scheduler-security", "sec.toml"], "--scheduler-security"),
    (
        "security over tcp",
        ["sweep", "--scheduler", "tcp://127.0.0.1:8786", "--scheduler-security", "sec.toml"],
        "--scheduler-security",
    ),
    ("point plot xyz", ["point", "-p", "15", "-r", "0.5", "--plot", "x.xyz"], "--plot"),
    ("kinematics plot xyz", ["kinematics", "-f", "5", "--plot", "x.xyz"], "--plot"),
    (
        "calibrate plot xyz",
        ["calibrate", "motor", "--data", "bench.csv", "--plot", "x.xyz"],
        "--plot",
    ),
    # item 13: ranges that overflow or explode are counted first
    ("ratios step 1e-320", ["sweep", "--ratios", "0:1:1e-320"], "--ratios"),
    ("ratios stop inf", ["sweep", "--ratios", "0:inf:0.1"], "--ratios"),
    ("ratios step 1e-12", ["sweep", "--ratios", "0:1:1e-12"], "--ratios"),
    ("power to 1e308", ["sweep", "--power", "5:1e308:1"], "--power"),
    ("lift step 1e-12", ["efficiency", "--lift", "0:100:1e-12"], "--lift"),
    (
        "grid over max-points",
        ["sweep", "-p", "5:30:1", "-r", "0:1:0.05", "--max-points", "100"],
        "--max-points",
    ),
    ("efficiency max-points", ["efficiency", "--max-points", "5"], "--max-points"),
    ("point combinations", ["point", "-p", "1:500:0.001", "-r", "0:1:0.5"], "--max-points"),
    # item 14: kinematics samples over all series
    ("samples 1", ["kinematics", "-f", "5", "--samples", "1"], "--samples"),
    ("samples 2e6", ["kinematics", "-f", "5", "--samples", "2000000"], "--samples"),
    ("samples x series", ["kinematics", "-f", "1,2", "--samples", "1000000"], "--samples"),
    ("frequency nan", ["kinematics", "-f", "nan"], "--frequency"),
    # item 6: output paths that are not regular files or folders
    ("csv is a pipe", ["kinematics", "-f", "5", "--csv", "pipe.csv"], "--csv"),
    ("csv is a link", ["kinematics", "-f", "5", "--csv", "link.csv"], "--csv"),
    (
        "calibrate out is a link",
        ["calibrate", "motor", "--data", "bench.csv", "--out", "link.csv"],
        "--out",
    ),
    ("sweep out is a file", ["sweep", "--out", "afile"], "--out"),
    ("reproduce out is a file", ["reproduce", "--out", "afile"], "--out"),
    ("resume without out", ["sweep", "--resume"], "--resume"),
    # items 11, 15, 16: bench and lift files
    ("bench at 1e300 A", ["calibrate", "motor", "--data", "huge.csv"], "current_a"),
    ("bench constant current", ["calibrate", "motor", "--data", "flat.csv"], "current_a"),
    ("lift at 1e300 W", ["calibrate", "model", "--data", "lift_huge.csv", "--fit", "k"], "power_w"),
    ("bench is a password file", ["calibrate", "motor", "--data", "passwd.csv"], "passwd.csv"),
    ("bench text cell", ["calibrate", "motor", "--data", "secret.csv"], "current_a"),
    # usage errors are one line too
    ("unknown option", ["sweep", "--bogus"], "--bogus"),
]

PASSWD = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n"
THROTTLES = (10, 20, 30, 40, 50)
FILES = {
    "bench.csv": (EXAMPLES / "bench_motor.csv").read_text("utf-8"),
    "huge.csv": "throttle_pct,current_a,voltage_v\n"
    + "".join(f"{t},1e300,3.7\n" for t in THROTTLES),
    "flat.csv": "throttle_pct,current_a,voltage_v\n"
    + "".join(f"{t},1.5,{3 + 0.01 * t}\n" for t in THROTTLES),
    "lift_huge.csv": "power_w,ratio,lift_g\n" + "".join(f"1e300,0.5,{t}\n" for t in THROTTLES),
    "passwd.csv": PASSWD,
    "secret.csv": "throttle_pct,current_a,voltage_v\n10,1,3\n20,hunter2-secret,3.1\n",
    "sec.toml": 'ca_file = "bench.csv"\ncert_file = "bench.csv"\n',
    "afile": "a file, not a folder\n",
}

# Runs each case through the console script's entry point, capturing its output, and records
# the files of the working folder after it (nothing may be written).
_DRIVER = r"""
import contextlib, io, json, os, sys, traceback
from importlib.metadata import entry_points

found = [e for e in entry_points(group="console_scripts") if e.name == "hfwr"]
if found:
    main = found[0].load()
else:
    from hfwr.cli import main

def listing():
    out = []
    for root, dirs, files in os.walk("."):
        for name in dirs + files:
            p = os.path.join(root, name)
            st = os.lstat(p)
            out.append([p, st.st_mode, st.st_size, st.st_mtime_ns])
    return sorted(out)

results = []
for args in json.loads(sys.stdin.read()):
    before = listing()
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        sys.argv = ["hfwr", *args]
        try:
            main()
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except BaseException:
            code = "crash"
            traceback.print_exc()
    results.append(
        {"code": code, "stderr": err.getvalue(), "written": listing() != before}
    )
print(json.dumps(results))
"""


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> list[dict[str, object]]:
    work = tmp_path_factory.mktemp("bad-inputs")
    for name, text in FILES.items():
        (work / name).write_text(text, encoding="utf-8")
    os.mkfifo(work / "pipe.csv")
    (work / "link.csv").symlink_to(work / "afile")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(SRC), env.get("PYTHONPATH")]))
    proc = subprocess.run(
        [sys.executable, "-c", _DRIVER],
        input=json.dumps([args for _, args, _ in CASES]),
        capture_output=True,
        text=True,
        env=env,
        cwd=work,
        timeout=600,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    results: list[dict[str, object]] = json.loads(proc.stdout.strip().splitlines()[-1])
    return results


def test_every_bad_input_is_one_line_exit_2_and_writes_nothing(
    outcomes: list[dict[str, object]],
) -> None:
    problems = []
    for (name, args, word), got in zip(CASES, outcomes, strict=True):
        stderr = str(got["stderr"])
        lines = stderr.strip().splitlines()
        why = []
        if got["code"] != 2:
            why.append(f"exit {got['code']}")
        if len(lines) != 1:
            why.append(f"{len(lines)} stderr lines")
        elif not lines[0].startswith("error: ") or word not in lines[0]:
            why.append(f"line does not name {word!r}")
        if "Traceback" in stderr:
            why.append("traceback")
        if got["written"]:
            why.append("wrote files")
        if why:
            problems.append(f"{name} ({' '.join(args)}): {', '.join(why)}: {stderr[:300]!r}")
    assert not problems, "\n".join(problems)


def test_errors_about_a_file_never_quote_its_content(outcomes: list[dict[str, object]]) -> None:
    """Item 16: name the file, line and column, not what is written there."""
    by_name = {name: str(got["stderr"]) for (name, _, _), got in zip(CASES, outcomes, strict=True)}
    assert "/bin/bash" not in by_name["bench is a password file"]
    assert "root:x" not in by_name["bench is a password file"]
    assert "hunter2" not in by_name["bench text cell"]
    assert "row 2 (line 3), column current_a" in by_name["bench text cell"]


def test_warnings_on_the_way_to_an_error_are_not_printed(monkeypatch: pytest.MonkeyPatch) -> None:
    """Item 15: numpy RuntimeWarnings came before the one error line."""
    import warnings

    from typer.testing import CliRunner

    import hfwr.calibrate
    from hfwr.cli import app
    from hfwr.errors import DataError

    def noisy(path: object) -> object:
        warnings.warn("overflow encountered in matmul", RuntimeWarning, stacklevel=1)
        raise DataError(f"{path}: row 1 (line 2), column current_a: not a number")

    monkeypatch.setattr(hfwr.calibrate, "load_bench_csv", noisy)
    res = CliRunner().invoke(app, ["calibrate", "motor", "--data", str(EXAMPLES / "x.csv")])
    assert res.exit_code == 2
    assert res.stderr.strip().splitlines() == [
        f"error: {EXAMPLES / 'x.csv'}: row 1 (line 2), column current_a: not a number"
    ]
