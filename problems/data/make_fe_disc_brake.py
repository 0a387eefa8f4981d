"""Make a disc-brake-like finite-element model (in-plane squeal) and export its sparse matrices.

Run from anywhere: ``python problems/data/make_fe_disc_brake.py [--check]``. It (re)writes, in
``fe_disc_brake/`` next to itself (deterministic, no random numbers):

* ``M.mtx``, ``D.mtx``, ``K_s.mtx`` (Matrix Market, real symmetric) and ``K_f.mtx`` (real general),
  such that the linearised equations of motion are ``M u'' + D u' + (K_s + mu K_f) u = 0``;
* ``dof_names.txt``: one name per line in matrix order, ``<region>_n<node>.<ux|uy>``, where
  ``<node>`` is the node number in that region's own mesh (disc nodes keep their numbering
  including the removed clamped ring, see below);
* ``coordinates.csv``: header ``dof,x_m,y_m``, the position of the node carrying each DOF;
* ``README.md``: a short summary (sizes, mu, the unstable mode found).

It then reads the files back and runs a complex eigenvalue analysis (CEA), printed with
``--check`` (its result goes into the README in any case):
``N_REAL_MODES`` real modes of ``(K_s, M)`` by ``eigsh(K_s, k, M, sigma=0)``, projection of
``M, D, K_s + mu K_f`` on them, dense quadratic eigenproblem (first-order form), and
confirmation of every unstable projected eigenvalue on the full model by ``eigs`` on the complex
first-order pencil ``A z = lambda B z``, ``A = [[0, I], [-K, -D]]``, ``B = blockdiag(I, M)``,
with ``sigma`` = the projected eigenvalue.

Model (2-D, plane stress, in-plane vibration, SI units; all numbers are the constants below)
---------------------------------------------------------------------------------------------
Disc: annulus ``R_IN = 0.08 m`` (hub, clamped) to ``R_OUT = 0.15 m``, plane-stress thickness
``THICK = 0.02 m``, steel ``E = 210e9 Pa``, ``nu = 0.3``, ``rho = 7850 kg/m^3``. Structured polar
mesh of ``NR_DISC`` x ``NT_DISC`` bilinear quads (``ElementVector(ElementQuad1())``); node
``i * NT_DISC + j`` sits at ``(r_i, theta_j)``, ``r_i = R_IN + i (R_OUT - R_IN) / NR_DISC``,
``theta_j = 2 pi j / NT_DISC``, and element ``(i, j)`` connects ``theta_j`` to
``theta_{(j+1) % NT_DISC}`` so that the ring closes periodically. The nodes of ring ``i = 0``
(r = R_IN) are clamped: their DOFs are removed (condensed out), not kept as zero rows.

Pad: annular sector of friction material, ``r`` from ``R_OUT`` to ``R_OUT + PAD_DEPTH``
(``PAD_DEPTH = 0.012 m``), angles ``theta_j`` for ``j = -PAD_HALF_ELEMS .. PAD_HALF_ELEMS``
(so its nodes match the disc's angular grid; 2 * 22 elements of 0.9 deg = 39.6 deg, arc
length 0.104 m at the rim), ``NR_PAD`` elements through the depth, same thickness,
``E_PAD = 5e9 Pa``, ``NU_PAD = 0.25``, ``RHO_PAD = 2500 kg/m^3``. Pad node
``i * (2 PAD_HALF_ELEMS + 1) + (j + PAD_HALF_ELEMS)``; ring ``i = 0`` is the friction face
(r = R_OUT), ring ``i = NR_PAD`` the back plate.

Stiffness: ``skfem.models.elasticity.linear_elasticity(lam*, G)`` times the thickness, with
``lam, G = lame_parameters(E, nu)`` and the plane-stress conversion
``lam* = 2 lam G / (lam + 2 G)``; consistent mass ``rho * THICK * dot(u, v)``.

Caliper (anchor): every back-plate pad node is tied to ground by a radial and a tangential
spring of stiffness ``K_ANCHOR = 1e6 N/m`` (half of it at the two end nodes: tributary length).

Contact: each friction-face pad node is paired with its nearest disc rim node (here they are
coincident); a spring ``K_C = 2e6 N/m`` per pair (half at the two end pairs) acts along the
radial unit vector ``n`` of the disc node: normal force increment ``N = k_c g``,
``g = n . (u_disc - u_pad)`` (compression increment). Friction: the disc rotates in the
direction ``t = (-sin theta, cos theta)`` (counter-clockwise); the friction force on the disc
node is ``-mu N t`` (it opposes the sliding), the force on the pad node is ``+mu N t``. Moved to
the left-hand side this gives ``K(mu) = K_s + mu K_f`` with, per pair,
``K_f[t_disc, :] += k_c [n^T, -n^T]`` and ``K_f[t_pad, :] -= k_c [n^T, -n^T]``, i.e. the
tangential rows (disc +, pad -) times the normal-gap row times ``k_c``, written in the global
x/y DOFs (``t_disc . u_disc`` expands over ux, uy). ``K_f`` is unsymmetric (a follower force)
and makes pairs of modes merge and flutter as ``mu`` grows. The model is mirror-symmetric
about the x axis, so reversing the rotation (``t -> -t``) gives the same spectrum.
``K_s`` = disc + pad + anchor springs + contact-normal springs (symmetric positive definite).

Damping: Rayleigh, ``D = ALPHA M + BETA K_s`` with ``ALPHA = 10 1/s`` and ``BETA = 1e-8 s``
(modal damping ratio ``zeta = ALPHA / (2 w) + BETA w / 2``, about 3.3e-4 at 6.8 kHz), so the
flutter mode only becomes unstable above a critical ``mu`` (about 0.343 here).

Reference friction coefficient for the check and the README: ``MU_REF = 0.4``. Result (40 real
modes, 4.1..29.7 kHz): the real modes at 6526 and 7088 Hz merge at mu ~ 0.343; at mu = 0.4 the
unstable mode is 6811.6 Hz with growth rate +1095 1/s. It is pad-dominated (99 % of the kinetic
energy in the pad): the in-plane modes of the clamped steel disc start at 7.5 kHz (torsion, which
cannot flutter with a normal-only contact) and 9.5 kHz (first doublet), so the springs
``K_C``, ``K_ANCHOR`` were tuned to put the pad modes in the 1-8 kHz band.

In general, with a commercial FE code, ``K_f`` is obtained from two stiffness exports of the
same mesh: ``K_f = (K(mu0) - K(0)) / mu0`` (and ``K_s = K(0)``).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import time

# Single-threaded BLAS by default (set before numpy is imported): the matrices are small, and on
# a shared 2-core machine threaded OpenBLAS made the run ~10x slower (24 s instead of 2.4 s).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np
import scipy.io
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, ElementQuad1, ElementVector, MeshQuad1, asm
from skfem.helpers import dot
from skfem.models.elasticity import lame_parameters, linear_elasticity

HERE = pathlib.Path(__file__).resolve().parent
OUT = HERE / "fe_disc_brake"

# --- geometry, material (SI) ---
R_IN = 0.08  # m, hub radius (clamped)
R_OUT = 0.15  # m, disc rim radius
THICK = 0.02  # m, plane-stress thickness (disc and pad)
E_DISC, NU_DISC, RHO_DISC = 210e9, 0.3, 7850.0  # Pa, -, kg/m^3 (steel)
PAD_DEPTH = 0.012  # m, radial depth of the pad
E_PAD, NU_PAD, RHO_PAD = 5e9, 0.25, 2500.0  # Pa, -, kg/m^3 (friction material)

# --- mesh density ---
NR_DISC = 20  # elements through the disc width
NT_DISC = 400  # elements around the disc (0.9 deg each)
NR_PAD = 4  # elements through the pad depth
PAD_HALF_ELEMS = 22  # pad spans theta_j, j = -22..22 (39.6 deg)

# --- springs, damping, friction ---
K_C = 2e6  # N/m, contact-normal spring per pad/disc node pair
K_ANCHOR = 1e6  # N/m, pad back-plate to ground, per node, radial and tangential
ALPHA = 10.0  # 1/s, Rayleigh mass coefficient
BETA = 1e-8  # s, Rayleigh stiffness coefficient
MU_REF = 0.4  # friction coefficient used by the check / README

# --- CEA check ---
N_REAL_MODES = 40
F_BAND_HZ = (1000.0, 8000.0)
MTX_PRECISION = 10


def _plane_stress_elasticity(E: float, nu: float):
    lam, G = lame_parameters(E, nu)
    return linear_elasticity(2.0 * lam * G / (lam + 2.0 * G), G)


@BilinearForm
def _mass(u, v, w):
    return dot(u, v)


def _polar_mesh(radii: np.ndarray, thetas: np.ndarray, periodic: bool) -> MeshQuad1:
    nr, nt = len(radii), len(thetas)
    R, T = np.meshgrid(radii, thetas, indexing="ij")  # node i * nt + j
    p = np.vstack([(R * np.cos(T)).ravel(), (R * np.sin(T)).ravel()])
    i, j = np.meshgrid(np.arange(nr - 1), np.arange(nt if periodic else nt - 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    j1 = (j + 1) % nt
    # (r_i, th_j), (r_i+1, th_j), (r_i+1, th_j+1), (r_i, th_j+1): counter-clockwise in x, y
    t = np.vstack([i * nt + j, (i + 1) * nt + j, (i + 1) * nt + j1, i * nt + j1])
    return MeshQuad1(p, t)


def _assemble_region(mesh: MeshQuad1, E: float, nu: float, rho: float):
    basis = Basis(mesh, ElementVector(ElementQuad1()))
    K = asm(_plane_stress_elasticity(E, nu), basis) * THICK
    M = asm(_mass, basis) * (rho * THICK)
    nd = basis.nodal_dofs  # (2, n_nodes): ux, uy DOF of every node
    return K.tocsr(), M.tocsr(), nd


def _contact(jp, disc, pad, ndd, ndp, gdisc, gpad, n: int):
    """Anchor springs, contact-normal springs (into K_s) and the friction coupling K_f."""
    n_pt = len(jp)
    end_w = np.ones(n_pt)
    end_w[[0, -1]] = 0.5  # tributary length of the end nodes
    rows, cols, vals = [], [], []  # spring / friction triplets
    frows, fcols, fvals = [], [], []

    # anchors: back-plate nodes to ground, radial and tangential (isotropic in x, y)
    back = NR_PAD * n_pt + np.arange(n_pt)
    for k, node in enumerate(back):
        for c in range(2):
            g = gpad[ndp[c, node]]
            rows.append(g), cols.append(g), vals.append(K_ANCHOR * end_w[k])

    # contact pairs: friction-face pad node <-> nearest disc rim node
    rim = (NR_DISC) * NT_DISC + np.arange(NT_DISC)
    face = np.arange(n_pt)
    pairs = []
    for k, pnode in enumerate(face):
        d2 = ((disc.p[:, rim] - pad.p[:, [pnode]]) ** 2).sum(axis=0)
        dnode = rim[np.argmin(d2)]
        pairs.append((dnode, pnode))
        x, y = disc.p[:, dnode]
        th = np.arctan2(y, x)
        nvec = np.array([np.cos(th), np.sin(th)])
        tvec = np.array([-np.sin(th), np.cos(th)])
        kc = K_C * end_w[k]
        gd = [gdisc[ndd[c, dnode]] for c in range(2)]
        gp = [gpad[ndp[c, pnode]] for c in range(2)]
        # gap row: g = n . (u_disc - u_pad)
        gap_idx = gd + gp
        gap_val = np.concatenate([nvec, -nvec])
        for a in range(4):  # normal spring: kc * gap^T gap
            for b in range(4):
                rows.append(gap_idx[a]), cols.append(gap_idx[b]), vals.append(kc * gap_val[a] * gap_val[b])
        # friction: disc tangential rows +kc * t * gap, pad tangential rows -kc * t * gap
        for c in range(2):
            for b in range(4):
                frows.append(gd[c]), fcols.append(gap_idx[b]), fvals.append(kc * tvec[c] * gap_val[b])
                frows.append(gp[c]), fcols.append(gap_idx[b]), fvals.append(-kc * tvec[c] * gap_val[b])

    K_spr = sp.coo_matrix((vals, (rows, cols)), shape=(n, n))
    K_f = sp.coo_matrix((fvals, (frows, fcols)), shape=(n, n)).tocsr()
    return K_spr, K_f, pairs


def build_model() -> dict:
    """Assemble the global matrices; returns a dict with M, D, K_s, K_f, names, xy."""
    # disc
    r_disc = np.linspace(R_IN, R_OUT, NR_DISC + 1)
    th_disc = 2.0 * np.pi * np.arange(NT_DISC) / NT_DISC
    disc = _polar_mesh(r_disc, th_disc, periodic=True)
    Kd, Md, ndd = _assemble_region(disc, E_DISC, NU_DISC, RHO_DISC)
    # pad
    jp = np.arange(-PAD_HALF_ELEMS, PAD_HALF_ELEMS + 1)
    r_pad = np.linspace(R_OUT, R_OUT + PAD_DEPTH, NR_PAD + 1)
    pad = _polar_mesh(r_pad, 2.0 * np.pi * jp / NT_DISC, periodic=False)
    Kp, Mp, ndp = _assemble_region(pad, E_PAD, NU_PAD, RHO_PAD)

    # global DOF order: free disc DOFs (node by node, ux then uy), then all pad DOFs
    n_disc_nodes, n_pad_nodes = disc.p.shape[1], pad.p.shape[1]
    free_nodes = np.arange(NT_DISC, n_disc_nodes)  # ring 0 (r = R_IN) clamped
    disc_dofs = ndd[:, free_nodes].T.ravel()  # local disc DOFs kept, in global order
    pad_dofs = ndp.T.ravel()
    nf = len(disc_dofs)
    n = nf + len(pad_dofs)
    gdisc = -np.ones(Kd.shape[0], dtype=int)
    gdisc[disc_dofs] = np.arange(nf)
    gpad = np.empty(Kp.shape[0], dtype=int)
    gpad[pad_dofs] = nf + np.arange(len(pad_dofs))

    def embed(A, local, glob):
        A = A[local][:, local].tocoo()
        return sp.coo_matrix((A.data, (glob[A.row], glob[A.col])), shape=(n, n))

    K_s = embed(Kd, disc_dofs, np.arange(nf)) + embed(Kp, pad_dofs, nf + np.arange(len(pad_dofs)))
    M = embed(Md, disc_dofs, np.arange(nf)) + embed(Mp, pad_dofs, nf + np.arange(len(pad_dofs)))

    K_spr, K_f, pairs = _contact(jp, disc, pad, ndd, ndp, gdisc, gpad, n)
    K_s = (K_s + K_spr).tocsr()
    M = M.tocsr()
    for A in (K_s, K_f, M):
        A.sum_duplicates()
        A.eliminate_zeros()
    # symmetrise exactly (assembly round-off) so that 'symmetric' Matrix Market storage is exact
    K_s = ((K_s + K_s.T) * 0.5).tocsr()
    M = ((M + M.T) * 0.5).tocsr()
    D = (ALPHA * M + BETA * K_s).tocsr()

    names, xy = [], []
    for node in free_nodes:
        for c, lab in enumerate(("ux", "uy")):
            names.append(f"disc_n{node}.{lab}")
            xy.append(disc.p[:, node])
    for node in range(n_pad_nodes):
        for c, lab in enumerate(("ux", "uy")):
            names.append(f"pad_n{node}.{lab}")
            xy.append(pad.p[:, node])
    return dict(M=M, D=D, K_s=K_s, K_f=K_f, names=names, xy=np.array(xy), n_pairs=len(pairs),
                n_disc=nf, n_pad=len(pad_dofs))


def _projected_cea(Mr, Dr, Kr):
    """Eigenvalues of the projected (dense) quadratic problem, first-order form."""
    m = Mr.shape[0]
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-Kr, -Dr]])
    B = scipy.linalg.block_diag(np.eye(m), Mr)
    return scipy.linalg.eigvals(A, B)


def _full_eig_near(M, D, K, sigma: complex, k: int = 3):
    """Eigenpairs of A z = lambda B z nearest sigma, A = [[0, I], [-K, -D]], B = diag(I, M).

    ``eigs`` runs on the complex 2n x 2n pencil in shift-invert mode; the operator
    ``(A - sigma B)^-1`` is applied exactly through the n x n factorisation of
    ``Q = K + sigma D + sigma^2 M`` (for z = [x; v], r = [r1; r2]:
    ``x = -Q^-1 (r2 + (D + sigma M) r1)``, ``v = r1 + sigma x``), much cheaper than an LU of the
    2n x 2n shifted pencil. Also returns the relative residual
    ``|(lambda^2 M + lambda D + K) x| / (|lambda^2| |M x| + |lambda| |D x| + |K x|)``.
    """
    n = M.shape[0]
    I = sp.identity(n, format="csr")
    A = sp.bmat([[None, I], [-K, -D]], format="csr").astype(complex)
    B = sp.block_diag([I, M], format="csr").astype(complex)
    DsM = (D + sigma * M).astype(complex).tocsr()
    # symmetric-pattern ordering without pivoting: ~50x faster than SuperLU's default for this
    # complex matrix; the eigenpair residual is checked by the caller
    lu = spla.splu((K + sigma * D + sigma**2 * M).astype(complex).tocsc(), permc_spec="MMD_AT_PLUS_A",
                   diag_pivot_thresh=0.0, options=dict(SymmetricMode=True))

    def opinv(r):
        r = np.asarray(r).ravel()
        x = -lu.solve(r[n:] + DsM @ r[:n])
        return np.concatenate([x, r[:n] + sigma * x])

    op = spla.LinearOperator((2 * n, 2 * n), matvec=opinv, dtype=complex)
    lam, Z = spla.eigs(A, k=k, M=B, sigma=sigma, OPinv=op, v0=np.ones(2 * n, dtype=complex))
    i = np.argmin(np.abs(lam - sigma))
    l, x = lam[i], Z[:n, i]
    Mx, Dx, Kx = M @ x, D @ x, K @ x
    res = np.linalg.norm(l**2 * Mx + l * Dx + Kx) / (
        abs(l) ** 2 * np.linalg.norm(Mx) + abs(l) * np.linalg.norm(Dx) + np.linalg.norm(Kx))
    return l, x, res


def _unstable_in_band(lam):
    lam = lam[(lam.imag > 0) & (lam.real > 0)]
    f = lam.imag / (2 * np.pi)
    lam = lam[(f >= F_BAND_HZ[0]) & (f <= F_BAND_HZ[1])]
    return lam[np.argsort(-lam.real)]


def cea(mats: dict, names: list[str], mu: float = MU_REF, verbose: bool = True) -> dict:
    M, D, K_s, K_f = mats["M"], mats["D"], mats["K_s"], mats["K_f"]
    t0 = time.perf_counter()
    w2, V = spla.eigsh(K_s.tocsc(), N_REAL_MODES, M.tocsc(), sigma=0, which="LM",
                       v0=np.ones(M.shape[0]))  # fixed start vector: deterministic
    order = np.argsort(w2)
    w2, V = w2[order], V[:, order]
    f_real = np.sqrt(w2) / (2 * np.pi)
    K = (K_s + mu * K_f).tocsr()
    Mr, Dr, Ksr, Kfr = (V.T @ (A @ V) for A in (M, D, K_s, K_f))  # projection on the real modes
    lam_p = _projected_cea(Mr, Dr, Ksr + mu * Kfr)
    unstable = _unstable_in_band(lam_p)

    def n_unstable(m):  # projected count of unstable modes in the band at friction m
        return len(_unstable_in_band(_projected_cea(Mr, Dr, Ksr + m * Kfr)))

    lo, hi = 0.0, mu  # critical mu (projected) of the band, by bisection
    if n_unstable(hi):
        for _ in range(20):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if n_unstable(mid) else (mid, hi)
    res = dict(mu=mu, n_modes=N_REAL_MODES, f_real=f_real, mu_crit=hi, modes=[])
    if verbose:
        print(f"real modes: {N_REAL_MODES}, {f_real[0]:.0f} .. {f_real[-1]:.0f} Hz "
              f"(cutoff {f_real[-1] / 1e3:.1f} kHz)")
        print(f"projected: {len(unstable)} unstable mode(s) in {F_BAND_HZ[0]:.0f}..{F_BAND_HZ[1]:.0f} Hz "
              f"at mu = {mu}; critical mu (projected) = {hi:.4f}")
    for lp in unstable:
        lf, z, resid = _full_eig_near(M, D, K, lp)
        top = np.argsort(-np.abs(z))[:5]
        e = np.real(np.conj(z) * (M @ z))  # kinetic-energy density per DOF
        disc_share = e[[nm.startswith("disc") for nm in names]].sum() / e.sum()
        amp = np.abs(z) / np.abs(z).max()
        m = dict(lam_proj=lp, lam_full=lf, rel_diff=abs(lp - lf) / abs(lf),
                 f_hz=lf.imag / (2 * np.pi), growth=lf.real, disc_share=disc_share, resid=resid,
                 top=[(names[i], amp[i]) for i in top])
        res["modes"].append(m)
        if verbose:
            print(f"  lambda_proj = {lp.real:+.4f} {lp.imag:+.4f}j   lambda_full = {lf.real:+.4f} {lf.imag:+.4f}j")
            print(f"    f = {m['f_hz']:.2f} Hz, growth rate = {m['growth']:.3f} 1/s, "
                  f"|proj - full| / |full| = {m['rel_diff']:.2e}, full residual {resid:.1e}")
            print(f"    kinetic energy share: disc {disc_share:.3f}, pad {1 - disc_share:.3f}")
            print("    largest DOFs: " + ", ".join(f"{nm} ({a:.2f})" for nm, a in m["top"]))
    res["time_s"] = time.perf_counter() - t0
    return res


def write(model: dict, out: pathlib.Path = OUT) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for key in ("M", "D", "K_s"):
        scipy.io.mmwrite(out / f"{key}.mtx", model[key].tocoo(), symmetry="symmetric",
                         precision=MTX_PRECISION,
                         comment=f"{key} of the fe_disc_brake model, see make_fe_disc_brake.py")
    scipy.io.mmwrite(out / "K_f.mtx", model["K_f"].tocoo(), symmetry="general", precision=MTX_PRECISION,
                     comment="K_f (friction coupling, per unit mu) of the fe_disc_brake model")
    (out / "dof_names.txt").write_text("\n".join(model["names"]) + "\n")
    lines = ["dof,x_m,y_m"] + [f"{nm},{x:.9g},{y:.9g}" for nm, (x, y) in zip(model["names"], model["xy"])]
    (out / "coordinates.csv").write_text("\n".join(lines) + "\n")


def read(out: pathlib.Path = OUT) -> tuple[dict, list[str]]:
    mats = {k: sp.csr_matrix(scipy.io.mmread(out / f"{k}.mtx")) for k in ("M", "D", "K_s", "K_f")}
    return mats, (out / "dof_names.txt").read_text().split()


def write_readme(model: dict, res: dict, out: pathlib.Path = OUT) -> None:
    n = model["M"].shape[0]
    m = res["modes"][0]
    text = f"""# fe_disc_brake: in-plane disc/pad FE model (scikit-fem), generated by `python problems/data/make_fe_disc_brake.py`
Plane-stress steel annulus 0.08-0.15 m clamped at the hub + friction-material pad on the rim, anchor and contact springs (all data: the script docstring).
Equations: `M u'' + D u' + (K_s + mu K_f) u = 0`; {n} DOFs ({model['n_disc']} disc, {model['n_pad']} pad, {model['n_pairs']} contact pairs), nnz: M {model['M'].nnz}, D {model['D'].nnz}, K_s {model['K_s'].nnz}, K_f {model['K_f'].nnz} (M, D, K_s stored symmetric).
DOF order/names: `dof_names.txt` (`region_n<node>.ux|uy`); node positions: `coordinates.csv`. D = {ALPHA:g} M + {BETA:g} K_s (Rayleigh).
CEA at mu = {res['mu']}: unstable mode f = {m['f_hz']:.1f} Hz, growth rate {m['growth']:.1f} 1/s (lambda = {m['lam_full'].real:.2f} + {m['lam_full'].imag:.1f}j), critical mu ~ {res['mu_crit']:.3f} ({res['n_modes']} real modes up to {res['f_real'][-1] / 1e3:.1f} kHz; projected vs full relative difference {m['rel_diff']:.1e}).
From two stiffness exports of a commercial FE code (same mesh): `K_s = K(0)`, `K_f = (K(mu0) - K(0)) / mu0`.
"""
    (out / "README.md").write_text(text)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="print the complex eigenvalue analysis (always run, on the files as read back, "
                         "for the README)")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    model = build_model()
    n = model["M"].shape[0]
    print(f"model: {n} DOFs ({model['n_disc']} disc, {model['n_pad']} pad), {model['n_pairs']} contact pairs; "
          f"nnz M {model['M'].nnz}, D {model['D'].nnz}, K_s {model['K_s'].nnz}, K_f {model['K_f'].nnz}")
    write(model)
    mats, names = read()  # the CEA (and README) always use the exported files, as read back
    res = cea(mats, names, verbose=args.check)
    if not res["modes"]:
        raise SystemExit(f"no unstable mode in {F_BAND_HZ} Hz at mu = {MU_REF}: retune the model")
    write_readme(model, res)
    m = res["modes"][0]
    size = sum(f.stat().st_size for f in OUT.iterdir()) / 1e6
    print(f"wrote {OUT} ({size:.1f} MB); mu = {MU_REF}: unstable {m['f_hz']:.1f} Hz, "
          f"growth {m['growth']:.1f} 1/s; {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
