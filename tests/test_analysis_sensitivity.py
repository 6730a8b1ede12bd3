"""The mu sensitivity of each parameter (robustlv.analysis.sensitivity) on the toy rigid-body vehicle.

Independent reference: the whole analysis run again with one parameter's range
10 % wider in the uncertainty set (a new IFL extraction and new sweeps), whose
peak change the envelope theorem says the sensitivity gives to first order.
"""

import dataclasses

import numpy as np
import pytest
from test_analysis_toy import OMEGA, toy_close_for
from test_uncertainty_ifl import mini_t10, toy_build

from robustlv.analysis import analyse_slice
from robustlv.analysis.sensitivity import SENSITIVITY_STEP
from robustlv.uncertainty import PITCH


def analysed(dataset):
    return analyse_slice(dataset, build=toy_build, close=toy_close_for(dataset), omega=OMEGA, samples=0)


def widened(dataset, name):
    """``dataset`` with parameter ``name``'s range ``1 + SENSITIVITY_STEP`` times wider."""
    def wider(value):
        return None if value is None else value * (1.0 + SENSITIVITY_STEP)

    uset = dataset.uncertainty_set
    parameters = tuple(
        dataclasses.replace(p, percent=wider(p.percent), absolute=wider(p.absolute),
                            percent_minus=wider(p.percent_minus), absolute_minus=wider(p.absolute_minus))
        if p.name == name else p for p in uset.parameters)
    return dataclasses.replace(dataset, uncertainty_set=dataclasses.replace(uset, parameters=parameters))


@pytest.fixture(scope="module")
def nominal():
    return analysed(mini_t10())


def test_every_parameter_is_ranked_largest_first(nominal):
    result = nominal.axes[PITCH]
    for ranked in (result.rs_sensitivity, result.rp_sensitivity):
        assert sorted(s.parameter for s in ranked) == sorted(result.parameters)
        changes = [s.d_peak for s in ranked]
        assert changes == sorted(changes, reverse=True)


@pytest.mark.parametrize("criterion", ["rs", "rp"])
def test_the_strongest_parameter_moves_the_reanalysed_peak_as_ranked(nominal, criterion):
    """Source: the peak of a second analysis with the top-ranked parameter's range 10 % wider: the change agrees
    with d_peak to 10 % of it (the envelope theorem is first order; the step is finite) and is not smaller (the
    new peak is at least the new value at the old peak frequency); the weakest parameter moves it less."""
    result = nominal.axes[PITCH]
    ranked = getattr(result, f"{criterion}_sensitivity")
    strongest, weakest = ranked[0], ranked[-1]
    assert strongest.d_peak > 0.0

    def peak_change(name):
        again = analysed(widened(mini_t10(), name)).axes[PITCH]
        return getattr(again, f"{criterion}_peak").upper - getattr(result, f"{criterion}_peak").upper

    change = peak_change(strongest.parameter)
    assert change >= strongest.d_peak - 1e-3 * abs(getattr(result, f"{criterion}_peak").upper)
    assert change == pytest.approx(strongest.d_peak, rel=0.1)
    assert peak_change(weakest.parameter) < change
    assert np.isfinite([s.d_peak for s in ranked]).all()
