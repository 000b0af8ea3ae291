#!/usr/bin/python3
"""Equal-error benchmark: blanch (and optionally Cycles) noise against each one's own converged
reference, and the efficiency ratio (RMSE^2 x time) that says who reaches a given noise first.

  bench/equal_error.py [--job JOB] [--spp 16,64] [--ref-spp 1024] [--res WxH] [--threads 2]
                       [--seed 7] [--ref-seed 1001] [--runs 1] [--cycles] [--cycles-arg A]...
                       [--blanch-arg A]... [--blanch PATH] [--out DIR] [--json OUT]

For each renderer: a reference at --ref-spp with --ref-seed, rendered once and cached in OUT
(keyed by the job text, the settings and the renderer's version), then one render per --spp at
--seed. The seeds differ, so a low-spp render is not a prefix of the reference's sample
sequence (that would hide its noise). Per render it reports over the hand (the pixels where
blanch's reference alpha is 1; same camera for both):
  RMSE      sqrt(mean (img - ref)^2) over pixels and RGB channels, linear radiance
  relMSE    mean (img - ref)^2 / (ref^2 + 0.01)
  time      the renderer's path-tracing seconds: blanch's own timer, Cycles' render() minus
            its sync (cycles_scene.py's trace_s); the fastest of --runs (--cpu-time: blanch's
            CPU-seconds / threads)
  RMSE^2*t  the inefficiency: lower reaches a given error sooner
and, with --cycles, the efficiency ratio (RMSE_b^2 t_b) / (RMSE_c^2 t_c) per spp (< 1: blanch
reaches Cycles' noise in less time) and the relative difference of the two references' means
over the hand (bias or modelling difference, not noise).

The reference's own noise is in every RMSE (by the factor sqrt(1 + spp / ref_spp)); it is the
same for both renderers, so ratios are unaffected to first order.

Needs: /usr/bin/python3 with numpy and OpenImageIO (python3-numpy, python3-openimageio); for
--cycles, Blender (apt-get install blender). Extra arguments go to `blanch render`
(--blanch-arg, e.g. --blanch-arg=--noise-threshold=0.02) and cycles_scene.py (--cycles-arg,
e.g. --cycles-arg=--adaptive=0.01).
"""

import argparse
import hashlib
import json
import os
import re
import subprocess
import sys
import time

import numpy as np
import OpenImageIO as oiio

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args():
    ap = argparse.ArgumentParser(prog="equal_error.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--job", default=os.path.join(ROOT, "bench", "default_job.json"))
    ap.add_argument("--spp", default="16,64", help="comma-separated sample counts")
    ap.add_argument("--ref-spp", type=int, default=1024)
    ap.add_argument("--res", default=None, help="WxH (default: the job's)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--ref-seed", type=int, default=1001)
    ap.add_argument("--runs", type=int, default=1, help="renders per spp; the fastest is kept")
    ap.add_argument("--cycles", action="store_true", help="also measure Cycles")
    ap.add_argument("--cycles-arg", action="append", default=[])
    ap.add_argument("--blanch-arg", action="append", default=[])
    ap.add_argument("--measure-arg", action="append", default=[],
                    help="blanch arguments for the measured renders only, not the reference "
                         "(e.g. --measure-arg=--noise-threshold=0.02: adaptive sampling judged "
                         "against the fixed-spp reference)")
    ap.add_argument("--cycles-measure-arg", action="append", default=[],
                    help="cycles_scene.py arguments for the measured renders only (e.g. "
                         "--cycles-measure-arg=--adaptive=0.01: Cycles' adaptive sampling at "
                         "Blender's default threshold, against its fixed-spp reference)")
    ap.add_argument("--blanch", default=None, help="blanch binary (default build/blanch)")
    ap.add_argument("--out", default=os.path.join(ROOT, "renders", "out", "equal_error"))
    ap.add_argument("--json", default=None, help="also write the figures as JSON")
    ap.add_argument("--cpu-time", action="store_true",
                    help="blanch only: time = CPU-seconds / threads instead of wall seconds (a "
                         "shared machine's load disturbs it less)")
    ap.add_argument("--label", default=None, help="name of this configuration in the output")
    a = ap.parse_args()
    a.spp = [int(s) for s in a.spp.split(",") if s]
    a.label_slug = re.sub(r"[^A-Za-z0-9]+", "_", a.label) + "_" if a.label else ""
    if a.seed == a.ref_seed:
        ap.error("--seed and --ref-seed must differ (a prefix of the reference hides the noise)")
    return a


def read_rgba(path):
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise SystemExit("equal_error.py: cannot read %s: %s" % (path, oiio.geterror()))
    spec = inp.spec()
    px = inp.read_image(0, 0, 0, spec.nchannels, "float")
    inp.close()
    px = np.asarray(px).reshape(spec.height, spec.width, spec.nchannels)
    names = list(spec.channelnames)
    idx = [names.index(c) for c in ("R", "G", "B")]
    alpha = px[..., names.index("A")] if "A" in names else np.ones(px.shape[:2], np.float32)
    return px[..., idx].astype(np.float64), alpha


def run(cmd, log):
    with open(log, "w") as f:
        p = subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        sys.stderr.write(open(log).read()[-3000:])
        raise SystemExit("equal_error.py: failed (%d): %s" % (p.returncode, " ".join(cmd)))
    return open(log).read()


class Blanch:
    name = "blanch"

    def __init__(self, a):
        self.a = a
        self.bin = a.blanch or os.path.join(ROOT, "build", "blanch")
        if not os.access(self.bin, os.X_OK):
            raise SystemExit("equal_error.py: %s not found (./build.sh build)" % self.bin)
        self.version = subprocess.run([self.bin, "--version"], capture_output=True,
                                      text=True).stdout.strip()

    def render(self, spp, seed, out, reference=False):
        cmd = [self.bin, "render", self.a.job, "--spp", str(spp), "--seed", str(seed),
               "--threads", str(self.a.threads), "-o", out] + self.a.blanch_arg
        if not reference:
            cmd += self.a.measure_arg
        if self.a.res:
            cmd += ["--res", self.a.res]
        text = run(cmd, out + ".log")
        m = re.search(r"threads, ([0-9.e+-]+) s, .* ([0-9.e+-]+) CPU-s", text)
        if not m:
            raise SystemExit("equal_error.py: no timing line in %s.log" % out)
        # CPU-seconds per thread: on a shared machine, less disturbed by others' load
        return float(m.group(2)) / self.a.threads if self.a.cpu_time else float(m.group(1))


class Cycles:
    name = "cycles"

    def __init__(self, a):
        self.a = a
        if subprocess.run(["sh", "-c", "command -v blender"], capture_output=True).returncode:
            raise SystemExit("equal_error.py: blender not found (apt-get install blender)")
        self.version = subprocess.run(["blender", "--version"], capture_output=True,
                                      text=True).stdout.splitlines()[0]

    def render(self, spp, seed, out, reference=False):
        js = out + ".json"
        cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
               os.path.join(ROOT, "bench", "cycles_scene.py"), "--", "--job", self.a.job,
               "--spp", str(spp), "--seed", str(seed), "--threads", str(self.a.threads),
               "--out", out[:-4] + ".png", "--exr", out, "--json", js] + self.a.cycles_arg
        if not reference:
            cmd += self.a.cycles_measure_arg
        if self.a.res:
            cmd += ["--res", self.a.res]
        run(cmd, out + ".log")
        d = json.load(open(js))
        return d["trace_s"] if d["trace_s"] is not None else d["render_s"]


def reference(r, a, key_extra):
    key = hashlib.sha1(json.dumps([open(a.job).read(), a.res, a.ref_spp, a.ref_seed, r.version,
                                   key_extra]).encode()).hexdigest()[:12]
    path = os.path.join(a.out, "ref_%s_%s.exr" % (r.name, key))
    if not os.path.exists(path):
        print("%s: rendering the %d-spp reference (cached as %s)" % (r.name, a.ref_spp, path),
              file=sys.stderr)
        tmp = path[:-4] + ".tmp.exr"
        r.render(a.ref_spp, a.ref_seed, tmp, reference=True)
        os.replace(tmp, path)
    return read_rgba(path)


def measure(r, a, key_extra, mask=None):
    ref, alpha = reference(r, a, key_extra)
    if mask is None:
        mask = alpha >= 1.0
    rows = []
    for spp in a.spp:
        best = None
        for k in range(a.runs):
            out = os.path.join(a.out, "%s_%s%d.exr" % (r.name, a.label_slug, spp))
            t = r.render(spp, a.seed, out)
            best = t if best is None else min(best, t)
        img, _ = read_rgba(out)
        d = (img - ref)[mask]
        mse = float(np.mean(d * d))
        rel = float(np.mean(d * d / (ref[mask] ** 2 + 0.01)))
        rows.append({"spp": spp, "rmse": mse ** 0.5, "relmse": rel, "time_s": best,
                     "inefficiency": mse * best})
        print("%-7s %5d spp  RMSE %.5f  relMSE %.3e  %7.2f s  RMSE^2*t %.3e" % (
            r.name, spp, mse ** 0.5, rel, best, mse * best), file=sys.stderr)
    return {"renderer": r.name, "version": r.version, "rows": rows,
            "ref_mean": ref[mask].mean(axis=0).tolist()}, mask


def main():
    a = parse_args()
    os.makedirs(a.out, exist_ok=True)
    load = open("/proc/loadavg").read().split()[:3]
    b = Blanch(a)
    res = {"job": os.path.abspath(a.job), "ref_spp": a.ref_spp, "seed": a.seed,
           "ref_seed": a.ref_seed, "threads": a.threads, "label": a.label,
           "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "load_before": load}
    res["blanch"], mask = measure(b, a, a.blanch_arg)
    print("\n%s (%s): hand pixels %d, load before %s" % (
        a.label or os.path.basename(a.job), b.version, int(mask.sum()), " ".join(load)))
    print("renderer   spp      RMSE     relMSE     time s   RMSE^2*t")
    for row in res["blanch"]["rows"]:
        print("blanch   %5d  %.5f  %.3e  %8.2f  %.3e" % (row["spp"], row["rmse"], row["relmse"],
                                                       row["time_s"], row["inefficiency"]))
    if a.cycles:
        c = Cycles(a)
        res["cycles"], _ = measure(c, a, a.cycles_arg, mask)
        for row in res["cycles"]["rows"]:
            print("cycles   %5d  %.5f  %.3e  %8.2f  %.3e" % (row["spp"], row["rmse"],
                                                           row["relmse"], row["time_s"],
                                                           row["inefficiency"]))
        print("\n  spp   noise ratio   time ratio   efficiency ratio (blanch/Cycles, < 1 better)")
        res["ratios"] = []
        for rb, rc in zip(res["blanch"]["rows"], res["cycles"]["rows"]):
            e = rb["inefficiency"] / rc["inefficiency"]
            res["ratios"].append({"spp": rb["spp"], "noise": rb["rmse"] / rc["rmse"],
                                  "time": rb["time_s"] / rc["time_s"], "efficiency": e})
            print("%5d   %11.3f   %10.3f   %16.3f" % (rb["spp"], rb["rmse"] / rc["rmse"],
                                                       rb["time_s"] / rc["time_s"], e))
        mb, mc = np.array(res["blanch"]["ref_mean"]), np.array(res["cycles"]["ref_mean"])
        res["reference_mean_difference"] = ((mb - mc) / mc).tolist()
        print("references' mean over the hand, blanch vs Cycles: %s" % " ".join(
            "%+.2f%%" % (100 * x) for x in res["reference_mean_difference"]))
    res["load_after"] = open("/proc/loadavg").read().split()[:3]
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
