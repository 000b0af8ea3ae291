#!/usr/bin/python3
"""Variance breakdown without a reference: each variant is rendered at two independent seeds,
and the per-pixel variance of one render is var = mean over the hand of (a - b)^2 / 2 (the two
renders' difference has twice one render's variance). Variants change the job (a JSON patch
merged into it), the blanch binary, or blanch's arguments, so terms of the noise can be told
apart (docs/performance.md, "Subsurface skin against Cycles' random walk").

  bench/sss_variance.py [--job JOB] [--res WxH] [--spp N] [--seeds 7,8] [--threads 2]
                        [--blanch PATH] [--blanch-arg A]... [--cycles [--cycles-arg A]...]
                        [--variant NAME=PATCH]... [--variant-blanch NAME=PATH]...
                        [--variant-arg NAME=ARG]... [--out DIR] [--json OUT]

PATCH is JSON merged into the job, e.g. '{"integrator": {"walk_guided_fraction": 0.5}}' or
'{"materials": {"default": {"calibration": "none"}}}'. A variant named in --variant-blanch or
--variant-arg only needs no PATCH. The hand is the pixels where the first variant's first render
has alpha 1 (the same camera for all). Reported per variant: var (mean over the hand, RGB
averaged) and per channel, the hand's mean, the render time (blanch's own timer, Cycles'
render() minus sync), and var x time, the inefficiency (lower reaches a given noise sooner).

Needs /usr/bin/python3 with numpy and OpenImageIO; --cycles needs Blender.
"""

import argparse
import copy
import json
import os
import re
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from equal_error import read_rgba, run  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    ap = argparse.ArgumentParser(prog="sss_variance.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--job", default=os.path.join(ROOT, "bench", "skin_job.json"))
    ap.add_argument("--res", default="128x128")
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--seeds", default="7,8")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--blanch", default=os.path.join(ROOT, "build", "blanch"))
    ap.add_argument("--blanch-arg", action="append", default=["--mode", "subsurface"],
                    help="arguments for every blanch render (default --mode subsurface)")
    ap.add_argument("--cycles", action="store_true", help="also measure Cycles")
    ap.add_argument("--cycles-arg", action="append", default=[])
    ap.add_argument("--variant", action="append", default=[], help="NAME=JSON patch of the job")
    ap.add_argument("--variant-blanch", action="append", default=[], help="NAME=blanch binary")
    ap.add_argument("--variant-arg", action="append", default=[], help="NAME=extra blanch arg")
    ap.add_argument("--out", default=os.path.join(ROOT, "renders", "out", "sss_variance"))
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    a.seeds = [int(s) for s in a.seeds.split(",")]
    if len(a.seeds) != 2 or a.seeds[0] == a.seeds[1]:
        ap.error("--seeds: two different seeds")
    return a


def merge(dst, patch):
    for k, v in patch.items():
        if isinstance(v, dict) and isinstance(dst.get(k), dict):
            merge(dst[k], v)
        else:
            dst[k] = v


def absolutize(job, base):
    """Relative paths in the job are relative to its file; the patched copy lives elsewhere."""
    def fix(x):
        if isinstance(x, str) and (x.startswith("../") or x.startswith("./")):
            return os.path.normpath(os.path.join(base, x))
        return x
    job["scene"] = fix(job.get("scene"))
    for m in job.get("materials", {}).values():
        for k in ("model", "stia", "base"):
            if k in m:
                m[k] = fix(m[k])
    if "output" in job:
        job["output"] = os.path.join("/tmp", os.path.basename(job["output"]))
    return job


def variants(a):
    names, patch, binary, args = [], {}, {}, {}

    def add(name):
        if name not in names:
            names.append(name)
    add("baseline")
    for v in a.variant:
        n, p = v.split("=", 1)
        add(n)
        patch[n] = json.loads(p)
    for v in a.variant_blanch:
        n, p = v.split("=", 1)
        add(n)
        binary[n] = p
    for v in a.variant_arg:
        n, p = v.split("=", 1)
        add(n)
        args.setdefault(n, []).append(p)
    return names, patch, binary, args


def render_blanch(a, name, job_path, binary, args, seed):
    out = os.path.join(a.out, "%s_s%d.exr" % (name, seed))
    cmd = [binary, "render", job_path, "--spp", str(a.spp), "--seed", str(seed), "--threads",
           str(a.threads), "--res", a.res, "-o", out] + a.blanch_arg + args
    text = run(cmd, out + ".log")
    m = re.search(r"threads, ([0-9.e+-]+) s, ", text)
    if not m:
        raise SystemExit("sss_variance.py: no timing line in %s.log" % out)
    return out, float(m.group(1))


def render_cycles(a, seed):
    out = os.path.join(a.out, "cycles_s%d.exr" % seed)
    js = out + ".json"
    cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
           os.path.join(ROOT, "bench", "cycles_scene.py"), "--", "--job", a.job, "--spp",
           str(a.spp), "--seed", str(seed), "--threads", str(a.threads), "--res", a.res,
           "--out", out[:-4] + ".png", "--exr", out, "--json", js] + a.cycles_arg
    run(cmd, out + ".log")
    d = json.load(open(js))
    return out, d["trace_s"] if d["trace_s"] is not None else d["render_s"]


def figures(name, pair, times, mask):
    (a_img, _), (b_img, _) = read_rgba(pair[0]), read_rgba(pair[1])
    d = (a_img - b_img)[mask]
    var_c = np.mean(d * d, axis=0) / 2
    mean_c = ((a_img + b_img) / 2)[mask].mean(axis=0)
    t = sum(times) / 2
    var = float(var_c.mean())
    return {"variant": name, "var": var, "var_rgb": var_c.tolist(), "mean_rgb": mean_c.tolist(),
            "time_s": t, "var_x_time": var * t}


def main():
    a = parse_args()
    os.makedirs(a.out, exist_ok=True)
    load = open("/proc/loadavg").read().split()[:3]
    base_job = json.load(open(a.job))
    names, patch, binary, args = variants(a)
    rows, mask = [], None
    for name in names:
        job = absolutize(copy.deepcopy(base_job), os.path.dirname(os.path.abspath(a.job)))
        merge(job, patch.get(name, {}))
        job_path = os.path.join(a.out, "job_%s.json" % name)
        with open(job_path, "w") as f:
            json.dump(job, f, indent=1)
        pair, times = [], []
        for seed in a.seeds:
            out, t = render_blanch(a, name, job_path, binary.get(name, a.blanch),
                                   args.get(name, []), seed)
            pair.append(out)
            times.append(t)
        if mask is None:
            mask = read_rgba(pair[0])[1] >= 1.0
        rows.append(figures(name, pair, times, mask))
        print("%-24s var %.3e  (%s)  mean %s  %.2f s  var*t %.3e" % (
            name, rows[-1]["var"], " ".join("%.2e" % v for v in rows[-1]["var_rgb"]),
            " ".join("%.4f" % v for v in rows[-1]["mean_rgb"]), rows[-1]["time_s"],
            rows[-1]["var_x_time"]), file=sys.stderr)
    if a.cycles:
        pair, times = zip(*[render_cycles(a, s) for s in a.seeds])
        rows.append(figures("cycles", pair, times, mask))
    print("\n%s, %s, %d spp, seeds %d/%d, hand pixels %d, load before %s, after %s" % (
        os.path.basename(a.job), a.res, a.spp, a.seeds[0], a.seeds[1], int(mask.sum()),
        " ".join(load), " ".join(open("/proc/loadavg").read().split()[:3])))
    print("| variant | var (hand, RGB mean) | var R, G, B | mean R, G, B | s | var x s |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %.3e | %s | %s | %.2f | %.3e |" % (
            r["variant"], r["var"], " ".join("%.2e" % v for v in r["var_rgb"]),
            " ".join("%.4f" % v for v in r["mean_rgb"]), r["time_s"], r["var_x_time"]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"job": a.job, "res": a.res, "spp": a.spp, "seeds": a.seeds,
                       "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                       "load_before": load, "rows": rows}, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
