#!/usr/bin/python3
"""The scipy peer of bench/continuum/continuum_bench.cpp (docs/benchmarks.md).

steady-cubic / steady-bump: scipy.integrate.solve_bvp (4th-order collocation with mesh
refinement) on the same reflection-reduced half period [0, L/2]: g' = p, p' = (sigma(g) - S)/kappa,
q' = g with p = 0 at both ends, q(0) = 0, q(L/2) = Gamma L/2 and the stress S as unknown
parameter; analytic Jacobians; the same tanh lever-rule guess as the C++ solver.
transient: scipy.integrate.solve_ivp(method="BDF") on the same fourth-order momentum-form
discretization as continuum/transient.cpp, with its analytic sparse Jacobian.
transient-spectral: solve_ivp(method="BDF") on the Fourier pseudo-spectral discretization of
continuum/spectral.cpp, with its analytic dense Jacobian (a second peer: the spectral
discretization has no sparse Jacobian, and it is scipy's fastest at 1e-8).

Errors are measured like the C++ side: the steady profile at scipy's own mesh nodes against the
exact tanh (cubic) or a cubic spline of the C++ 40500-cell reference (bump); the transient at the
cell centres against the C++ 40500-cell, rtol 1e-12 reference. Times: best of several repeats.
Usage: /usr/bin/python3 scipy_peer.py MODE REFDIR  (prints JSON lines)
"""
import json
import sys
import time

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_bvp, solve_ivp
from scipy.interpolate import CubicSpline


def best_seconds(run):
    best, total, rep, out = 1e300, 0.0, 0, None
    while rep < 3 or (total < 0.5 and rep < 20):
        t0 = time.perf_counter()
        out = run()
        s = time.perf_counter() - t0
        best, total, rep = min(best, s), total + s, rep + 1
    return best, out


def emit(case, nodes, tol, es, ep, ew, sec, status):
    print(json.dumps({"case": case, "peer": "scipy", "nodes": int(nodes), "tolerance": tol,
                      "stress_error": es, "profile_error": ep, "width_error": ew,
                      "seconds": sec, "status": int(status)}), flush=True)


def steady(case, refdir):
    if case == "steady-cubic":
        kappa = 1e-2
        w = np.sqrt(2 * kappa)
        height, rate = 70 * w, 2.0
        sigma = lambda g: 1.0 + (g - 2.0) ** 3 - (g - 2.0)
        dsigma = lambda g: 3.0 * (g - 2.0) ** 2 - 1.0
        gl, gh, s0 = 1.0, 3.0, 1.0
        exact = lambda y: 2.0 + np.tanh((0.25 * height - y) / w)
        s_ref, w_ref = 1.0, w
    else:
        kappa = 2e-3
        height, rate = 20.0, 3.0
        sigma = lambda g: 0.1 * g + 2.0 * g * np.exp(-g)
        dsigma = lambda g: 0.1 + 2.0 * np.exp(-g) * (1.0 - g)
        with open(f"{refdir}/bump_reference.txt") as f:
            head = f.readline().split()
            s_ref, w_ref = float(head[6]), float(head[8])
            ref = np.loadtxt(f)
        m = len(ref)
        hh = 0.5 * height / m
        yc = (np.arange(m) + 0.5) * hh
        # Mirror three cells at each wall so the spline sees the even extension.
        ys = np.concatenate([-yc[2::-1], yc, height - yc[-1:-4:-1]])
        gs = np.concatenate([ref[2::-1], ref, ref[-1:-4:-1]])
        spline = CubicSpline(ys, gs)
        exact = spline
        # The equal-area pair (as the C++ guess uses it), computed once outside the timing.
        gl, gh, s0 = 0.4896076, 6.2494836, s_ref
    half = 0.5 * height
    wguess = 2 * min(np.sqrt(kappa / dsigma(gl)), np.sqrt(kappa / dsigma(gh)))
    y0pos = (rate - gl) / (gh - gl) * half

    def fun(x, y, p):
        return np.vstack([y[1], (sigma(y[0]) - p[0]) / kappa, y[0]])

    def fun_jac(x, y, p):
        n = x.size
        df = np.zeros((3, 3, n))
        df[0, 1] = 1.0
        df[1, 0] = dsigma(y[0]) / kappa
        df[2, 0] = 1.0
        dp = np.zeros((3, 1, n))
        dp[1, 0] = -1.0 / kappa
        return df, dp

    def bc(ya, yb, p):
        return np.array([ya[1], yb[1], ya[2], yb[2] - rate * half])

    def bc_jac(ya, yb, p):
        a = np.zeros((4, 3)); b = np.zeros((4, 3))
        a[0, 1] = 1; b[1, 1] = 1; a[2, 2] = 1; b[3, 2] = 1
        return a, b, np.zeros((4, 1))

    for nodes in (100, 300, 1000):
        for tol in (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
            x = np.linspace(0, half, nodes)
            t = np.tanh((y0pos - x) / wguess)
            g = 0.5 * (gl + gh) + 0.5 * (gh - gl) * t
            g += rate - np.trapz(g, x) / half
            dg = -0.5 * (gh - gl) / wguess * (1 - t * t)
            q = np.concatenate([[0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(x))])
            q *= rate * half / q[-1]
            y = np.vstack([g, dg, q])

            def run():
                return solve_bvp(fun, bc, x, y, p=[s0 * 1.001], fun_jac=fun_jac, bc_jac=bc_jac,
                                 tol=tol, max_nodes=200000)
            sec, sol = best_seconds(run)
            ep = float(np.max(np.abs(sol.y[0] - exact(sol.x))))
            es = abs(float(sol.p[0]) - s_ref)
            yy = np.linspace(0, half, 40001)
            gg = sol.sol(yy)[0]
            lo, hi = gg.min(), gg.max()
            xx = (2 * gg - hi - lo) / (hi - lo)
            wi = 0.5 * np.trapz(1 - xx * xx, yy)
            emit(case, sol.x.size, tol, es, ep, abs(wi / w_ref - 1), sec, sol.status)


def transient(refdir):
    kappa, height, rho, t_end = 1e-2, 10.0, 1.0, 0.5
    w = np.sqrt(2 * kappa)
    with open(f"{refdir}/transient_reference.txt") as f:
        f.readline()
        ref = np.loadtxt(f)
    kref = len(ref)
    for cells in (180, 300, 500, 900, 1500, 2700, 4500, 8100):
        h = height / cells
        yc = (np.arange(cells) + 0.5) * h
        g0 = 2.0 + 0.9 * (np.tanh((yc - 0.25 * height) / (1.5 * w)) -
                          np.tanh((yc - 0.75 * height) / (1.5 * w)) - 1.0)
        rate = g0.mean()
        u0 = np.concatenate([[0.0], np.cumsum(h * (g0 - rate))[:-1]])
        c2 = np.array([-1, 16, -30, 16, -1]) / (12 * h * h)

        def rates(u):
            return rate + (np.roll(u, -1) - u) / h

        def stress(g):
            d2 = sum(c2[k] * np.roll(g, 2 - k) for k in range(5))
            return 1.0 + (g - 2.0) ** 3 - (g - 2.0) - kappa * d2

        def rhs(t, u):
            s = stress(rates(u))
            return (s - np.roll(s, 1)) / (h * rho)

        # d f / d u = (1/(h rho)) (I - shift) (diag(sigma') - kappa D2) (shift_up - I)/h
        n = cells
        eye = sp.identity(n, format="csc")
        down = sp.csc_matrix((np.ones(n), (np.arange(n), (np.arange(n) - 1) % n)), shape=(n, n))
        up = down.T.tocsc()
        d2 = sum(c2[k] * sp.csc_matrix((np.ones(n), (np.arange(n), (np.arange(n) + k - 2) % n)),
                                       shape=(n, n)) for k in range(5))
        grad = (up - eye) / h
        div = (eye - down) / (h * rho)

        def jac(t, u):
            g = rates(u)
            return (div @ (sp.diags(3.0 * (g - 2.0) ** 2 - 1.0) - kappa * d2) @ grad).tocsc()

        ratio = kref // cells
        for tol in (1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
            atol = tol * 1e-2 * 3.0 * height  # as the C++ side: atol * |g|max * L

            def run():
                return solve_ivp(rhs, (0, t_end), u0, method="BDF", rtol=tol, atol=atol, jac=jac,
                                 t_eval=[t_end])
            sec, sol = best_seconds(run)
            g = rates(sol.y[:, -1])
            ep = float(np.max(np.abs(g - ref[ratio * np.arange(cells) + ratio // 2])))
            emit("transient", cells, tol, 0.0, ep, 0.0, sec, sol.status)


def periodic_lagrange6(ref, height, y):
    """Six-point Lagrange interpolation of the periodic cell-centred reference at y (as C++)."""
    n = len(ref)
    t = y / (height / n) - 0.5
    k0 = np.floor(t).astype(int) - 2
    out = np.zeros_like(y)
    for i in range(6):
        l = np.ones_like(y)
        for j in range(6):
            if j != i:
                l *= (t - (k0 + j)) / (i - j)
        out += l * ref[(k0 + i) % n]
    return out


def transient_spectral(refdir, grids=(108, 180, 200, 216, 240, 256, 270, 300, 324, 360, 400, 540),
                       tols=(1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9,
                             2e-9, 1e-9, 1e-10)):
    """The same Fourier pseudo-spectral discretization as continuum/spectral.cpp (g at the
    points, exact derivatives of the trigonometric interpolant, mean mode of the right-hand side
    zero), solve_ivp(method="BDF") with the analytic dense Jacobian D2 (diag sigma' - kappa D2) / rho
    (the spectral D2 is a dense matrix; BDF factors it with LAPACK)."""
    kappa, height, rho, t_end = 1e-2, 10.0, 1.0, 0.5
    w = np.sqrt(2 * kappa)
    with open(f"{refdir}/transient_reference.txt") as f:
        f.readline()
        ref = np.loadtxt(f)
    for cells in grids:
        h = height / cells
        yc = (np.arange(cells) + 0.5) * h
        g0 = 2.0 + 0.9 * (np.tanh((yc - 0.25 * height) / (1.5 * w)) -
                          np.tanh((yc - 0.75 * height) / (1.5 * w)) - 1.0)
        k2 = (2 * np.pi * np.arange(cells // 2 + 1) / height) ** 2
        mk2 = -k2 / rho
        k4 = kappa * k2 * k2 / rho
        d2 = np.fft.irfft(-k2[:, None] * np.fft.rfft(np.eye(cells), axis=0), n=cells, axis=0)
        d4 = kappa * (d2 @ d2) / rho
        d2r = d2 / rho

        def rhs(t, g):
            sh = np.fft.rfft(1.0 + (g - 2.0) ** 3 - (g - 2.0))
            fh = mk2 * sh - k4 * np.fft.rfft(g)
            fh[0] = 0.0
            return np.fft.irfft(fh, n=cells)

        def jac(t, g):
            return d2r * (3.0 * (g - 2.0) ** 2 - 1.0)[None, :] - d4

        gref = periodic_lagrange6(ref, height, yc)
        for tol in tols:
            atol = tol * 1e-2 * 3.0  # as the C++ side: atol * |g|max (the unknowns are rates)

            def run():
                return solve_ivp(rhs, (0, t_end), g0, method="BDF", rtol=tol, atol=atol, jac=jac,
                                 t_eval=[t_end])
            sec, sol = best_seconds(run)
            g = sol.y[:, -1]
            ep = float(np.max(np.abs(g - gref)))
            emit("transient-spectral", cells, tol, 0.0, ep, 0.0, sec, sol.status)


if __name__ == "__main__":
    mode, refdir = sys.argv[1], sys.argv[2]
    if mode == "transient":
        transient(refdir)
    elif mode == "transient-spectral":
        transient_spectral(refdir)
    else:
        steady(mode, refdir)
