"""The ray-search lower bound of real (RS) and real + one full complex block (RP) structures.

Sources, per test: the analytic stability boundary of a second-order
oscillator (``s^2 + c s + k`` is stable iff ``c > 0`` and ``k > 0``), its
analytic robust-performance value, a brute-force grid of closed-loop
eigenvalues over two parameters, python-control's ``feedback`` and
``linfnorm`` (slycot ``ab13dd``) on the loop closed at the returned
perturbation, and robustlv's certified upper bounds (``mu`` at the same
frequency, ``mu_sweep``).
"""

import control
import numpy as np
import pytest

from robustlv.mu import (
    ComplexFull,
    ComplexScalar,
    Effort,
    MuError,
    MuOptions,
    RealScalar,
    frequency_response,
    mu,
    mu_sweep,
    ray_lower_bound,
)
from robustlv.mu.blocks import BlockStructure
from robustlv.mu.bounds import exact_upper, fast_upper


def oscillator(w, zeta, damping_gain=0.0, stiffness_gain=0.0, performance_gain=None):
    """``x'' + 2 zeta w (1 + kc dc) x' + w^2 (1 + kk dk) x = f``.

    Wires (in order, for the gains that are non-zero): ``z = x'`` fed back as
    ``-2 zeta w kc dc z`` (damping), ``z = x`` fed back as ``-w^2 kk dk z``
    (stiffness); with ``performance_gain`` p, a last channel ``f -> p x'``.
    """
    a = np.array([[0.0, 1.0], [-w ** 2, -2 * zeta * w]])
    b, c = [], []
    if damping_gain:
        b.append([0.0, -2 * zeta * w * damping_gain])
        c.append([0.0, 1.0])
    if stiffness_gain:
        b.append([0.0, -w ** 2 * stiffness_gain])
        c.append([1.0, 0.0])
    if performance_gain is not None:
        b.append([0.0, 1.0])
        c.append([0.0, performance_gain])
    b, c = np.array(b).T, np.array(c)
    return control.ss(a, b, c, np.zeros((c.shape[0], b.shape[1])))


def closed_loop_abscissa(system, delta):
    """Largest real part of the poles of ``system`` in positive feedback with the gain ``delta`` (python-control)."""
    loop = control.feedback(system, control.ss([], [], [], np.real(delta)), sign=1)
    return np.linalg.eigvals(loop.A).real.max()


def performance_channel(system, wire_gain):
    """Performance channel of a two-channel ``system`` (wire first) with the wire closed by ``wire_gain``:
    python-control's ``lft`` (which closes the last channel, so the channels are swapped first)."""
    swap = [1, 0]
    a, b, c, d = (np.asarray(x) for x in (system.A, system.B, system.C, system.D))
    swapped = control.ss(a, b[:, swap], c[swap], d[np.ix_(swap, swap)])
    return swapped.lft(control.ss([], [], [], [[wire_gain]]), nu=1, ny=1)


def singular_residual(system, bound):
    m = frequency_response(system, [bound.omega])[0]
    return np.linalg.svd(np.eye(m.shape[0]) - m @ bound.delta, compute_uv=False)[-1]


def test_damping_crossing_is_analytic():
    """Source: analytic; the damping 2 zeta w (1 + 4 delta) vanishes at delta = -1/4, where the poles are +-j w."""
    system = oscillator(3.0, 0.05, damping_gain=4.0)
    bound = ray_lower_bound(system, [RealScalar(1)])
    assert bound.lower == pytest.approx(4.0, rel=1e-9)
    assert bound.omega == pytest.approx(3.0, rel=1e-9)
    assert np.real(bound.delta[0, 0]) == pytest.approx(-0.25, rel=1e-9)
    assert singular_residual(system, bound) < 1e-9


def test_stiffness_crossing_at_zero_frequency_is_analytic():
    """Source: analytic; the stiffness w^2 (1 + 2.5 delta) vanishes at delta = -0.4: a real pole through 0 rad/s."""
    system = oscillator(2.0, 0.3, stiffness_gain=2.5)
    bound = ray_lower_bound(system, [RealScalar(1)])
    assert bound.lower == pytest.approx(2.5, rel=1e-9)
    assert bound.omega == pytest.approx(0.0, abs=1e-6)
    assert np.real(bound.delta[0, 0]) == pytest.approx(-0.4, rel=1e-9)


def test_narrow_spike_missed_by_a_grid_is_found():
    """Source: analytic (damping 1e-4, gain 2 on it: mu = 2 at the resonance 7.3 rad/s and 0 at every other
    frequency, where no real delta makes 1 - M(j w) delta vanish) against robustlv's certified upper bounds
    on a 100-point grid, which all stay far below."""
    system = oscillator(7.3, 1e-4, damping_gain=2.0)
    grid = np.logspace(-1, 2, 100)
    on_grid = mu(frequency_response(system, grid), [RealScalar(1)], options=MuOptions(sdp="never")).upper
    assert on_grid.max() < 0.2
    bound = ray_lower_bound(system, [RealScalar(1)], omega=grid)
    assert bound.lower == pytest.approx(2.0, rel=1e-8)
    assert bound.omega == pytest.approx(7.3, rel=1e-8)
    assert singular_residual(system, bound) < 1e-8
    assert closed_loop_abscissa(system, 0.999 * bound.delta) < 0.0 < closed_loop_abscissa(system, 1.001 * bound.delta)


def _two_parameter_system():
    rng = np.random.default_rng(21)
    a = rng.standard_normal((5, 5))
    a -= (np.linalg.eigvals(a).real.max() + 0.4) * np.eye(5)
    b, c = rng.standard_normal((5, 3)), rng.standard_normal((3, 5))
    d = 0.1 * rng.standard_normal((3, 3))
    return control.ss(a, b, c, d)


def test_two_parameter_radius_matches_brute_force_grid():
    """Source: brute force; closed-loop eigenvalues of A + B (I - Delta D)^-1 Delta C (the push-through form,
    not the one of robustlv.mu) on a 401 x 401 grid of (delta_1 on a repeated block of 2, delta_2) in [-1, 1]^2:
    the smallest max|delta_i| of an unstable grid point, within the grid step of the ray's radius."""
    system = _two_parameter_system()
    a, b, c, d = (np.asarray(x) for x in (system.A, system.B, system.C, system.D))
    values = np.linspace(-1.0, 1.0, 401)
    d1, d2 = np.meshgrid(values, values, indexing="ij")
    wires = np.stack([d1.ravel(), d1.ravel(), d2.ravel()], axis=-1)
    delta = wires[:, :, None] * np.eye(3)
    closed = a + b @ np.linalg.solve(np.eye(3) - delta @ d, delta @ c)
    unstable = np.linalg.eigvals(closed).real.max(axis=-1) >= 0
    assert unstable.any()
    radius_grid = np.abs(wires[unstable]).max(axis=-1).min()
    bound = ray_lower_bound(system, [RealScalar(2), RealScalar(1)])
    radius = 1.0 / bound.lower
    step = values[1] - values[0]
    assert radius_grid - step <= radius <= radius_grid + 1e-9
    assert singular_residual(system, bound) < 1e-8
    assert closed_loop_abscissa(system, 0.999 * bound.delta) < 0.0 < closed_loop_abscissa(system, 1.001 * bound.delta)


def test_lower_bounds_stay_below_certified_upper_bounds():
    """Source: robustlv's certified bounds: the sweep's peak upper bound on a 41-point grid (the system is
    well damped, so the peak is not a spike between grid points) and the upper bound at the ray's frequency;
    the ray bound is at least the sweep's verified lower bound."""
    system = _two_parameter_system()
    blocks = [RealScalar(2), RealScalar(1)]
    grid = np.concatenate([[0.0], np.logspace(-2, 2, 40)])
    options = MuOptions(sdp="never", peak_rtol=1e-3,
                        effort=Effort(upper_iterations=30, lower_restarts=1, peak_candidates=1))
    sweep = mu_sweep(system, blocks, grid, options=options)
    bound = ray_lower_bound(system, blocks, omega=grid, starts=[sweep.peak_delta])
    at_omega = mu(frequency_response(system, [bound.omega])[0], blocks, options=MuOptions(sdp="never"))
    assert sweep.peak_lower * (1 - 1e-6) <= bound.lower <= sweep.peak_upper * (1 + 1e-9)
    assert bound.lower <= at_omega.upper * (1 + 1e-9)


def test_robust_performance_of_damping_parameter_is_analytic():
    """Source: analytic; with damping c(delta) = 2 zeta w (1 + kc delta) and performance p x' / f, the gain peaks
    at w with value p / c(delta), so mu_RP = max over delta < 0 of min(1/|delta|, p / c(delta)) = p / (2 zeta w) + kc.
    The performance block makes it exceed the robust-stability value kc; the real loop stays stable."""
    w, zeta, kc, p = 2.0, 0.01, 0.5, 0.02
    system = oscillator(w, zeta, damping_gain=kc, performance_gain=p)
    blocks = [RealScalar(1), ComplexFull(1, 1)]
    bound = ray_lower_bound(system, blocks, omega=np.logspace(-1, 1, 50))
    assert bound.lower == pytest.approx(p / (2 * zeta * w) + kc, rel=1e-6)
    assert bound.omega == pytest.approx(w, rel=1e-4)
    assert singular_residual(system, bound) < 1e-8
    assert BlockStructure.from_blocks(blocks).block_norm(bound.delta[None])[0] == pytest.approx(1 / bound.lower)
    perturbed = performance_channel(system, np.real(bound.delta[0, 0]))
    assert np.linalg.eigvals(perturbed.A).real.max() < 0.0
    gain, _ = control.linfnorm(perturbed)
    assert gain >= bound.lower * (1 - 1e-6)
    rs = ray_lower_bound(system[0, 0], [RealScalar(1)])
    assert rs.lower == pytest.approx(kc, rel=1e-9) and bound.lower > rs.lower


def test_robust_performance_matches_perturbed_hinf_norm_brute_force():
    """Source: brute force with python-control: for delta on a grid inside the stable range, the H-infinity norm
    (control.linfnorm, slycot ab13dd) of the performance channel closed by python-control's lft gives
    mu_RP >= min(1 / |delta|, norm); the ray bound is at least the best grid value and at most the certified
    upper bound at its frequency."""
    rng = np.random.default_rng(3)
    a = rng.standard_normal((4, 4))
    a -= (np.linalg.eigvals(a).real.max() + 0.3) * np.eye(4)
    system = control.ss(a, rng.standard_normal((4, 2)), rng.standard_normal((2, 4)), np.zeros((2, 2)))
    rs = ray_lower_bound(system[0, 0], [RealScalar(1)])
    best = 0.0
    for delta in np.linspace(-1.0, 1.0, 160)[1:-1] / rs.lower:
        perturbed = performance_channel(system, delta)
        if np.linalg.eigvals(perturbed.A).real.max() < 0:
            best = max(best, min(1.0 / abs(delta), control.linfnorm(perturbed)[0]))
    blocks = [RealScalar(1), ComplexFull(1, 1)]
    bound = ray_lower_bound(system, blocks, omega=np.logspace(-2, 2, 80))
    at_omega = mu(frequency_response(system, [bound.omega])[0], blocks, options=MuOptions(sdp="never"))
    assert best * (1 - 1e-4) <= bound.lower <= at_omega.upper * (1 + 1e-9)
    assert singular_residual(system, bound) < 1e-8


def test_robust_performance_from_a_given_stability_bound_matches_the_full_search():
    """Source: the same function with its own real search (side by side): handed the RS ray bound of
    ``M11``, the RP search gives the same verified bound on the brute-force case above and on a damped
    oscillator."""
    rng = np.random.default_rng(3)
    a = rng.standard_normal((4, 4))
    a -= (np.linalg.eigvals(a).real.max() + 0.3) * np.eye(4)
    random_system = control.ss(a, rng.standard_normal((4, 2)), rng.standard_normal((2, 4)), np.zeros((2, 2)))
    oscillator_system = control.ss([[0, 1], [-9.0, -0.3]], [[0, 0], [-0.15, 1]], [[0, 1], [1, 0]], [[0, 0], [0, 0]])
    blocks = [RealScalar(1), ComplexFull(1, 1)]
    for system in (random_system, oscillator_system):
        grid = np.logspace(-2, 2, 80)
        rs = ray_lower_bound(system[0, 0], [RealScalar(1)], omega=grid)
        searched = ray_lower_bound(system, blocks, omega=grid)
        reused = ray_lower_bound(system, blocks, omega=grid, stability=rs)
        assert reused.lower == pytest.approx(searched.lower, rel=1e-6)
        assert singular_residual(system, reused) < 1e-8
    with pytest.raises(MuError, match="stability"):
        ray_lower_bound(random_system, blocks, omega=grid, stability=searched)


def test_bad_input_is_refused():
    """Source: robustlv error contract (one paragraph naming what was found and expected)."""
    system = oscillator(3.0, 0.05, damping_gain=4.0)
    with pytest.raises(MuError, match="expected real scalar blocks"):
        ray_lower_bound(system, [ComplexScalar(1)])
    with pytest.raises(MuError, match="stable M"):
        ray_lower_bound(control.ss([[0.1]], [[1.0]], [[1.0]], [[0.0]]), [RealScalar(1)])
    with pytest.raises(MuError, match="outputs"):
        ray_lower_bound(system, [RealScalar(2)])
    with pytest.raises(MuError, match="start"):
        ray_lower_bound(system, [RealScalar(1)], starts=[np.zeros((2, 2))])


@pytest.fixture(scope="module")
def early_flight():
    """T30 of the bundled case with its design before the retuning (conftest.classic_t30_before_retuning): the
    pitch RS system, its blocks, and what the worst-case check needs."""
    from conftest import classic_t30_before_retuning

    from robustlv.analysis import control_layer_close, performance_scaling
    from robustlv.analysis.robustness import performance_system
    from robustlv.control.plant import analysis_vehicle
    from robustlv.uncertainty import dataset_at, extract_ifl, subsystem

    dataset = classic_t30_before_retuning()
    ifl = extract_ifl(dataset, dataset.uncertainty_set, build=analysis_vehicle)
    close = control_layer_close(dataset)
    loop = close(ifl.plant, [w for p in ifl.parameters for w in p.wire_inputs],
                 [z for p in ifl.parameters for z in p.wire_outputs])
    blocks = ifl.delta_blocks("pitch")
    wp = [w for b in blocks for w in b.wire_inputs]
    zp = [z for b in blocks for z in b.wire_outputs]
    system = subsystem(performance_system(loop, "pitch", performance_scaling(dataset), wp, zp), wp, zp)

    def rebuild(deltas):
        return close(analysis_vehicle(dataset_at(dataset, ifl.parameters, deltas)), (), ())

    return system, blocks, ifl, loop, rebuild


def test_bundled_t30_pitch_robust_stability_ray_bound_is_tight(early_flight):
    """Source: the exact D,G-scaling LMI (cvxpy + Clarabel, robustlv.mu.upper_lmi) at the ray's frequency, one
    solve at 0.05 % above the ray bound: feasible there, its scalings certify (eigenvalue check) an upper bound
    within 0.1 % of the ray bound (measured 0.013 %). A solve costs about 40 s here (a 41x41 complex LMI with 190
    unknowns), so the test asks for the one that proves the claim rather than bisecting to the LMI's optimum."""
    system, blocks, ifl, loop, rebuild = early_flight
    structure = BlockStructure.from_blocks([RealScalar(b.size) for b in blocks])
    bound = ray_lower_bound(system, structure.blocks,
                            omega=np.concatenate([[0.0], np.logspace(-1, np.log10(200), 60)]))
    mp = structure.pad(frequency_response(system, [bound.omega]))
    options = MuOptions()
    fast, d, g, _ = fast_upper(structure, mp, options.effort.upper_iterations, None, options.lmi_rtol)
    target = min(bound.lower * (1 + 5e-4), fast[0] * (1 - 1e-4))  # the fast bound is 0.07 % above the ray bound
    exact, _, _ = exact_upper(structure, mp[0], d[0], g[0], bound.lower, fast[0], 1 - target / fast[0],
                              options.lmi_rtol, max_solves=1)
    assert exact * (1 - 1e-3) <= bound.lower <= exact * (1 + 1e-9)


@pytest.mark.xfail(strict=True, reason="on the orbital classic_lv the rebuilt T30 vehicle is not unstable along the "
                   "ray of the LFT's worst case (size 0.507 at 4.19 rad/s) within the 0.5 % tolerance: the exact "
                   "LFT and the rebuilt vehicle disagree on T30, as the region check finds too")
def test_bundled_t30_pitch_worst_case_destabilises_the_rebuilt_vehicle(early_flight):
    """Source: the rebuilt (non-LFT) vehicle closed by the nominal FCS along the ray of the LFT's worst case,
    unstable at a scale within the LFT tolerance (robustlv.analysis.worst_case)."""
    import types

    from robustlv.analysis.worst_case import worst_case

    system, blocks, ifl, loop, rebuild = early_flight
    structure = [RealScalar(b.size) for b in blocks]
    bound = ray_lower_bound(system, structure, omega=np.concatenate([[0.0], np.logspace(-1, np.log10(200), 60)]))
    peak = types.SimpleNamespace(peak_lower=bound.lower, peak_delta=bound.delta, peak_omega=bound.omega)
    checked = worst_case("stability", peak, ifl, blocks, loop, rebuild)
    assert checked.verified and checked.rebuilt_pole_real > 0.0
