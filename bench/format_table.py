#!/usr/bin/env python3
"""Formats the JSON lines of bench/run_table.sh as the markdown table of docs/performance.md."""
import json
import sys


def f(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "NO"
    if isinstance(v, float):
        if v != 0 and abs(v) < 1e-3:
            return "%.1e" % v
        return ("%." + str(digits) + "f") % v
    return str(v)


rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip().startswith("{")]
print("| mode | grid | packets | subc. | threads | isa | median ms | p10 ms | CPU p10 ms | direct ms | speedup | max abs diff | same argmax | argmax φ,θ | incr. ms (p10) | RSS MB |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    inc = ""
    if "incremental_median_ms" in r:
        inc = "%s (%s), block %d" % (f(r["incremental_median_ms"]), f(r["incremental_p10_ms"]), r["incremental_block_packets"])
    subc = "%d %s" % (r["subcarriers"], r["combine"]) if r["subcarriers"] > 1 else "1"
    print("| %s | %s | %d | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s,%s | %s | %s |" % (
        r["mode"], r["grid"], r["packets"], subc, r["threads"], r["isa"], f(r["median_ms"]), f(r["p10_ms"]),
        f(r.get("cpu_p10_ms")),
        f(r["baseline_median_ms"], 0), f(r["speedup"], 0), f(r["max_abs_diff_rel"]), f(r["same_argmax"]),
        f(r["argmax_phi_deg"], 0), f(r["argmax_theta_deg"], 0), inc or "–", f(r["rss_mb"], 1)))
