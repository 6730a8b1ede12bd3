"""The covering of the whole frequency axis by certified intervals (robustlv.mu.covering).

Every check is against something independent of the D,G machinery: the sign changes of the
certificate's eigenvalues on a dense grid, slycot's H-infinity norm (ab13dd, through
python-control), and mu known exactly at each frequency (Packard & Doyle 1993: sigma_max for one
full complex block, the spectral radius for a repeated complex scalar, the largest real
eigenvalue in modulus for a repeated real scalar), or by brute force over the parameters.
"""

import control
import numpy as np
import pytest

from robustlv.mu import (
    BlockStructure,
    ComplexFull,
    ComplexScalar,
    Effort,
    MuOptions,
    RealScalar,
    mu_sweep,
)
from robustlv.mu.axis_intervals import Realisation, crossings, interval_around
from robustlv.mu.certificate import lmi_matrix

GRID = np.logspace(-1, 2, 10)
"""A coarse grid: the lightly damped modes are placed between its points."""
FAST = MuOptions(sdp="never",
                 effort=Effort(upper_iterations=40, lower_restarts=1, lower_iterations=20, peak_candidates=1))
SYSTEMS = 30
"""Random systems per structure in the default suite (four structures: 120 in all)."""
SYSTEMS_SLOW = 60
"""The same seeds continued, marked slow (240 in all)."""
COUNTS = [SYSTEMS, pytest.param(SYSTEMS_SLOW, marks=pytest.mark.slow)]


def _lightly_damped(rng, size):
    """A stable system with ``size`` inputs and outputs: a real pole and two lightly damped modes (damping
    1e-3 to 1e-2), each at a frequency between two points of ``GRID``, in modal form."""
    blocks = [np.array([[-rng.uniform(0.2, 5.0)]])]
    for _ in range(2):
        i = rng.integers(0, GRID.size - 1)
        w = GRID[i] * (GRID[i + 1] / GRID[i]) ** rng.uniform(0.2, 0.8)
        zeta = 10 ** rng.uniform(-3, -2)
        blocks.append(np.array([[-zeta * w, w], [-w, -zeta * w]]))
    a = np.block([[blocks[i] if i == j else np.zeros((blocks[i].shape[0], blocks[j].shape[0]))
                   for j in range(len(blocks))] for i in range(len(blocks))])
    n = a.shape[0]
    scale = np.abs(np.diag(a)).repeat(1)[:, None]
    b = rng.standard_normal((n, size)) * np.sqrt(scale)
    c = rng.standard_normal((size, n)) * np.sqrt(scale.T) * 0.1
    d = 0.1 * rng.standard_normal((size, size))
    return control.ss(a, b, c, d)


def _dense_response(system):
    """``M(j w)`` on a grid dense around every mode (2e-5 relative steps within 2 % of each, against resonances
    0.2 % to 2 % wide) and log-spaced elsewhere, with 0 rad/s."""
    poles = np.abs(np.linalg.eigvals(system.A))
    near = [w * (1 + np.linspace(-0.02, 0.02, 2001)) for w in poles]
    omega = np.sort(np.concatenate([[0.0], np.logspace(-3, 4, 1000)] + near))
    return np.moveaxis(system.frequency_response(omega).complex, -1, 0)


def _real_stability_radius_peak(system, steps=4000):
    """``sup_w mu`` for ``delta I`` (one repeated real scalar), from below, as ``1 / |delta|`` of the smallest
    ``|delta|`` on a grid (refined by bisection) for which the loop closed by ``delta I`` is no longer stable:
    ``A + B delta (I - D delta)^-1 C`` has an eigenvalue with ``Re >= 0``, or ``I - D delta`` turns singular
    (a sign change of its determinant). Continuity in ``delta`` puts an eigenvalue ``j w`` on the axis at or
    before it, where ``det(I - M(j w) delta') = 0`` with ``|delta'| <= |delta|`` (the main loop theorem;
    Packard & Doyle 1993)."""
    a, b, c, d = (np.asarray(x, dtype=float) for x in (system.A, system.B, system.C, system.D))
    eye = np.eye(d.shape[0])

    def broken(delta):
        if np.linalg.det(eye - d * delta) <= 0:
            return True
        closed = a + b @ np.linalg.solve(eye - d * delta, c) * delta
        return np.linalg.eigvals(closed).real.max() >= 0

    reach = 20.0 / max(np.linalg.norm(d, 2), 1e-3)
    best = np.inf
    for sign in (1.0, -1.0):
        grid = sign * np.linspace(0, reach, steps + 1)[1:]
        hit = next((k for k, delta in enumerate(grid) if broken(delta)), None)
        if hit is None:
            continue
        low, high = (grid[hit - 1] if hit else 0.0), grid[hit]
        for _ in range(40):
            middle = 0.5 * (low + high)
            low, high = (low, middle) if broken(middle) else (middle, high)
        best = min(best, abs(high))
    return 1.0 / best


def test_crossings_are_the_sign_changes_of_the_certificate():
    # Independent: the eigenvalues of the LMI matrix on a dense grid change sign (det = 0) exactly at the
    # Hamiltonian's imaginary-axis eigenvalues.
    rng = np.random.default_rng(3)
    structure = BlockStructure.from_blocks([RealScalar(1), ComplexScalar(1), RealScalar(1)])
    for _ in range(5):
        system = control.rss(6, 3, 3)
        realisation = Realisation.padded(structure, system.A, system.B, system.C, system.D)
        d = np.diag(rng.uniform(0.5, 2.0, 3)).astype(complex)
        g = np.diag([rng.normal(), 0.0, rng.normal()]).astype(complex)
        omega = np.linspace(0, 20, 40001)
        a, b, c = (np.asarray(x) for x in (system.A, system.B, system.C))
        resolvent = np.linalg.solve(1j * omega[:, None, None] * np.eye(a.shape[0]) - a,
                                    np.broadcast_to(b, (omega.size,) + b.shape))
        m = c @ resolvent + np.asarray(system.D)
        lam = np.linalg.eigvalsh(lmi_matrix(m, np.broadcast_to(d, m.shape), np.broadcast_to(g, m.shape),
                                            np.ones(omega.size)))
        changes = omega[np.flatnonzero(np.diff(np.sign(lam).prod(axis=1)) != 0)]
        found = crossings(realisation, d, g, 1.0)
        found = found[found < 20]
        assert found.size == changes.size
        assert np.allclose(found, changes, atol=2 * (omega[1] - omega[0]))


def _check_covering(sweep):
    if sweep.certified != "axis":
        return False
    ends = [(i.omega_low, i.omega_high) for i in sweep.intervals]
    assert ends[0][0] == 0.0 and ends[-1][1] == np.inf
    assert all(ends[k][1] >= ends[k + 1][0] for k in range(len(ends) - 1))
    assert sweep.peak_upper == pytest.approx(max(i.upper for i in sweep.intervals), rel=1e-12)
    return True


@pytest.mark.parametrize("count", COUNTS)
def test_full_complex_block_peak_is_above_the_hinf_norm(count):
    # One full complex block: mu = sigma_max, so the supremum is the H-infinity norm (slycot ab13dd).
    rng = np.random.default_rng(10)
    for _ in range(count):
        system = _lightly_damped(rng, 2)
        sweep = mu_sweep(system, [ComplexFull(2, 2)], GRID, options=FAST)
        assert _check_covering(sweep)
        hinf = control.norm(system, "inf")
        assert sweep.peak_upper >= hinf * (1 - 1e-9)
        assert sweep.peak_upper <= hinf * 1.01


def _exact_peak(system, kind):
    if kind == "complex":
        return np.abs(np.linalg.eigvals(_dense_response(system))).max()
    return _real_stability_radius_peak(system)


@pytest.mark.parametrize("count", COUNTS)
@pytest.mark.parametrize("kind, block", [("complex", ComplexScalar(2)), ("real", RealScalar(2))])
def test_repeated_scalar_peak_is_above_the_exact_supremum(kind, block, count):
    # A repeated complex scalar: mu = spectral radius, on a grid dense around every mode; a repeated real
    # scalar: mu is the largest |real eigenvalue| (Packard & Doyle 1993), nonzero only at isolated frequencies
    # off 0 and inf, so its supremum comes from the real stability radius of the loop closed by delta I.
    rng = np.random.default_rng(20 if kind == "complex" else 30)
    closed = 0
    for _ in range(count):
        system = _lightly_damped(rng, 2)
        sweep = mu_sweep(system, [block], GRID, options=FAST)
        if _check_covering(sweep):
            closed += 1
            assert sweep.peak_upper >= _exact_peak(system, kind) * (1 - 1e-6)
    # Whether a covering closes is a matter of its frequency budget, not of soundness (asserted above on every
    # covering that closes). Near a ramp of real mu each certificate covers about 1e-5 rad/s, so which of the
    # real-scalar systems exhaust the budget depends on rounding: 27 of 30 close here. The floor leaves room
    # for another CPU's rounding.
    assert closed >= (0.9 if kind == "complex" else 0.8) * count


def _brute_force_mixed(m, count=1001):
    """mu of 2x2 matrices for ``diag(delta_r, delta_c)`` (real, complex): for each real ``delta_r`` on a grid,
    ``det(I - M Delta) = 0`` fixes ``delta_c``; ``1 / mu`` is the smallest ``max(|delta_r|, |delta_c|)``."""
    m11, m22, det = m[:, 0, 0], m[:, 1, 1], np.linalg.det(m)
    radius = 10.0 / np.maximum(np.linalg.norm(m, 2, axis=(1, 2)), 1e-12)
    best = np.full(m.shape[0], np.inf)
    for t in np.linspace(-1, 1, count):
        dr = t * radius
        with np.errstate(divide="ignore", invalid="ignore"):
            dc = np.abs((1 - m11 * dr) / (m22 - det * dr))
        best = np.minimum(best, np.where(np.isfinite(dc), np.maximum(np.abs(dr), dc), np.inf))
    # The real parameter alone (delta_c = 0): 1 - m11 delta_r = 0 with m11 real.
    alone = np.where(np.abs(m11.imag) <= 1e-9 * np.abs(m11), 1.0 / np.abs(m11), np.inf)
    return 1.0 / np.minimum(best, alone)


@pytest.mark.parametrize("count", COUNTS)
def test_mixed_real_and_complex_peak_is_above_brute_force(count):
    # diag(real scalar, complex scalar): mu by brute force over the real parameter (a lower bound of the
    # supremum, from perturbations that make I - M Delta singular).
    rng = np.random.default_rng(40)
    closed = 0
    for _ in range(count):
        system = _lightly_damped(rng, 2)
        sweep = mu_sweep(system, [RealScalar(1), ComplexScalar(1)], GRID, options=FAST)
        if _check_covering(sweep):
            closed += 1
            assert sweep.peak_upper >= _brute_force_mixed(_dense_response(system)).max() * (1 - 1e-9)
    assert closed >= 0.9 * count


def test_frequency_response_data_keeps_the_grid_certificate():
    system = control.rss(3, 2, 2)
    data = np.moveaxis(system.frequency_response(GRID).complex, -1, 0)
    sweep = mu_sweep(data, [ComplexFull(2, 2)], GRID)
    assert sweep.certified == "grid" and sweep.intervals == ()


def _mode(w, zeta):
    return np.array([[-zeta * w, w], [-w, -zeta * w]])


def _near_integrator(seed):
    """A 2x2 upper-triangular ``M(s)`` (``m21 = 0``): ``m11`` and ``m22`` one lightly damped mode each, ``m12``
    also two near-integrator poles at -1.9e-11 and -1.95e-11 rad/s (the bundled T350 loop has this pair), so
    that ``||M(0)|| = 1e4``. For ``diag(delta_1, delta_2)`` complex, ``det(I - M Delta) = (1 - m11 delta_1)
    (1 - m22 delta_2)``: ``mu = max(|m11|, |m22|)`` at every frequency, reached by D scalings whose condition
    number grows without bound (they scale ``m12`` away). Also returns the two diagonal subsystems."""
    rng = np.random.default_rng(seed)
    zero = np.zeros
    a = np.block([[_mode(rng.uniform(0.5, 2.0), 0.02), zero((2, 4))],
                  [zero((2, 2)), _mode(rng.uniform(3.0, 20.0), 0.01), zero((2, 2))],
                  [zero((2, 4)), np.diag([-1.9e-11, -1.95e-11])]])
    b, c = np.zeros((6, 2)), np.zeros((2, 6))
    b[0:2, 0], c[0, 0:2] = 0.3 * rng.standard_normal(2), 0.3 * rng.standard_normal(2)
    b[2:4, 1], c[1, 2:4] = 0.3 * rng.standard_normal(2), 0.3 * rng.standard_normal(2)
    b[4:6, 1], c[0, 4:6] = 1e-4, 1e-3
    d = np.array([[0.1, 0.5], [0.0, 0.1]])
    diagonal = [control.ss(a[:2, :2], b[:2, :1], c[:1, :2], d[:1, :1]),
                control.ss(a[2:4, 2:4], b[2:4, 1:], c[1:, 2:4], d[1:, 1:])]
    return control.ss(a, b, c, d), diagonal


def test_covering_closes_past_a_near_integrator_at_the_exact_supremum():
    # mu = max(|m11|, |m22|) (module of _near_integrator): its supremum is the larger H-infinity norm of the two
    # diagonal entries (slycot ab13dd through python-control). The covering once stopped at 0 rad/s here (its
    # intervals ended at Hamiltonian eigenvalues of the near-integrator, 1e-17 rad/s, that are no crossing), or
    # took its level from ||M(0)|| (1e4 times 1e-3: a bound of 10.4 where mu is below 1.3).
    for seed in range(6):
        system, diagonal = _near_integrator(seed)
        sweep = mu_sweep(system, [ComplexScalar(1), ComplexScalar(1)], GRID, options=FAST)
        assert _check_covering(sweep)
        exact = max(control.norm(part, "inf") for part in diagonal)
        assert exact * (1 - 1e-9) <= sweep.peak_upper <= exact * 1.01


def _scaled_sigma(realisation, scale, omega):
    """``sigma_max(T M(j w) T^-1)``, ``T = diag(scale)``, on a grid: by the SVD of the explicitly scaled matrix."""
    m = np.stack([realisation.response(w) for w in omega])
    return np.linalg.norm(scale[:, None] * m / scale[None, :], 2, axis=(1, 2))


def test_interval_of_an_ill_conditioned_certificate_is_where_a_dense_grid_says():
    # D = diag(1e-18, 1), G = 0 certifies beta where sigma_max(D^1/2 M D^-1/2) < beta (Phi = M^H D M - beta^2 D):
    # checked by the SVD of the scaled matrix on a log grid from 1e-14 rad/s. The Hamiltonian of this D has
    # eigenvalues near the near-integrator (at 1.5e-17 rad/s) where Phi is no singular: the interval steps over
    # them. At a level below the supremum the interval ends where the grid's sigma_max crosses beta, and a cut
    # (given in any order) below the crossing leaves the lower end at the crossing.
    system, _ = _near_integrator(0)
    realisation = Realisation(*(np.asarray(x) for x in (system.A, system.B, system.C, system.D)))
    d, g = np.diag([1e-18, 1.0]).astype(complex), np.zeros((2, 2), dtype=complex)
    scale = np.sqrt(np.diag(d).real)
    omega = np.concatenate([[0.0], np.logspace(-14, 3, 20001)])
    sigma = _scaled_sigma(realisation, scale, omega)
    for w0 in (0.0, 1e-12, 1.0):
        assert interval_around(realisation, w0, d, g, 1.01 * sigma.max()) == (0.0, np.inf)
    before_peak = omega < omega[np.argmax(sigma)]
    w0 = omega[before_peak][np.argmin(sigma[before_peak])]
    beta = 0.5 * (sigma.max() + sigma[before_peak].min())
    low, high = interval_around(realisation, w0, d, g, beta)
    inside = (omega >= low) & (omega <= high)
    assert np.all(sigma[inside] <= beta * (1 + 1e-9))
    below, above = omega[(omega < low) & (sigma > beta)], omega[(omega > high) & (sigma > beta)]
    step = omega[2] / omega[1] - 1  # one step of the log grid, relative
    assert above.size and above.min() - high <= 1.01 * step * high
    assert low - below.max() <= 1.01 * step * low if below.size else low == 0.0
    assert interval_around(realisation, w0, d, g, beta, cuts=(2 * high, 0.0, 0.5 * low)) == (low, high)
    assert interval_around(realisation, w0, d, g, beta, cuts=(0.5 * (w0 + high), 0.0)) == (low, 0.5 * (w0 + high))
