"""hfwr's footprint outside its outputs (issue 17): numba's cache in a per-user folder, a dask
cluster reached over TLS with a security file, value ranges counted before they are made."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hfwr.cli import app
from hfwr.errors import InputError
from hfwr.ranges import parse_range, range_count

SRC = Path(__file__).resolve().parents[1] / "src"
runner = CliRunner()


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "PYTHONPATH")}
    env.update(extra)
    return env


# --------------------------------------------------------------------------- item 18


def test_numba_cache_goes_to_the_user_cache_folder(tmp_path: Path) -> None:
    """Item 18: the cache was written into the installed package's __pycache__ (a read-only
    install could not keep it). Run from a copy of the package: nothing may appear in it."""
    install = tmp_path / "site"
    shutil.copytree(
        SRC / "hfwr", install / "hfwr", ignore=shutil.ignore_patterns("__pycache__", "*.nb*")
    )
    cache = tmp_path / "cache"
    env = _env(PYTHONPATH=str(install), XDG_CACHE_HOME=str(cache), PYTHONDONTWRITEBYTECODE="1")
    code = (
        "import os, sys, hfwr.cli; print(os.environ['NUMBA_CACHE_DIR'], flush=True); "
        "sys.argv = ['hfwr', 'kinematics', '-f', '5', '-n', '5', '--json']; hfwr.cli.main()"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0] == str(cache / "hfwr" / "numba")
    written = [p.name for p in install.rglob("*") if p.suffix in (".nbi", ".nbc")]
    assert written == []
    assert any(p.suffix == ".nbi" for p in (cache / "hfwr" / "numba").rglob("*"))


def test_a_numba_cache_folder_the_user_set_is_kept(tmp_path: Path) -> None:
    env = _env(PYTHONPATH=str(SRC), NUMBA_CACHE_DIR=str(tmp_path / "mine"))
    proc = subprocess.run(
        [sys.executable, "-c", "import os, hfwr; print(os.environ['NUMBA_CACHE_DIR'])"],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.stdout.strip() == str(tmp_path / "mine")


# --------------------------------------------------------------------------- item 17


def _self_signed(folder: Path) -> tuple[Path, Path]:
    if shutil.which("openssl") is None:
        pytest.skip("openssl is needed to make a test certificate")
    key, cert = folder / "key.pem", folder / "cert.pem"
    subprocess.run(
        [
            *("openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes"),
            *("-keyout", str(key), "-out", str(cert), "-days", "1", "-subj", "/CN=localhost"),
        ],
        check=True,
        capture_output=True,
        timeout=60,
    )
    return cert, key


def test_sweep_on_a_tls_cluster_with_a_security_file(tmp_path: Path) -> None:
    """Item 17: --scheduler had no TLS or authentication; --scheduler-security gives both."""
    distributed = pytest.importorskip("distributed")
    cert, key = _self_signed(tmp_path)
    sec = distributed.Security(
        tls_ca_file=str(cert),
        tls_scheduler_cert=str(cert),
        tls_scheduler_key=str(key),
        tls_worker_cert=str(cert),
        tls_worker_key=str(key),
        tls_client_cert=str(cert),
        tls_client_key=str(key),
        require_encryption=True,
    )
    security_file = tmp_path / "tls.toml"
    security_file.write_text(
        'ca_file = "cert.pem"\ncert_file = "cert.pem"\nkey_file = "key.pem"\n', encoding="utf-8"
    )
    args = ["sweep", "--power", "10,20", "--ratios", "0,1", "--json"]
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tls://",
        security=sec,
        dashboard_address=":0",  # a free port: no clash with another cluster
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tls://")
        res = runner.invoke(
            app, [*args, "--scheduler", address, "--scheduler-security", str(security_file)]
        )
        assert res.exit_code == 0, res.stderr
        plain = runner.invoke(app, args)
        assert json.loads(res.stdout)["points"] == json.loads(plain.stdout)["points"]
        refused = runner.invoke(
            app,
            [*args, "--scheduler", address.replace("tls://", "tcp://")],
        )
    assert refused.exit_code == 1
    lines = refused.stderr.strip().splitlines()
    assert len(lines) == 1 and "--scheduler" in lines[0] and "cannot connect" in lines[0]


def test_security_files_are_checked_before_anything_runs(tmp_path: Path) -> None:
    from hfwr.analysis.parallel import load_security

    bad = tmp_path / "s.toml"
    bad.write_text('ca_file = "ca.pem"\ncert_file = "c.pem"\npassword = "x"\n')
    with pytest.raises(InputError, match=r"unknown key.*password"):
        load_security(bad)
    bad.write_text('ca_file = "missing.pem"\ncert_file = "c.pem"\n')
    with pytest.raises(InputError, match=r"ca_file = 'missing\.pem': no such file"):
        load_security(bad)


# --------------------------------------------------------------------------- item 13


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("0:1:1e-320", "too many values"),
        ("0:1:1e-12", "1,000,000,000,001 values"),
        ("5:1e308:1", "about 1e+308 values"),
        ("0:inf:0.1", "finite"),
        ("nan:1:0.1", "finite"),
        ("1:0:0.1", "stop >= start"),
        ("0:1:0", "step > 0"),
        ("0:1", "start:stop:step"),
        ("1,x", "comma list"),
    ],
)
def test_ranges_are_counted_before_they_are_made(text: str, words: str) -> None:
    with pytest.raises(InputError, match="--r") as err:
        parse_range(text, "--r")
    assert words in str(err.value)


def test_range_limits() -> None:
    assert parse_range("0:1:0.25", "x") == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert range_count(0.0, 1.0, 0.1) == 11
    assert parse_range("0:9:1", "x", limit=10) == [float(i) for i in range(10)]
    with pytest.raises(InputError, match="11 values, more than the limit of 10; more"):
        parse_range("0:10:1", "x", limit=10, hint="; more")
    with pytest.raises(InputError, match="3 values, more than the limit of 2"):
        parse_range("1,2,3", "x", limit=2)
