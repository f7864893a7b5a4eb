"""The machine-readable result every benchmark writes with --json PATH (read by run_all.py).

    {"benchmark": "bench_hardi", "command": "...", "load_end": [1.2, 1.4, 1.5],
     "rows": [{"what": "CSA fit + peaks + ISMI, 96x96x60, 64 dirs",
               "ours":  {"name": "be::HARDIModel", "seconds": 3.1, "cpu_seconds": 6.0},
               "peers": [{"name": "DIPY CsaOdfModel + peaks_from_model", "seconds": 52.0}],
               "ratios": [{"name": "vs DIPY", "value": 16.8, "unit": "x faster",
                           "op": ">=", "target": 5, "met": true}],
               "note": "DIPY measured on 50000 voxels, scaled"}]}

A side ("ours" or a peer) carries what was measured of it: any of seconds, cpu_seconds,
peak_mb (peak memory) and buffers_mb, or a value with its unit (e.g. fibers/s), plus detail
(free text). A ratio without a target has op/target/met null. Nothing here measures anything:
the benchmarks fill the numbers they already print.
"""
import json
import os
import sys

_OPS = {">=": lambda v, t: v >= t, "<=": lambda v, t: v <= t}


def side(name, **measured):
    out = {"name": name}
    out.update({k: v for k, v in measured.items() if v is not None})
    return out


def ratio(name, value, unit="x", op=None, target=None):
    met = None if op is None else bool(_OPS[op](value, target))
    return {"name": name, "value": float(value), "unit": unit, "op": op, "target": target, "met": met}


def row(what, ours, peers, ratios, note=None):
    r = {"what": what, "ours": ours, "peers": list(peers), "ratios": list(ratios)}
    if note:
        r["note"] = note
    return r


def write(path, benchmark, rows, **extra):
    if not path:
        return
    try:
        load = [float(v) for v in open("/proc/loadavg").read().split()[:3]]
    except OSError:
        load = None
    doc = {"benchmark": benchmark, "command": " ".join(sys.argv), "load_end": load, "rows": rows}
    doc.update(extra)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1)
    os.replace(tmp, path)  # a crash before this leaves no file: the runner reports a failure
