#!/usr/bin/python3
"""Speed against error of the two-field steady solver, with an independent scipy peer.

The problem is examples/continuum/surface.toml at Gamma = 2.2 (kappa = 1e-3, L = 10,
phi_bar = 0.62, kappa_phi = 0): its exact answer (equal areas on the constant-pressure curve,
exact Pi) comes from examples/continuum/surface_example.py. The rows are
  * rheoband predict (two_field, no bootstrap) at several cell counts: the solver's own
    wall_seconds and its error against the exact answer;
  * scipy's solve_bvp on the same half period, written from the formula (not from the grid):
    states g, g', U = int g, V = int phi_Pi(g; Pi), parameters Sigma and Pi, boundary conditions
    g'(0) = g'(H) = 0, U(0) = V(0) = 0, U(H) = Gamma H, V(H) = phi_bar H.

    /usr/bin/python3 tests/continuum/two_field_peer.py build/release/coupling/rheoband
"""
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_bvp

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "continuum"))
import surface_example as ex  # noqa: E402

RATE, KAPPA, HEIGHT, PHI_BAR = 2.2, 1e-3, 10.0, ex.PHI_BAR


def phi_pi(g, pi):
    # Newton on the formula P(g, phi) = pi (exact for the linear P in one step).
    phi = np.full_like(g, PHI_BAR)
    for _ in range(4):
        dp = (ex.pressure(g, phi + 1e-7) - ex.pressure(g, phi - 1e-7)) / 2e-7
        phi = phi - (ex.pressure(g, phi) - pi) / dp
    return phi


def scipy_peer(exact, nodes, tol):
    half = HEIGHT / 2.0
    y = np.linspace(0.0, half, nodes)
    f = (RATE - exact["rate_low"]) / (exact["rate_high"] - exact["rate_low"])
    w = 2.0 * np.sqrt(KAPPA / 2.0)
    g0 = 0.5 * (exact["rate_low"] + exact["rate_high"]) + 0.5 * (
        exact["rate_high"] - exact["rate_low"]) * np.tanh((f * half - y) / w)
    u0 = np.concatenate([[0.0], np.cumsum(0.5 * (g0[1:] + g0[:-1]) * np.diff(y))])
    v0 = np.concatenate([[0.0], np.cumsum(0.5 * (phi_pi(g0, exact["pressure"])[1:] +
                                                 phi_pi(g0, exact["pressure"])[:-1]) * np.diff(y))])
    x0 = np.vstack([g0, np.gradient(g0, y), u0, v0])

    def rhs(_, x, p):
        sigma, pi = p
        g = x[0]
        phi = phi_pi(g, pi)
        return np.vstack([x[1], (ex.sigma(g, phi) - sigma) / KAPPA, g, phi])

    def bc(a, b, p):
        return np.array([a[1], b[1], a[2], b[2] - RATE * half, a[3], b[3] - PHI_BAR * half])

    t = time.perf_counter()
    sol = solve_bvp(rhs, bc, y, x0, p=[exact["stress"] * 1.01, exact["pressure"] * 1.01],
                    tol=tol, max_nodes=200000)
    wall = time.perf_counter() - t
    sigma, pi = sol.p
    phi_high = phi_pi(np.array([sol.sol(0.0)[0]]), pi)[0]
    return sol.status, wall, sigma, pi, phi_high, sol.x.size


def main():
    rheoband = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build/release/coupling/rheoband")
    exact = ex.exact(RATE)
    print(f"exact: Sigma = {exact['stress']:.12g}, Pi = {exact['pressure']:.12g}, "
          f"phi_high = {exact['phi_high']:.12g}")
    print("| solver | cells or nodes | wall s | rel. error Sigma | rel. error Pi | error phi_high |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for cells in [400, 800, 1600, 3200, 6400, 12800]:
            subprocess.run([rheoband, "predict", str(ROOT / "examples/continuum/surface.toml"),
                            "--set", f"continuum.rates=[{RATE}]", "--set", f"continuum.cells={cells}",
                            "--set", 'continuum.model="two_field"', "--set",
                            "continuum.bootstrap_samples=0", "--out", tmp],
                           check=True, capture_output=True)
            row = json.loads((Path(tmp) / "summary.json").read_text())["predictions"][0]
            print(f"| rheoband two-field KINSOL | {cells} | {row['solver']['wall_seconds']:.3g} | "
                  f"{abs(row['selected_stress'] / exact['stress'] - 1):.2g} | "
                  f"{abs(row['selected_pressure'] / exact['pressure'] - 1):.2g} | "
                  f"{abs(row['phi_high'] - exact['phi_high']):.2g} |")
    for nodes, tol in [(200, 1e-4), (400, 1e-6), (800, 1e-8)]:
        status, wall, sigma, pi, phi_high, used = scipy_peer(exact, nodes, tol)
        print(f"| scipy solve_bvp (tol {tol:g}, status {status}) | {used} | {wall:.3g} | "
              f"{abs(sigma / exact['stress'] - 1):.2g} | {abs(pi / exact['pressure'] - 1):.2g} | "
              f"{abs(phi_high - exact['phi_high']):.2g} |")


if __name__ == "__main__":
    main()
