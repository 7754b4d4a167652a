#!/usr/bin/env python3
"""JSBSim's Boeing 747 flown down a 3° ILS approach through squall's SR1 downburst.

Each JSBSim frame: read the aircraft's position, ground velocity and attitude, step a
`squall.Atmosphere` for `scenarios/downburst-sr1.toml` with them, and write the wind into
JSBSim's `atmosphere/gust-{north,east,down}-fps` (JSBSim's own turbulence off, its steady
wind zero), so JSBSim's total wind is squall's. A simple ILS hold (elevator on glide-path
error, throttle on airspeed, both about the trim) flies it. Writes `OUT/jsbsim_sr1.csv` with
squall's wind, the total wind JSBSim reports back, airspeed and height.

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


def fly(scenario, out_dir, duration_s=120.0, seed=1, start_north_m=-9000.0, airspeed_kt=145.0):
    """Fly the approach; returns the rows written to `out_dir/jsbsim_sr1.csv`."""
    atm = squall.Atmosphere(str(scenario), seed=seed)
    fdm = start(start_north_m, airspeed_kt)
    dt = fdm["simulation/dt"]
    trim_elevator = fdm["fcs/elevator-cmd-norm"]
    trim_pitch = fdm["fcs/pitch-trim-cmd-norm"]
    trim_throttle = fdm["fcs/throttle-cmd-norm[0]"]
    v_ref = airspeed_kt * KT
    rows, t, first = [], 0.0, True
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
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "jsbsim_sr1.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        w.writerows([[repr(x) for x in r] for r in rows])
    return rows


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
          f" wrote {pathlib.Path(a.out) / 'jsbsim_sr1.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
