"""The edges towards files: atomic writers (io), plots, the paper's figures and the reproduction.

- :mod:`~hfwr.output.io`: JSON without NaN, CSV, netCDF, figures, all written atomically;
- :mod:`~hfwr.output.plots` and :mod:`~hfwr.output.figures`: the command figures and the
  paper's figures (14, 16-19, 21);
- :mod:`~hfwr.output.runs`: the readings `hfwr reproduce` compares and what is solved under each;
- :mod:`~hfwr.output.claims`: the paper's claims and their evaluation;
- :mod:`~hfwr.output.report_html`: report.html;
- :mod:`~hfwr.output.reproduce`: the orchestration; :mod:`~hfwr.output.report` names it all.
"""

__all__: list[str] = []
