"""Design studies over the model: optimisation (:mod:`~hfwr.analysis.design.optimize`), global
sensitivity (:mod:`~hfwr.analysis.design.sensitivity`) and the robustness summary of the
claims (:mod:`~hfwr.analysis.design.robustness`).

Modules: :mod:`~hfwr.analysis.design.space` (variables checked against a configuration),
:mod:`~hfwr.analysis.design.evaluate` (objectives, batched evaluation per design, where tasks
run), :mod:`~hfwr.analysis.design.history` (the record of every evaluation, resumable).
"""

__all__: list[str] = []
