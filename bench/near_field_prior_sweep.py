#!/usr/bin/env python3
"""What a stronger prior on r = infinity would do to the near-field bearings (issue 15, docs/accuracy.md).

The near-field search (common/include/wsr/aoa/near_field.hpp) weighs range bin k by exp(-(1 - P_k)/T) with an
equal prior per bin, and reads the bearing at the posterior's mean inverse range. Each sample of
`wsr eval --origin start_pose` keeps the search's ridge (`range_ridge`: per range bin, nearest first and r = inf
last, the best normalized power and the azimuth where it is reached), so the posterior can be redone here with
the r = inf bin weighted W times the others: a prior that keeps the plane wave unless the data insist on a
curvature. The bearing is the ridge's azimuth interpolated at the mean inverse range (the shipped estimate
refines it there; with W = 1 this model gives the shipped medians within 0.1 deg).

usage: bench/near_field_prior_sweep.py NEAR_FIELD_OUT PLANE_WAVE_OUT
  NEAR_FIELD_OUT: wsr eval --dataset DEV --displacement D --origin start_pose --out NEAR_FIELD_OUT
  PLANE_WAVE_OUT: wsr eval --dataset DEV --displacement D --out PLANE_WAVE_OUT  (today's default)
Prints mean / median / p90 |azimuth error| against the start-pose ground truth, LOS and NLOS, every sample with a bearing (rejected ones too, as docs/accuracy.md's near-field table).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sample_stats import median, percentile  # noqa: E402


def wrap_deg(a):
    return (a + 180.0) % 360.0 - 180.0


def samples(out_dir):
    with open(os.path.join(out_dir, "results.json")) as f:
        return {(s["run"], s["rx_id"], s["neighbour"]): s for s in json.load(f)["samples"]}


def prior_bearing_deg(sample, w_inf, temperature=0.05):
    ridge = sample["range_ridge"]
    inv, power, az = ridge["inverse_range_per_m"], ridge["power"], ridge["azimuth_deg"]
    w = [math.exp(-(1.0 - p) / temperature) * (w_inf if i == len(inv) - 1 else 1.0) for i, p in enumerate(power)]
    mean_inv = sum(wi * x for wi, x in zip(w, inv)) / sum(w)
    for i in range(len(inv) - 1):  # inverse ranges fall to 0 (r = inf)
        if inv[i + 1] <= mean_inv <= inv[i]:
            f = (mean_inv - inv[i + 1]) / (inv[i] - inv[i + 1])
            return az[i + 1] + f * wrap_deg(az[i] - az[i + 1])
    return az[-1]


def summary(errors):
    e = [abs(x) for x in errors]
    if not e:
        return "-"
    return f"{sum(e) / len(e):5.2f} / {median(e):5.2f} / {percentile(e, 0.9):5.2f}"


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    near, plane = samples(sys.argv[1]), samples(sys.argv[2])

    def row(label, bearing):
        cells = []
        for cls in ("LOS", "NLOS"):
            err = [wrap_deg(bearing(s, plane[k]) - s["groundtruth_azimuth_deg"]) for k, s in near.items()
                   if s["status"] == "ok" and s["set"].startswith(cls + "_") and k in plane]
            cells.append(f"{cls} n {len(err)}: {summary(err)}")
        print(f"{label:34s} " + " | ".join(cells))

    print("|azimuth error| against the start pose, mean / median / p90 (deg)")
    row("plane wave (today's default)", lambda s, p: p["estimated_azimuth_deg"])
    row("near field as shipped (W = 1)", lambda s, p: s["estimated_azimuth_deg"])
    for w_inf in (1, 5, 10, 25, 50, 100, 300):
        row(f"prior W = {w_inf} on r = inf", lambda s, p, w=w_inf: prior_bearing_deg(s, w))


if __name__ == "__main__":
    main()
