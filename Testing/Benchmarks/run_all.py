#!/usr/bin/python3
"""Runs every benchmark of the project in one go, each against its peer in the same run, and
prints one Markdown table (also written to OUTDIR/benchmarks.md) of times, memory and ratios
with the date and the machine. Usually started through scripts/bench.sh (which builds first).

Each benchmark runs as its own process with the parameters the README quotes, writes its
measured rows with --json (format: bejson.py) and keeps its own console output (shown here and
saved to OUTDIR/logs/NAME.log). A benchmark that fails to run, or writes no numbers, shows as
"failed" in the table; the exit code is 1 when any failed. A missed target is not a failure: it
is marked "missed".

--quick runs tiny sizes with one repetition (about a minute): it checks that every benchmark
and this table still work (the test bench_all_quick); its numbers are not measurements.

    /usr/bin/python3 Testing/Benchmarks/run_all.py --build build --out out/bench
    /usr/bin/python3 Testing/Benchmarks/run_all.py --build build --out /tmp/q --quick
    ... --only hardi,csd           # a subset (names: see --list)

DISPLAY must name an X server for the rendering benchmarks (scripts/bench.sh starts Xvfb).
"""
import argparse
import datetime
import json
import math
import os
import platform
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PY = "/usr/bin/python3"  # Debian's python, with nibabel and DIPY
PV = ["pvpython", "--force-offscreen-rendering"]


def benchmarks(build, plugin, tmp):
    """(name, script, full arguments, quick arguments, extra environment).
    Full arguments are the README's; "{py}"/"{pv}" pick the interpreter."""
    bench_read = os.path.join(build, "bin", "bench_read")
    bench_hardi = os.path.join(build, "bin", "bench_hardi")
    return [
        ("read", "py", "bench_tractogram_read.py", [tmp, "--bench-read", bench_read],
         ["-n", "2000", "-p", "20", "--runs", "1"], {}),
        ("hardi", "py", "bench_hardi.py", [tmp, "--bench-hardi", bench_hardi],
         ["--dims", "16", "16", "8", "--runs", "1"], {}),
        ("csd", "py", "bench_csd.py", [tmp, "--bench-hardi", bench_hardi],
         ["--dims", "32", "32", "4", "--runs", "1", "--dipy-voxels", "50"], {}),
        ("tracking", "pv", "bench_tracking.py", ["--plugin", plugin, "--tmpdir", tmp],
         ["--seeds", "200", "--dipy-seeds", "20", "--runs", "1"], {"VTK_SMP_MAX_THREADS": "2"}),
        ("geometry", "pv", "bench_geometry.py", ["--plugin", plugin, "--baselines", "hull-splat", "--workdir", tmp],
         ["--fibers", "1000", "--points", "40", "--distance-fibers", "100", "--vtk-points", "300",
          "--surface-voxel", "1.0"], {}),
        ("streamtubes", "pv", "bench_streamtubes.py", ["--plugin", plugin, "--cases", "1M,50k", "--frames", "7",
                                                        "--min-frames", "3", "--warmup", "1", "--budget", "100"],
         ["--plugin", plugin, "--cases", "tiny", "--size", "256", "--frames", "1", "--min-frames", "1",
          "--warmup", "0", "--budget", "0"], {}),
        ("fiber_hull", "pv", "bench_fiber_hull.py", ["--rounds", "7", "--plugin", plugin],
         ["--rounds", "1", "--plugin", plugin, "--fibers", "60", "--size", "256", "256"], {}),
    ]


# the option that sets each benchmark's repetitions (bench_geometry runs each pipeline once)
REPEAT = {"read": "--runs", "hardi": "--runs", "csd": "--runs", "tracking": "--runs", "streamtubes": "--frames",
          "fiber_hull": "--rounds"}


# --- the machine ------------------------------------------------------------------------------
def loadavg():
    try:
        return open("/proc/loadavg").read().split()[:3]
    except OSError:
        return ["?"] * 3


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    ram = 0.0
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal:"):
                ram = float(line.split()[1]) / 2**20
    except OSError:
        pass
    gl = "unknown (no DISPLAY)"
    if os.environ.get("DISPLAY"):
        try:
            out = subprocess.run(["glxinfo", "-B"], capture_output=True, text=True, timeout=30).stdout
            m = re.search(r"OpenGL renderer string:\s*(.+)", out)
            gl = m.group(1).strip() if m else "unknown (glxinfo printed none)"
        except (OSError, subprocess.SubprocessError):
            gl = "unknown (glxinfo failed)"
    try:
        commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, timeout=30).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    return dict(cpu=cpu, cores=os.cpu_count(), ram_gb=ram, gl=gl, commit=commit)


# --- running -----------------------------------------------------------------------------------
def shown(cmd, build, plugin):
    """The command as a reader reruns it from the repository root ($P = the plugin)."""
    out = []
    for a in cmd:
        a = a.replace(plugin, "$P")
        if a.startswith(ROOT + "/"):
            a = os.path.relpath(a, ROOT)
        out.append(a)
    return " ".join(shlex.quote(a) if a != "$P" else a for a in out)


def run_one(name, cmd, env, log_path, timeout):
    t0 = time.perf_counter()
    with open(log_path, "w") as log:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                                cwd=ROOT, start_new_session=True, bufsize=1)
        timed_out = False
        deadline = t0 + timeout
        try:
            for line in proc.stdout:
                sys.stdout.write("  [%s] %s" % (name, line))
                sys.stdout.flush()
                log.write(line)
                if time.perf_counter() > deadline:
                    raise subprocess.TimeoutExpired(cmd, timeout)
            proc.wait(timeout=max(1.0, deadline - time.perf_counter()))
        except subprocess.TimeoutExpired:
            timed_out = True
            os.killpg(proc.pid, signal.SIGKILL)  # the benchmark's own process group only
            proc.wait()
    return proc.returncode, timed_out, time.perf_counter() - t0


def has_number(side):
    return any(isinstance(side.get(k), (int, float)) and math.isfinite(side[k])
               for k in ("seconds", "value", "peak_mb"))


def validate(doc):
    """Why a benchmark's result is not usable, or None."""
    rows = doc.get("rows") or []
    if not rows:
        return "no rows"
    for r in rows:
        if not has_number(r.get("ours", {})):
            return "row %r: no number for ours" % r.get("what")
        if not r.get("peers") or not all(has_number(p) for p in r["peers"]):
            return "row %r: a peer without a number" % r.get("what")
        if not r.get("ratios") or not all(math.isfinite(x["value"]) for x in r["ratios"]):
            return "row %r: no finite ratio" % r.get("what")
    return None


# --- the table ---------------------------------------------------------------------------------
def fmt_s(s):
    if s < 0.1:
        return "%.1f ms" % (1e3 * s)
    if s >= 100:
        return "%.0f s" % s
    return "%.3g s" % s


def fmt_num(v):
    a = abs(v)
    if a >= 100:
        return "%.0f" % v
    if a >= 10:
        return "%.1f" % v
    if a >= 0.01:
        return "%.2f" % v
    return "%.2g" % v


def fmt_value(v, unit):
    if unit == "fibers/s" and v >= 1000:
        return "%.1fk fibers/s" % (v / 1000)
    return "%s %s" % (fmt_num(v), unit)


def fmt_side(s, with_name):
    parts = []
    if "value" in s:
        parts.append(fmt_value(s["value"], s.get("unit", "")))
        if "seconds" in s:
            parts.append(fmt_s(s["seconds"]))
    elif "seconds" in s:
        parts.append(fmt_s(s["seconds"]))
    if "cpu_seconds" in s:
        parts.append("CPU " + fmt_s(s["cpu_seconds"]))
    if "peak_mb" in s:
        parts.append("mem %s MB" % fmt_num(s["peak_mb"]))
    if "buffers_mb" in s:
        parts.append("buffers %s MB" % fmt_num(s["buffers_mb"]))
    text = ", ".join(parts)
    if s.get("detail"):
        text += " (%s)" % s["detail"]
    return ("%s %s" % (s["name"], text)) if with_name else text


def fmt_ratio(r):
    unit = r.get("unit", "x")
    if unit.startswith("x"):
        text = "%s %s%s" % (r["name"], fmt_num(r["value"]), unit.replace("x ", "x "))
    else:
        text = "%s %s %s" % (r["name"], fmt_num(r["value"]), unit)
    if r.get("op"):
        text += " (%s %g)" % ({"<=": "≤", ">=": "≥"}[r["op"]], r["target"])
    return text


def cell(text):
    return text.replace("|", "\\|").replace("\n", " ")


def table(results, quick):
    lines = ["| what | ours | peer, same run | ratio (target) | met? | command |", "|---|---|---|---|---|---|"]
    for res in results:
        cmd = "`%s`" % res["shown"]
        if res["error"]:
            lines.append("| %s | — | — | — | **failed**: %s | %s |" % (
                res["name"], cell(res["error"]), cmd))
            continue
        for k, r in enumerate(res["doc"]["rows"]):
            targeted = [x for x in r["ratios"] if x.get("op")]
            missed = [x["name"] for x in targeted if not x["met"]]
            if quick:
                met = "(quick run)"
            elif not targeted:
                met = "no target"
            elif missed:
                met = "**missed**: " + ", ".join(missed)
            else:
                met = "yes"
            ours = fmt_side(r["ours"], False)
            if r.get("note"):
                ours += "; " + r["note"]
            lines.append("| %s | %s | %s | %s | %s | %s |" % (
                cell(r["what"]), cell(ours), cell("; ".join(fmt_side(p, True) for p in r["peers"])),
                cell("; ".join(fmt_ratio(x) for x in r["ratios"])), cell(met), cmd if k == 0 else "same"))
    return lines


def check_table(path, names):
    """Reads the written table back: every benchmark has a row with numbers and none failed."""
    text = open(path).read()
    problems = []
    rows = [l for l in text.splitlines() if l.startswith("| ") and not l.startswith("| what")]
    for name, script in names:
        mine = [l for l in rows if script in l or l.startswith("| %s |" % name)]
        if not mine:
            problems.append("%s: no row" % name)
            continue
        for l in mine:
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", l)[1:-1]]
            if "failed" in cells[4]:
                problems.append("%s: failed" % name)
            elif not all(re.search(r"\d", c) for c in cells[1:4]):
                problems.append("%s: a cell without a number: %s" % (name, l))
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench"))
    ap.add_argument("--tmpdir", default=tempfile.gettempdir(), help="where benchmarks write their data")
    ap.add_argument("--quick", action="store_true", help="tiny sizes, one repetition: checks it runs")
    ap.add_argument("--only", default="", help="comma-separated benchmark names")
    ap.add_argument("--timeout", type=float, default=0, help="seconds per benchmark (default 3600, quick 120)")
    ap.add_argument("--runs", type=int, default=0,
                    help="repetitions for every benchmark that repeats (--runs / --frames / --rounds); "
                         "default: each benchmark's README value (3, 3, 3, 5, -, 7, 7)")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    plugin = os.path.join(build, "lib", "paraview-5.11", "plugins", "BundleExplorer", "BundleExplorer.so")
    out = os.path.abspath(args.out)
    all_b = benchmarks(build, plugin, args.tmpdir)
    if args.list:
        for b in all_b:
            print(b[0], b[2])
        return 0
    chosen = [b for b in all_b if not args.only or b[0] in args.only.split(",")]
    if not chosen:
        sys.exit("no benchmark named %r (see --list)" % args.only)
    timeout = args.timeout or (120 if args.quick else 3600)
    os.makedirs(args.tmpdir, exist_ok=True)
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    os.makedirs(os.path.join(out, "json"), exist_ok=True)

    started = datetime.datetime.now(datetime.timezone.utc)
    load0 = loadavg()
    mach = machine()
    t_all = time.perf_counter()
    results = []
    for name, interp, script, full, quick, extra_env in chosen:
        json_path = os.path.join(out, "json", name + ".json")
        if os.path.exists(json_path):
            os.remove(json_path)
        base = [PY] if interp == "py" else list(PV)
        params = quick if args.quick else []
        if args.quick and name in ("streamtubes", "fiber_hull"):
            cmd = base + [os.path.join(HERE, script)] + params  # quick replaces the full parameters
        else:
            cmd = base + [os.path.join(HERE, script)] + full + params
        if args.runs and not args.quick:
            flag = REPEAT.get(name)
            if flag:
                cmd += [flag, str(args.runs)] + (["--min-frames", str(min(3, args.runs))] if flag == "--frames" else [])
        env = dict(os.environ, **extra_env)
        res = dict(name=name, script=script, shown=("%s" % " ".join("%s=%s" % kv for kv in extra_env.items()) + " "
                                                   if extra_env else "") + shown(cmd, build, plugin))
        print("== %s: %s" % (name, res["shown"]), flush=True)
        rc, timed_out, wall = run_one(name, cmd + ["--json", json_path], env,
                                      os.path.join(out, "logs", name + ".log"), timeout)
        res.update(rc=rc, wall=wall, error=None)
        if timed_out:
            res["error"] = "timed out after %.0f s" % timeout
        elif not os.path.exists(json_path):
            res["error"] = "rc %d, no result (logs/%s.log)" % (rc, name)
        else:
            try:
                res["doc"] = json.load(open(json_path))
                res["error"] = validate(res["doc"])
            except (OSError, ValueError, KeyError, TypeError) as e:
                res["error"] = "unreadable result: %s" % e
        print("== %s: %s in %.0f s" % (name, "FAILED (%s)" % res["error"] if res["error"] else "done", wall),
              flush=True)
        results.append(res)
    total = time.perf_counter() - t_all
    load1 = loadavg()

    head = ("Benchmarks%s, %s, commit %s, %s, %d cores, %.0f GB RAM, GL renderer %s; load average (1/5/15 min) %s at "
            "the start, %s at the end; total wall time %.1f min (%s)." % (
                " (QUICK MODE: tiny sizes, one repetition; a check that the runner works, not measurements)"
                if args.quick else "",
                started.strftime("%Y-%m-%d %H:%M UTC"), mach["commit"], mach["cpu"], mach["cores"], mach["ram_gb"], mach["gl"],
                "/".join(load0), "/".join(load1), total / 60,
                ", ".join("%s %.0f s" % (r["name"], r["wall"]) for r in results)))
    lines = [head, ""] + table(results, args.quick) + [
        "", "`$P` = the plugin, %s; times are medians or best-of as each benchmark's own output says; "
        "\"mem\" is each side's peak memory as that benchmark measures it." % os.path.relpath(plugin, ROOT)]
    md = os.path.join(out, "benchmarks.md")
    with open(md, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n" + "\n".join(lines))
    print("\ntable: %s" % md)
    failed = [r["name"] for r in results if r["error"]]
    problems = check_table(md, [(r["name"], r["script"]) for r in results])
    if problems:
        print("table check: " + "; ".join(problems))
    if failed:
        print("FAILED to run: " + ", ".join(failed))
    return 1 if failed or problems else 0


if __name__ == "__main__":
    sys.exit(main())
