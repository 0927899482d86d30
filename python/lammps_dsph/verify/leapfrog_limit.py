"""The stability limit of the time step from the energy of the linearised elastic scheme (numpy only):
M u'' = -K u, K = G^T diag(V_i C) G; kick-drift-kick is bounded exactly when omega_max dt < 2
(examples/time-step-limit/README.md)."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

# cubic spline (M4) normalisation s_d h^d, support 2h
_NORM = {1: 2.0 / 3.0, 2: 10.0 / (7.0 * np.pi), 3: 1.0 / np.pi}


def kernel_derivative(r: np.ndarray, h: float, dim: int) -> np.ndarray:
    """dW/dr of the cubic spline (Monaghan & Lattanzio 1985), support 2h."""
    q = np.asarray(r, dtype=float) / h
    inner = -3.0 * q + 2.25 * q * q
    outer = -0.75 * (2.0 - q) ** 2
    d = np.where(q < 1.0, inner, np.where(q < 2.0, outer, 0.0))
    out: np.ndarray = _NORM[dim] / h ** (dim + 1) * d
    return out


@dataclass(frozen=True)
class LatticeLimit:
    dim: int
    h_over_dx: float
    h_gmax: float                # h max_k |g(k)|
    k_dx: tuple[float, ...]      # the wave vector of the maximum (units 1/dx)
    beta_h: float                # h sum_j V_j |W'(r_j)|, the bound |g| <= lambda_max(B) beta

    @property
    def cfl_limit(self) -> float:
        """The largest stable C of dt = C h / c (B = A^-1, lambda_max(B) ~ 1 in a lattice)."""
        return 2.0 / self.h_gmax


def _lattice_neighbours(dim: int, h: float) -> np.ndarray:
    n = int(np.ceil(2.0 * h)) + 1
    offsets = np.array(list(itertools.product(range(-n, n + 1), repeat=dim)), dtype=float)
    r = np.linalg.norm(offsets, axis=1)
    inside: np.ndarray = offsets[(r > 0.0) & (r < 2.0 * h)]
    return inside


def lattice_limit(dim: int, h_over_dx: float, nk: int | None = None) -> LatticeLimit:
    """max_k |g(k)| over the Brillouin zone of the square (cubic) lattice of spacing 1,
    on a grid of nk points per axis in [0, pi] (|g| is even in each component)."""
    if nk is None:
        nk = {1: 4001, 2: 301, 3: 61}[dim]
    h = float(h_over_dx)
    dxs = -_lattice_neighbours(dim, h)          # x_i - x_j with x_i = 0
    r = np.linalg.norm(dxs, axis=1)
    w = kernel_derivative(r, h, dim) / r          # V_j = 1
    b = np.linalg.inv(correction_matrix(w, dxs))
    ks = np.linspace(0.0, np.pi, nk)
    best, kbest = 0.0, np.zeros(dim)
    grid = np.array(list(itertools.product(ks, repeat=dim)))
    for chunk in (grid[start:start + 20000] for start in range(0, len(grid), 20000)):
        s = np.sin(chunk @ dxs.T)                  # (nk, nj)
        g = (s * w[None, :]) @ dxs @ b             # row vector dx^T B (B symmetric)
        norms = np.linalg.norm(g, axis=1)
        i = int(np.argmax(norms))
        if norms[i] > best:
            best, kbest = float(norms[i]), chunk[i]
    beta = float(np.abs(kernel_derivative(r, h, dim)).sum())
    return LatticeLimit(dim, h, best * h, tuple(float(v) for v in kbest), beta * h)


def elastic_matrix(dim: int, bulk: float, shear: float) -> np.ndarray:
    """C on vec(L) (dim^2 components, row-major): sigma = (K - 2G/3) tr(eps) I + 2G eps,
    eps = sym(L) (plane strain in 2D, as the pair's 3x3 stress with zero zz strain)."""
    n = dim * dim
    sym = np.zeros((n, n))
    for p in range(dim):
        for q in range(dim):
            sym[p * dim + q, p * dim + q] += 0.5
            sym[p * dim + q, q * dim + p] += 0.5
    lam = bulk - 2.0 * shear / 3.0
    c = 2.0 * shear * np.eye(n)
    trace = np.zeros(n)
    for p in range(dim):
        trace[p * dim + p] = 1.0
    c += lam * np.outer(trace, trace)
    return sym.T @ c @ sym


def bounded_inverse(a: np.ndarray, bmax: float | None) -> np.ndarray:
    """B of the corrected force: A^-1 scaled by s = min(1, bmax lambda_min(A)), so that
    lambda_max(B) <= bmax (pair sph/solid's bmax; None: the plain inverse)."""
    inv = np.linalg.inv(a)
    if bmax is None:
        return inv
    return min(1.0, bmax * float(np.linalg.eigvalsh(0.5 * (a + a.T))[0])) * inv


@dataclass(frozen=True)
class Neighbourhood:
    """Atom i's pairs: neighbour indices, w_ij = V_j W'(r)/r and dx_ij = x_i - x_j."""

    i: int
    j: np.ndarray
    w: np.ndarray
    dx: np.ndarray


def neighbourhoods(x: np.ndarray, box: np.ndarray | None, vol: np.ndarray,
                   h: float) -> list[Neighbourhood]:
    """Every atom's pairs within 2h: periodic in the box of edge lengths box (minimum
    image), or free (box None)."""
    n, dim = x.shape
    out = []
    for i in range(n):
        d = x[i] - x
        if box is not None:
            d -= box * np.round(d / box)
        r = np.linalg.norm(d, axis=1)
        js = np.nonzero((r > 0.0) & (r < 2.0 * h))[0]
        out.append(Neighbourhood(i, js, vol[js] * kernel_derivative(r[js], h, dim) / r[js], d[js]))
    return out


def correction_matrix(w: np.ndarray, dx: np.ndarray) -> np.ndarray:
    """A = -sum_j w_j dx_j (x) dx_j (the pair's A; B is its bounded inverse)."""
    a: np.ndarray = -(w[:, None, None] * dx[:, :, None] * dx[:, None, :]).sum(axis=0)
    return a


def largest_correction(x: np.ndarray, box: np.ndarray | None, vol: np.ndarray, h: float,
                       bmax: float | None = 2.0) -> float:
    """max over the atoms of lambda_max(B_i), B the bounded inverse of A_i."""
    return max(float(np.linalg.eigvalsh(bounded_inverse(correction_matrix(nb.w, nb.dx), bmax))[-1])
               for nb in neighbourhoods(np.asarray(x, dtype=float), box, vol, h))


def operator_max_frequency(x: np.ndarray, box: np.ndarray | None, mass: np.ndarray,
                           rho: np.ndarray, h: float, bulk: float, shear: float,
                           bmax: float | None = 2.0) -> float:
    """omega_max = sqrt(lambda_max(M^-1 K)) for the particles x (N x dim), periodic in box (minimum image)
    or with free surfaces (box None)."""
    x = np.asarray(x, dtype=float)
    n, dim = x.shape
    vol = np.asarray(mass, dtype=float) / np.asarray(rho, dtype=float)
    gmat = np.zeros((n * dim * dim, n * dim))
    for nb in neighbourhoods(x, box, vol, h):
        db = nb.dx @ bounded_inverse(correction_matrix(nb.w, nb.dx), bmax)   # dx_ij^T B_i per j
        for p in range(dim):
            for q in range(dim):
                row = nb.i * dim * dim + p * dim + q
                coef = nb.w * db[:, q]
                gmat[row, nb.j * dim + p] += coef
                gmat[row, nb.i * dim + p] -= coef.sum()
    weight = np.kron(np.diag(vol), elastic_matrix(dim, bulk, shear))
    k = gmat.T @ weight @ gmat
    minv = 1.0 / np.sqrt(np.repeat(np.asarray(mass, dtype=float), dim))
    k = minv[:, None] * k * minv[None, :]
    return float(np.sqrt(max(np.linalg.eigvalsh(0.5 * (k + k.T))[-1], 0.0)))
