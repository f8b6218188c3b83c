#!/usr/bin/env python3
"""Evaluation probe for issue 12 (not part of the crate): PCG with pyamg
smoothed aggregation on a stiffness exported by `cargo bench --bench
export_stiffness -- N OUT`.

Usage: pyamg_eval.py OUT [--direct]

Reads OUT.mtx (free-dof K, symmetric lower), OUT.rhs, OUT.xyz (one free node a
line; node k owns equations 3k..3k+2). Preconditioner: smoothed aggregation on
3x3 nodal blocks (BSR), near-null space B = the six rigid-body modes (three
translations, three rotations about the centroid). Accelerator: CG, stopping
at ||b - Ax|| / ||b|| <= 1e-10. Prints setup s, solve s, iterations, the true
final relative residual, the hierarchy and the operator complexity; with
--direct also the relative difference to scipy's splu solution (a separate
run, so peak memory of the AMG run stays its own).
"""
import sys
import time

import numpy as np
import scipy.io
import scipy.sparse as sp


def load(prefix):
    lo = scipy.io.mmread(prefix + ".mtx")  # symmetric: mmread mirrors it
    a = sp.csr_matrix(lo)
    b = np.loadtxt(prefix + ".rhs", skiprows=2)
    xyz = np.loadtxt(prefix + ".xyz", ndmin=2)
    return a, b, xyz


def rigid_body_modes(xyz):
    n = xyz.shape[0]
    c = xyz - xyz.mean(axis=0)
    # Scale rotations to the size of the specimen so the six columns are alike.
    c /= np.abs(c).max()
    x, y, z = c[:, 0], c[:, 1], c[:, 2]
    B = np.zeros((3 * n, 6))
    for a in range(3):
        B[a::3, a] = 1.0
    # rotation about x: (0, -z, y); about y: (z, 0, -x); about z: (-y, x, 0)
    B[1::3, 3], B[2::3, 3] = -z, y
    B[0::3, 4], B[2::3, 4] = z, -x
    B[0::3, 5], B[1::3, 5] = -y, x
    return B


def main():
    prefix = sys.argv[1]
    t0 = time.perf_counter()
    a, b, xyz = load(prefix)
    t_load = time.perf_counter() - t0
    assert a.shape[0] == 3 * xyz.shape[0]
    nnz_full = a.nnz
    print(f"unknowns {a.shape[0]}, non-zeros (full) {nnz_full}, "
          f"lower {(nnz_full + a.shape[0]) // 2}, load {t_load:.1f} s")
    if "--direct" in sys.argv:
        import scipy.sparse.linalg as sla
        t0 = time.perf_counter()
        xd = sla.splu(a.tocsc()).solve(b)
        print(f"splu {time.perf_counter() - t0:.2f} s")
    import pyamg
    t0 = time.perf_counter()
    abs_ = sp.bsr_matrix(a, blocksize=(3, 3))
    B = rigid_body_modes(xyz)
    ml = pyamg.smoothed_aggregation_solver(abs_, B=B, symmetry="symmetric",
                                           max_coarse=500)
    t_setup = time.perf_counter() - t0
    res = []
    t0 = time.perf_counter()
    x = ml.solve(b, tol=1e-10, accel="cg", maxiter=500, residuals=res)
    t_solve = time.perf_counter() - t0
    rr = np.linalg.norm(b - a @ x) / np.linalg.norm(b)
    print(ml)
    print(f"pyamg {pyamg.__version__}: setup {t_setup:.2f} s, solve {t_solve:.2f} s, "
          f"iterations {len(res) - 1}, relative residual {rr:.2e}, "
          f"operator complexity {ml.operator_complexity():.2f}")
    if "--direct" in sys.argv:
        print(f"|x - x_splu| / |x_splu| = {np.linalg.norm(x - xd) / np.linalg.norm(xd):.2e}")


if __name__ == "__main__":
    main()
