"""The readings' list scheduler (hfwr.output.runs._schedule): a job of AFTER_COMPILE starts only
once its kernel is compiled, the other process meanwhile taking the next jobs."""

from __future__ import annotations

import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import pytest

from hfwr.output.runs import AFTER_COMPILE, COST_ORDER, _schedule


def _run(order: list[str], work: dict[str, Any], n: int = 2) -> tuple[list[str], dict[str, Any]]:
    compiled = threading.Event()
    started: list[str] = []
    with ThreadPoolExecutor(max_workers=n) as pool:

        def submit(k: str) -> Future[Any]:
            started.append(k)
            return pool.submit(work[k], compiled)

        futures = _schedule(order, submit, n, compiled)
    assert all(f.done() for f in futures.values())
    return started, futures


def test_the_simulated_efficiency_waits_for_the_compiled_kernel() -> None:
    assert AFTER_COMPILE == {"simulated:efficiency": "simulated:sweep"}
    times: dict[str, float] = {}

    def sweep(ev: threading.Event) -> str:
        time.sleep(0.3)  # compiling
        times["compiled"] = time.perf_counter()
        ev.set()
        time.sleep(0.2)
        return "sweep"

    def efficiency(ev: threading.Event) -> str:
        times["efficiency"] = time.perf_counter()
        return "efficiency"

    def quick(ev: threading.Event) -> str:
        time.sleep(0.05)
        return "quick"

    order = ["simulated:efficiency", "simulated:sweep", "a", "b", "c"]
    work = {"simulated:efficiency": efficiency, "simulated:sweep": sweep, "a": quick,
            "b": quick, "c": quick}
    started, futures = _run(order, work)
    assert started[0] == "simulated:sweep"
    # the free process took the next jobs while the sweep compiled; Eq 26 only after it did
    assert started.index("a") < started.index("simulated:efficiency")
    assert times["efficiency"] >= times["compiled"]
    assert {k: f.result() for k, f in futures.items()}["simulated:efficiency"] == "efficiency"
    assert sorted(started) == sorted(order)


def test_a_failed_sweep_releases_the_waiting_job_and_reports_its_error() -> None:
    def broken(ev: threading.Event) -> str:
        raise RuntimeError("the sweep failed")

    def efficiency(ev: threading.Event) -> str:
        return "efficiency"

    order = ["simulated:efficiency", "simulated:sweep"]
    started, futures = _run(order, {"simulated:efficiency": efficiency,
                                    "simulated:sweep": broken})
    assert started == ["simulated:sweep", "simulated:efficiency"]
    assert futures["simulated:efficiency"].result() == "efficiency"
    with pytest.raises(RuntimeError, match="the sweep failed"):
        futures["simulated:sweep"].result()


def test_a_waiting_job_without_its_compiling_job_starts_at_once() -> None:
    started, futures = _run(["simulated:efficiency"],
                            {"simulated:efficiency": lambda ev: "efficiency"}, n=1)
    assert started == ["simulated:efficiency"]
    assert futures["simulated:efficiency"].result() == "efficiency"


def test_cost_order_names_every_reading_job() -> None:
    from hfwr.output.runs import READINGS, SPLIT

    jobs = {f"{n}:{part}" for n in SPLIT for part in ("sweep", "efficiency")}
    jobs |= {n for n in READINGS if n not in SPLIT} | {"robustness"}
    assert set(COST_ORDER) == jobs
