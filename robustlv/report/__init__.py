"""Robustness reports: HTML pages and a JSON summary per case, built from :mod:`robustlv.analysis` results.

This layer formats and writes; it holds no numerics of its own.
"""
