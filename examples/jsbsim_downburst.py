#!/usr/bin/env python3
"""JSBSim's Boeing 747 flown down a 3° ILS approach through squall's SR1 downburst.

Each JSBSim frame: read the aircraft's position, ground velocity and attitude, step a
`squall.Atmosphere` for `scenarios/downburst-sr1.toml` with them, and write the wind into
JSBSim's `atmosphere/gust-{north,east,down}-fps` (JSBSim's own turbulence off, its steady
wind zero), so JSBSim's total wind is squall's. A simple ILS hold (elevator on glide-path
error, throttle on airspeed, both about the trim) flies it. Writes `OUT/jsbsim_sr1.csv` with
squall's wind, the total wind JSBSim reports back, airspeed and height, and
`OUT/jsbsim_sr1.svg`: height, airspeed and wind against the distance along the runway
axis, JSBSim's 747 beside squall-sim's own 747 flown through the same cell
(`squall.run_history`, the `history.csv` of `squall run`; its pilot model, not this ILS
hold). The plot is SVG written with the standard library, so the example needs no plotting
package.

JSBSim's rotational turbulence rates are read-only outputs of its own turbulence model, so
squall's gust gradients (p_g, q_g, r_g) do not reach its aerodynamics: only the linear wind.

    pip install ./crates/squall-py -r tools/requirements-examples.txt
    python examples/jsbsim_downburst.py --out jsbsim-sr1
"""

import argparse
import csv
import math
import pathlib
import sys
from xml.sax.saxutils import escape

import jsbsim

import squall

FT = 0.3048  # m per ft
KT = 1852.0 / 3600.0  # m/s per knot
EARTH_RADIUS_M = 6371000.0  # local flat-earth mapping about the threshold (lat 0, lon 0)
GLIDE_SLOPE_RAD = math.radians(3.0)
AIM_POINT_M = 300.0  # glide-path intercept past the threshold (squall-sim's ILS)

COLUMNS = [
    "t_s",
    "squall_wind_north_m_s",
    "squall_wind_east_m_s",
    "squall_wind_down_m_s",
    "jsbsim_wind_north_m_s",
    "jsbsim_wind_east_m_s",
    "jsbsim_wind_down_m_s",
    "airspeed_m_s",
    "height_m",
]


def glide_path_height_m(north_m):
    """The glide path's height above the runway at `north_m` (threshold at 0, landing north)."""
    return (AIM_POINT_M - north_m) * math.tan(GLIDE_SLOPE_RAD)


def start(start_north_m, airspeed_kt):
    """A trimmed B747 on the glide path, gear and flaps down, heading north."""
    fdm = jsbsim.FGFDMExec(None)  # the aircraft that ship with the jsbsim wheel
    fdm.set_debug_level(0)
    fdm.load_model("B747")
    fdm["ic/lat-geod-deg"] = math.degrees(start_north_m / EARTH_RADIUS_M)
    fdm["ic/long-gc-deg"] = 0.0
    fdm["ic/h-agl-ft"] = glide_path_height_m(start_north_m) / FT
    fdm["ic/vc-kts"] = airspeed_kt
    fdm["ic/gamma-deg"] = -3.0
    fdm["ic/psi-true-deg"] = 0.0
    fdm["propulsion/set-running"] = -1
    fdm["gear/gear-cmd-norm"] = 1.0
    fdm["fcs/flap-cmd-norm"] = 1.0
    fdm.run_ic()
    fdm["atmosphere/turb-type"] = 0  # JSBSim's own turbulence off: squall's wind only
    fdm["simulation/do_simple_trim"] = 1  # raises if it cannot trim
    return fdm


def kinematics(fdm):
    """Position (north, east, down from the threshold, m), ground velocity NED (m/s), Euler
    angles (rad) of the aircraft, in squall's frame F_E."""
    north = math.radians(fdm["position/lat-geod-deg"]) * EARTH_RADIUS_M
    east = math.radians(fdm["position/long-gc-deg"]) * EARTH_RADIUS_M
    down = -fdm["position/h-agl-ft"] * FT
    v = [fdm["velocities/v-north-fps"] * FT, fdm["velocities/v-east-fps"] * FT, fdm["velocities/v-down-fps"] * FT]
    e = [fdm["attitude/phi-rad"], fdm["attitude/theta-rad"], fdm["attitude/psi-rad"]]
    return [north, east, down], v, e


def fly(scenario, out_dir, duration_s=120.0, seed=1, start_north_m=-9000.0, airspeed_kt=145.0, plot=True):
    """Fly the approach; returns the rows written to `out_dir/jsbsim_sr1.csv`. With `plot`,
    also flies squall-sim's 747 through the scenario (same seed) and writes
    `out_dir/jsbsim_sr1.svg` comparing the two."""
    atm = squall.Atmosphere(str(scenario), seed=seed)
    fdm = start(start_north_m, airspeed_kt)
    dt = fdm["simulation/dt"]
    trim_elevator = fdm["fcs/elevator-cmd-norm"]
    trim_pitch = fdm["fcs/pitch-trim-cmd-norm"]
    trim_throttle = fdm["fcs/throttle-cmd-norm[0]"]
    v_ref = airspeed_kt * KT
    rows, norths, t, first = [], [], 0.0, True
    speed_integral = 0.0
    while t < duration_s and fdm["position/h-agl-ft"] * FT > 5.0:
        p, v, e = kinematics(fdm)
        d = atm.step(t, p, v, e, 0.0 if first else dt)
        first = False
        wind = (d["wind_north_m_s"], d["wind_east_m_s"], d["wind_down_m_s"])
        fdm["atmosphere/gust-north-fps"] = wind[0] / FT
        fdm["atmosphere/gust-east-fps"] = wind[1] / FT
        fdm["atmosphere/gust-down-fps"] = wind[2] / FT
        # ILS hold about the trim: elevator (positive nose down) on the height error and
        # its rate against the glide path's, and pitch rate; throttle PI on airspeed.
        height = -p[2]
        h_err = glide_path_height_m(p[0]) - height
        sink_err = v[2] - v[0] * math.tan(GLIDE_SLOPE_RAD)  # sink rate flown minus the path's
        q = fdm["velocities/q-rad_sec"]
        elevator = trim_elevator - 0.02 * h_err - 0.03 * sink_err + 1.5 * q
        fdm["fcs/elevator-cmd-norm"] = max(-1.0, min(1.0, elevator))
        fdm["fcs/pitch-trim-cmd-norm"] = trim_pitch
        v_err = v_ref - fdm["velocities/vc-kts"] * KT
        speed_integral += v_err * dt
        throttle = max(0.0, min(1.0, trim_throttle + 0.05 * v_err + 0.01 * speed_integral))
        for i in range(4):
            fdm[f"fcs/throttle-cmd-norm[{i}]"] = throttle
        if not fdm.run():
            break
        t += dt
        back = (
            fdm["atmosphere/total-wind-north-fps"] * FT,
            fdm["atmosphere/total-wind-east-fps"] * FT,
            fdm["atmosphere/total-wind-down-fps"] * FT,
        )
        rows.append([t, *wind, *back, fdm["velocities/vt-fps"] * FT, fdm["position/h-agl-ft"] * FT])
        norths.append(math.radians(fdm["position/lat-geod-deg"]) * EARTH_RADIUS_M)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "jsbsim_sr1.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows([[repr(x) for x in r] for r in rows])
    if plot:
        h = squall.run_history(str(scenario), seed=seed)
        plot_comparison(out_dir / "jsbsim_sr1.svg", rows, norths, h, end_along_m=norths[-1] if norths else 0.0)
    return rows


def plot_comparison(path, rows, norths, history, end_along_m):
    """The SVG of JSBSim's flight (`rows`, at along-track positions `norths`) beside
    squall-sim's (`history`, the dict `squall.run_history` returns), squall-sim's cut where
    JSBSim's flight ended."""
    keep = [k for k, a in enumerate(history["along_m"]) if a <= end_along_m]
    sim = {name: [history[name][k] for k in keep] for name in ("along_m", "height_m", "airspeed_m_s",
                                                                 "wind_north_m_s", "wind_down_m_s",
                                                                 "glide_slope_height_m")}
    x = "along-track position from the threshold (m)"
    panels = [
        ("height", x, "m", [
            ("JSBSim 747", norths, [r[8] for r in rows], "#1f77b4", ""),
            ("squall-sim 747", sim["along_m"], sim["height_m"], "#d62728", ""),
            ("glide path", sim["along_m"], sim["glide_slope_height_m"], "#555555", "6,4"),
        ]),
        ("true airspeed", x, "m/s", [
            ("JSBSim 747", norths, [r[7] for r in rows], "#1f77b4", ""),
            ("squall-sim 747", sim["along_m"], sim["airspeed_m_s"], "#d62728", ""),
        ]),
        ("squall's wind at the c.g. (north; down)", x, "m/s", [
            ("north, JSBSim's path", norths, [r[1] for r in rows], "#1f77b4", ""),
            ("north, squall-sim's path", sim["along_m"], sim["wind_north_m_s"], "#d62728", ""),
            ("down, JSBSim's path", norths, [r[3] for r in rows], "#1f77b4", "6,4"),
            ("down, squall-sim's path", sim["along_m"], sim["wind_down_m_s"], "#d62728", "6,4"),
        ]),
    ]
    write_svg(path, "SR1 downburst: JSBSim's 747 and squall-sim's 747 through squall's wind", panels)


def _ticks(lo, hi, n=5):
    """About `n` round tick values covering [lo, hi]."""
    if not hi > lo:
        lo, hi = lo - 1.0, hi + 1.0
    raw = (hi - lo) / n
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step) * step
    return [first + k * step for k in range(int((hi - first) / step + 1e-9) + 1)]


def write_svg(path, title, panels, width=900, panel_height=250, max_points=1500):
    """A plain SVG of stacked line panels: `panels` is a list of (title, x label, y label,
    series), each series (label, xs, ys, colour, dash pattern or "")."""
    left, right, top, gap = 70, 230, 40, 70
    plot_w = width - left - right
    plot_h = panel_height - gap
    height = top + len(panels) * panel_height
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>',
           f'<text x="{width / 2}" y="22" text-anchor="middle" font-size="15">{escape(title)}</text>']
    for i, (ptitle, xlabel, ylabel, series) in enumerate(panels):
        y0 = top + i * panel_height + 20
        xs = [v for s in series for v in s[1] if math.isfinite(v)]
        ys = [v for s in series for v in s[2] if math.isfinite(v)]
        xt, yt = _ticks(min(xs), max(xs)), _ticks(min(ys), max(ys))
        xlo, xhi, ylo, yhi = min(xt[0], min(xs)), max(xt[-1], max(xs)), min(yt[0], min(ys)), max(yt[-1], max(ys))

        def px(v, xlo=xlo, xhi=xhi):
            return left + (v - xlo) / (xhi - xlo) * plot_w

        def py(v, y0=y0, ylo=ylo, yhi=yhi):
            return y0 + plot_h - (v - ylo) / (yhi - ylo) * plot_h

        out.append(f'<text x="{left}" y="{y0 - 6}" font-size="13">{escape(ptitle)} ({escape(ylabel)})</text>')
        out.append(f'<rect x="{left}" y="{y0}" width="{plot_w}" height="{plot_h}" fill="none" stroke="black"/>')
        for v in xt:
            out.append(f'<line x1="{px(v):.1f}" y1="{y0 + plot_h}" x2="{px(v):.1f}" y2="{y0 + plot_h + 4}" stroke="black"/>'
                       f'<text x="{px(v):.1f}" y="{y0 + plot_h + 16}" text-anchor="middle">{v:g}</text>')
        for v in yt:
            out.append(f'<line x1="{left - 4}" y1="{py(v):.1f}" x2="{left}" y2="{py(v):.1f}" stroke="black"/>'
                       f'<text x="{left - 7}" y="{py(v) + 4:.1f}" text-anchor="end">{v:g}</text>')
        out.append(f'<text x="{left + plot_w / 2}" y="{y0 + plot_h + 32}" text-anchor="middle">{escape(xlabel)}</text>')
        for k, (label, sx, sy, colour, dash) in enumerate(series):
            step = max(1, len(sx) // max_points)
            pts = " ".join(f"{px(a):.1f},{py(b):.1f}" for a, b in list(zip(sx, sy))[::step]
                           if math.isfinite(a) and math.isfinite(b))
            style = f' stroke-dasharray="{dash}"' if dash else ""
            out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.5"{style} points="{pts}">'
                       f'<title>{escape(label)}</title></polyline>')
            ly = y0 + 14 + 18 * k
            out.append(f'<line x1="{left + plot_w + 12}" y1="{ly - 4}" x2="{left + plot_w + 40}" y2="{ly - 4}" '
                       f'stroke="{colour}" stroke-width="1.5"{style}/>'
                       f'<text x="{left + plot_w + 46}" y="{ly}">{escape(label)}</text>')
    out.append("</svg>")
    pathlib.Path(path).write_text("\n".join(out) + "\n")


def main(argv=None):
    root = pathlib.Path(__file__).resolve().parents[1]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output directory (created)")
    ap.add_argument("--scenario", default=str(root / "scenarios" / "downburst-sr1.toml"))
    ap.add_argument("--duration-s", type=float, default=120.0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    rows = fly(a.scenario, a.out, a.duration_s, a.seed)
    low = min(r[7] for r in rows)
    print(f"{len(rows)} frames, {rows[-1][0]:.1f} s, min airspeed {low:.1f} m/s, end height {rows[-1][8]:.1f} m;"
          f" wrote {pathlib.Path(a.out) / 'jsbsim_sr1.csv'} and jsbsim_sr1.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
