"""Structural modes of every slice: modal files and the selected flex sets (none until the beam model is in)."""


def flex_outputs(description, points, header, source):
    """({slice name: (modes_file, n_modes)}, {relative path: text}) of the case's flex data."""
    return {}, {}
