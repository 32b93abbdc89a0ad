"""`hfwr reproduce`: the paper's analysis in one pass, its claims checked under each reading.

The names of the reproduction in one place; the code lives by job:

- :mod:`hfwr.output.runs`: the readings (:data:`READINGS`) and what is solved under each;
- :mod:`hfwr.output.claims`: the paper's claims (:data:`CLAIMS`) and their evaluation, judged
  by the paper's coefficient criterion (C_Z, Eq 23) and by physical lift (keys
  ``READING:cz`` and ``READING:lift``);
- :mod:`hfwr.output.report_html`: report.html;
- :mod:`hfwr.output.reproduce`: the orchestration (:func:`reproduce`).
"""

from __future__ import annotations

from hfwr.output.assumptions import assumption_texts, assumptions
from hfwr.output.claims import CLAIMS, CRITERIA, claim_values, claims_document
from hfwr.output.report_html import decomposition_sentences, render_html
from hfwr.output.reproduce import ReproduceOutput, reproduce
from hfwr.output.runs import FIG_POWER, READINGS, ReadingResult, run_reading

__all__ = [
    "CLAIMS",
    "CRITERIA",
    "FIG_POWER",
    "READINGS",
    "ReadingResult",
    "ReproduceOutput",
    "assumption_texts",
    "assumptions",
    "claim_values",
    "claims_document",
    "decomposition_sentences",
    "render_html",
    "reproduce",
    "run_reading",
]


def __getattr__(name: str) -> object:
    """``ASSUMPTIONS``: the shipped prototype's assumptions (a report states its own run's)."""
    if name == "ASSUMPTIONS":
        from hfwr.config import load_config

        return assumption_texts(load_config())
    raise AttributeError(name)
