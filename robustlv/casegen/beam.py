"""Free-free Euler-Bernoulli beam finite elements for the bending modes of a launch vehicle.

Each element between stations x_i < x_j (length L, bending stiffness EI,
mass per length mu) contributes, on the degrees of freedom (w_i, w'_i, w_j, w'_j)
with w the lateral deflection and w' = dw/dx,

    K_e = EI / L^3 [[12, 6L, -12, 6L], [6L, 4L^2, -6L, 2L^2], [-12, -6L, 12, -6L], [6L, 2L^2, -6L, 4L^2]]
    M_e = mu L / 420 [[156, 22L, 54, -13L], [22L, 4L^2, 13L, -3L^2], [54, 13L, 156, -22L], [-13L, -3L^2, -22L, 4L^2]]

(cubic Hermite shape functions, consistent mass); concentrated masses and
rotary inertias add to the diagonal. A gimballed engine is a rigid body
pinned at a node: its rotation theta_e is an extra degree of freedom with
kinetic energy (m (w_g - d theta_e)^2 + I_cg theta_e^2) / 2 and a rotational spring
K (theta_e - w'_g)^2 / 2 to the beam (d: CG aft of the gimbal). The modes solve
K phi = w^2 M phi (SciPy ``eigh``, shift-invert: :func:`lowest_modes`); the two rigid-body modes (w = 0) are
dropped.

Torsion uses linear elements on the twist angle, K_e = GJ / L [[1, -1], [-1, 1]]
and M_e = I_p L / 6 [[2, 1], [1, 2]] (I_p the polar inertia per length), with
the one rigid roll mode dropped.
"""

import dataclasses

import numpy as np
from scipy.linalg import eigh


@dataclasses.dataclass(frozen=True)
class GimballedEngine:
    """Engine pinned at station ``x_ft`` by a rotational spring (all quantities of the lumped cluster)."""

    x_ft: float
    mass_slug: float
    cg_aft_ft: float
    inertia_gimbal_slug_ft2: float
    stiffness_ft_lbf_rad: float


@dataclasses.dataclass(frozen=True)
class BeamModes:
    """Free-free bending modes: frequencies (rad/s) and shapes over the nodes (w and w' per node)."""

    nodes_x_ft: np.ndarray
    frequencies_rad_s: np.ndarray
    deflection: np.ndarray      # (n_modes, n_nodes), per unit modal coordinate
    slope_per_ft: np.ndarray    # (n_modes, n_nodes), dw/dx
    generalized_mass_slug: np.ndarray

    def at(self, x_ft):
        """Deflection and slope of every mode at station ``x_ft`` by the elements' Hermite interpolation."""
        x = self.nodes_x_ft
        j = int(np.clip(np.searchsorted(x, x_ft) - 1, 0, len(x) - 2))
        length = x[j + 1] - x[j]
        s = (x_ft - x[j]) / length
        h = np.array([1 - 3 * s ** 2 + 2 * s ** 3, length * (s - 2 * s ** 2 + s ** 3), 3 * s ** 2 - 2 * s ** 3,
                      length * (s ** 3 - s ** 2)])
        dh = np.array([(-6 * s + 6 * s ** 2) / length, 1 - 4 * s + 3 * s ** 2, (6 * s - 6 * s ** 2) / length,
                       3 * s ** 2 - 2 * s])
        values = np.stack([self.deflection[:, j], self.slope_per_ft[:, j], self.deflection[:, j + 1],
                           self.slope_per_ft[:, j + 1]], axis=1)
        return values @ h, values @ dh


@dataclasses.dataclass(frozen=True)
class TorsionModes:
    """Free-free torsion modes: frequencies (rad/s), twist per node scaled to a largest twist of 1 rad."""

    nodes_x_ft: np.ndarray
    frequencies_rad_s: np.ndarray
    twist: np.ndarray           # (n_modes, n_nodes), rad per unit modal coordinate
    generalized_inertia_slug_ft2: np.ndarray

    def at(self, x_ft):
        """Twist of every mode at station ``x_ft`` (linear between nodes)."""
        return np.array([np.interp(x_ft, self.nodes_x_ft, row) for row in self.twist])


def free_free_torsion(nodes_x_ft, gj_lbf_ft2, polar_slug_ft, point_inertias=(), n_modes=2):
    """The lowest elastic torsion modes of a free-free shaft (module docstring).

    ``gj_lbf_ft2`` and ``polar_slug_ft`` (slug ft^2 per ft) are per element;
    ``point_inertias`` are (x_ft, roll inertia slug ft^2) added to the nearest node.
    """
    x = np.asarray(nodes_x_ft, float)
    n = len(x)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n - 1):
        length = x[e + 1] - x[e]
        K[e:e + 2, e:e + 2] += gj_lbf_ft2[e] / length * np.array([[1.0, -1.0], [-1.0, 1.0]])
        M[e:e + 2, e:e + 2] += polar_slug_ft[e] * length / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    for station, inertia in point_inertias:
        node = int(np.argmin(np.abs(x - station)))
        M[node, node] += inertia
    eigenvalues, vectors = lowest_modes(K, M, n_modes + 1)
    vectors = vectors[:, 1:].T
    vectors = vectors / vectors[np.arange(n_modes), np.argmax(np.abs(vectors), axis=1)][:, None]
    return TorsionModes(nodes_x_ft=x, frequencies_rad_s=np.sqrt(np.abs(eigenvalues[1:])), twist=vectors,
                        generalized_inertia_slug_ft2=np.einsum("ki,ij,kj->k", vectors, M, vectors))


def lowest_modes(K, M, count, shift=1.0):
    """The ``count`` lowest eigenpairs of K phi = w^2 M phi, by shift-invert: M phi = mu (K + s M) phi.

    With w^2 = 1/mu - s the low modes are the largest mu, resolved to rounding
    relative to mu itself, whereas a direct solve resolves them only relative
    to the stiffest element's eigenvalue (about 1e-7 here), which would make
    the written mode data depend on the BLAS in use.
    """
    size = K.shape[0]
    mu, vectors = eigh(M, K + shift * M, subset_by_index=(size - count, size - 1))
    order = np.argsort(-mu)
    return 1.0 / mu[order] - shift, vectors[:, order]


def element_matrices(length_ft, ei_lbf_ft2, mu_slug_ft):
    """Stiffness and consistent mass of one element (module docstring)."""
    L = length_ft
    k = ei_lbf_ft2 / L ** 3 * np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L ** 2, -6 * L, 2 * L ** 2],
                                        [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L ** 2, -6 * L, 4 * L ** 2]])
    m = mu_slug_ft * L / 420.0 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L ** 2, 13 * L, -3 * L ** 2],
                                           [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L ** 2, -22 * L, 4 * L ** 2]])
    return k, m


def free_free_modes(nodes_x_ft, ei_lbf_ft2, mu_slug_ft, point_masses=(), engine=None, n_modes=6):
    """The lowest elastic modes of a free-free beam.

    Parameters
    ----------
    nodes_x_ft : array (n,)
        Increasing node stations.
    ei_lbf_ft2, mu_slug_ft : array (n - 1,)
        Bending stiffness and mass per length of each element.
    point_masses : iterable of (x_ft, mass_slug, rotary_inertia_slug_ft2)
        Concentrated items, each added to the nearest node.
    engine : GimballedEngine, optional
        A gimballed engine cluster (adds the rocking mode).
    n_modes : int
        Elastic modes returned, lowest first.

    Returns
    -------
    BeamModes
        Shapes scaled to a largest beam deflection of 1.
    """
    x = np.asarray(nodes_x_ft, float)
    n = len(x)
    size = 2 * n + (1 if engine is not None else 0)
    K, M = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n - 1):
        k, m = element_matrices(x[e + 1] - x[e], ei_lbf_ft2[e], mu_slug_ft[e])
        dofs = slice(2 * e, 2 * e + 4)
        K[dofs, dofs] += k
        M[dofs, dofs] += m
    for station, mass, inertia in point_masses:
        node = int(np.argmin(np.abs(x - station)))
        M[2 * node, 2 * node] += mass
        M[2 * node + 1, 2 * node + 1] += inertia
    if engine is not None:
        g, r = 2 * int(np.argmin(np.abs(x - engine.x_ft))), size - 1
        md = engine.mass_slug * engine.cg_aft_ft
        M[g, g] += engine.mass_slug
        M[g, r] -= md
        M[r, g] -= md
        M[r, r] += engine.inertia_gimbal_slug_ft2
        kt = engine.stiffness_ft_lbf_rad
        K[g + 1, g + 1] += kt
        K[r, r] += kt
        K[g + 1, r] -= kt
        K[r, g + 1] -= kt
    eigenvalues, vectors = lowest_modes(K, M, n_modes + 2)
    omega = np.sqrt(np.abs(eigenvalues[2:]))
    vectors = vectors[:, 2:]
    deflection = vectors[0:2 * n:2].T
    scale = deflection[np.arange(n_modes), np.argmax(np.abs(deflection), axis=1)]
    vectors = vectors / scale
    gen_mass = np.einsum("ik,ij,jk->k", vectors, M, vectors)
    return BeamModes(nodes_x_ft=x, frequencies_rad_s=omega, deflection=vectors[0:2 * n:2].T,
                     slope_per_ft=vectors[1:2 * n:2].T, generalized_mass_slug=gen_mass)
