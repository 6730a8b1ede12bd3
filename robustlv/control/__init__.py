"""Flight control design and loop analysis.

Design models (:mod:`~robustlv.control.design_model`) and LQR gains
(:mod:`~robustlv.control.lqr`, :mod:`~robustlv.control.iteration`); the
analysis-phase flight control system (:mod:`~robustlv.control.fcs`,
:mod:`~robustlv.control.analysis_law`, :mod:`~robustlv.control.estimators`,
:mod:`~robustlv.control.filters`); plant and loop assembly by signal names
(:mod:`~robustlv.control.plant`, :mod:`~robustlv.control.loops`); margins,
mode peaks, gust sensitivity, time responses and plots.
"""
