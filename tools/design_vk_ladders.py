#!/usr/bin/env python3
"""Design the "accurate" von Kármán shaping ladders of squall (crates/squall/src/vk_ladder.rs).

For a component with one-sided temporal PSD  Φ(ω) = σ² (2T/π) g(ωT)  (T = L/V for u, v, w;
T = τ_p = 4b/(πV) for p with g = 1/(1 + x²)), the discrete filter driven by unit normals
must satisfy |H(e^{jθ})|² = (2/β) g(θ/β) on 0 ≤ θ = ωΔt ≤ π, β = Δt/T (the in-band
spectrum, no aliasing).  H is the bilinear (Tustin) image of a continuous prototype
H_c(s) = K Π (s + z_i)/(s + p_i) (s in units of 1/T, real poles and zeros); the bilinear map
takes x_c ∈ [0, ∞) onto θ ∈ [0, π) with x = (2/β) arctan(β x_c/2), so H_c is fitted to the
pre-warped target (2/β) g((2/β) arctan(β x_c/2)).

The fit: least squares on log|H_c|² over 460 log-spaced x_c in [1e-4, 1e7/β] with a few
reweighting passes towards minimax, continued over log10 β from -5 to 2 in steps of 0.1
with bounds on the poles and zeros and a weak ridge towards the previous grid point (so the coefficients vary smoothly and
linear interpolation in log10 β between grid points stays accurate: checked at the
midpoints, below).  Stored: ln p_i, ln z_i and ln(K/√(2/β)).

Run:  python3 tools/design_vk_ladders.py > t.rs && rustfmt --edition 2024 t.rs
      && mv t.rs crates/squall/src/ladder_table.rs
The table's first line records the CRC-32 of this script; a test (crates/squall/tests/
generated.rs) fails when the script changes and the table is not made again.
"""
import sys
import numpy as np
from scipy.optimize import least_squares

A = 1.338985279065279  # Γ(1/3)/(√π Γ(5/6))
N = 8
LOG_BETA = np.round(np.arange(-5.0, 2.0001, 0.1), 10)


def g_u(x):
    return (1 + (A * x) ** 2) ** (-5 / 6)


def g_vw(x):
    y = (A * x) ** 2
    return 0.5 * (1 + 8 / 3 * y) / (1 + y) ** (11 / 6)


def g_fo(x):
    return 1 / (1 + x ** 2)


def grid(beta):
    # beyond the upper bound of the roots (1e5/β) so that a root parked there is seen up
    # to Nyquist
    return np.logspace(-4, np.log10(1e7 / beta), 460)


def log_target(g, beta, xc):
    x = (2 / beta) * np.arctan(beta * xc / 2)
    return np.log(g(x))  # normalised by 2/β


def log_h2(th, xc):
    p, z = np.exp(th[:N]), np.exp(th[N:2 * N])
    s2 = xc[:, None] ** 2
    return 2 * th[2 * N] + np.sum(np.log(s2 + z ** 2) - np.log(s2 + p ** 2), axis=1)


def fit(g, beta, th0, ridge):
    xc = grid(beta)
    lt = log_target(g, beta, xc)
    w = np.ones_like(xc)

    def res(th):
        r = (log_h2(th, xc) - lt) * np.sqrt(w)
        return np.concatenate([r, ridge * (th - th0)])

    # poles and zeros kept within [1e-2, 1e5/β] (a pair the fit does not need parks at a
    # bound, cancelling itself, instead of drifting to over- or underflow)
    lo = np.full(2 * N + 1, np.log(1e-2))
    hi = np.full(2 * N + 1, np.log(1e5 / beta))
    lo[2 * N], hi[2 * N] = -np.inf, np.inf
    th = np.clip(th0, lo + 1e-9, hi - 1e-9)
    for _ in range(5):
        th = least_squares(res, th, method="trf", bounds=(lo, hi), max_nfev=4000).x
        e = np.abs(log_h2(th, xc) - lt)
        w = 0.05 + (e / e.max())
    e = np.abs(log_h2(th, xc) - lt)
    return th, e.max()


def initial(family, beta):
    lo, hi = np.log(0.7), np.log(3 / beta)
    if family == "fo":
        lp = np.concatenate([[0.0], np.linspace(np.log(0.3 / beta), np.log(30 / beta), N - 1)])
        lz = np.concatenate([[np.log(1e3 / beta)], lp[1:] + 0.4])
    else:
        slope = 11 / 12 if family == "vw" else 5 / 6
        lp = np.linspace(lo, hi, N)
        lz = lp + slope * (lp[1] - lp[0])
        if family == "vw":
            lz = np.concatenate([[np.log(1 / (np.sqrt(8 / 3) * A))], lz[:-1]])
    return np.concatenate([lp, lz, [0.0]])


def check(g, beta, th):
    xc = grid(beta)
    return np.abs(log_h2(th, xc) - log_target(g, beta, xc)).max()


def main():
    out = []
    worst = {}
    for family, g in [("u", g_u), ("vw", g_vw), ("fo", g_fo)]:
        rows = []
        th = None
        for lb in LOG_BETA:
            beta = 10 ** lb
            if th is None:
                th0 = initial(family, beta)
                th0[2 * N] = 0.5 * (log_target(g, beta, np.array([1e-4]))[0] - log_h2(th0, np.array([1e-4]))[0])
                th, _ = fit(g, beta, th0, 0.0)
                th, e = fit(g, beta, th, 0.0)
            else:
                th, e = fit(g, beta, th, 1e-3)
            rows.append(th.copy())
            print(f"{family} log10β = {lb:+.1f}: max |Δ ln|H|²| = {e:.4f}", file=sys.stderr)
        rows = np.array(rows)
        # midpoints, with linear interpolation as the library does it
        mid = 0.0
        for k in range(len(LOG_BETA) - 1):
            lb = 0.5 * (LOG_BETA[k] + LOG_BETA[k + 1])
            mid = max(mid, check(g, 10 ** lb, 0.5 * (rows[k] + rows[k + 1])))
        grid_err = max(check(g, 10 ** lb, r) for lb, r in zip(LOG_BETA, rows))
        worst[family] = (grid_err, mid)
        print(f"{family}: worst at grid points {grid_err:.4f}, at midpoints {mid:.4f}", file=sys.stderr)
        out.append((family, rows))
    import zlib
    crc = zlib.crc32(open(__file__, "rb").read())
    print(f"// Generated by tools/design_vk_ladders.py (CRC-32 of the script 0x{crc:08x}); do not edit by hand.")
    print("#![allow(clippy::excessive_precision)] // the script writes round-trip digits")
    print("//")
    for f, (a, b) in worst.items():
        print(f"// {f}: max |Δ ln|H|²| {a:.4f} at the grid points, {b:.4f} at the midpoints (linear interpolation)")
    print()
    print(f"/// log10(Δt/T) of the first grid point.\npub(crate) const LOG10_BETA_MIN: f64 = {LOG_BETA[0]:.1f};")
    print(f"/// Grid step in log10(Δt/T).\npub(crate) const LOG10_BETA_STEP: f64 = 0.1;")
    print(f"/// Grid points.\npub(crate) const GRID: usize = {len(LOG_BETA)};")
    print(f"/// Sections per ladder.\npub(crate) const SECTIONS: usize = {N};")
    names = {"u": "LONGITUDINAL", "vw": "LATERAL", "fo": "FIRST_ORDER"}
    for family, rows in out:
        print(f"/// `[ln p_1..p_{N}, ln z_1..z_{N}, ln(K/√(2/β))]` per grid point, family {family}.")
        print("#[rustfmt::skip] // one grid point a line")
        print(f"pub(crate) static {names[family]}: [[f64; {2 * N + 1}]; {len(LOG_BETA)}] = [")
        for r in rows:
            print("    [" + ", ".join(f"{v:.17e}" for v in r) + "],")
        print("];")


if __name__ == "__main__":
    main()
