"""Test-suite ordering: the longest single tests start first.

The wheel test (a fresh venv, an install and a reproduction, about a minute on one worker) and
the notebooks run in subprocesses; collected last, they would start when the rest is nearly
done and stretch the suite's tail. Moving them to the front lets the other worker run the rest
meanwhile. Only the order changes: every test still runs, with its own fixtures.
"""

from __future__ import annotations

import pytest

FIRST = ("test_wheel.py", "test_examples.py")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Move the tests of FIRST to the front, in that order (stable otherwise)."""

    def rank(item: pytest.Item) -> int:
        name = item.path.name
        return FIRST.index(name) if name in FIRST else len(FIRST)

    items.sort(key=rank)
