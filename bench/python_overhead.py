#!/usr/bin/env python3
# The overhead of a Python render over the CLI's (docs/performance.md, "Python module"): the
# default job rendered and written as EXR + PNG by `blanch render` and by
# `python3 -c "import blanch; blanch.render().write(...)"`, alternating, N times each, in one
# run; wall time of each whole process (start-up, import, scene build, render, write) and the
# render loop's own time (the CLI's "S s" line, RenderResult.stats["seconds"]), and each
# process's CPU time (user + system, from wait4), which a loaded machine stretches far less
# than wall time.
# Usage, from the repository root after ./build.sh build:
#   /usr/bin/python3 bench/python_overhead.py [N] [extra blanch render args...]
import os, re, statistics, subprocess, sys, tempfile, time

n = int(sys.argv[1]) if len(sys.argv) > 1 else 3
extra = sys.argv[2:]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
blanch = os.path.join(root, "build", "blanch")
env = dict(os.environ, PYTHONPATH=os.path.join(root, "build", "python"))
tmp = tempfile.mkdtemp()


def kwargs_of(args):
    kw = {}
    for k, v in zip(args[::2], args[1::2]):
        if k == "--spp": kw["spp"] = int(v)
        elif k == "--res": kw["resolution"] = tuple(int(x) for x in v.split("x"))
        else: raise SystemExit(f"python_overhead.py: {k} is not handled")
    return kw


code = ("import blanch, sys; r = blanch.render(**%r); r.write(sys.argv[1]); "
        "print('render', r.stats['seconds'])" % kwargs_of(extra))
walls = {"cli": [], "python": []}
loops = {"cli": [], "python": []}
cpus = {"cli": [], "python": []}
for i in range(n):
    for kind in ("cli", "python"):
        out = os.path.join(tmp, f"{kind}.exr")
        cmd = ([blanch, "render", "-o", out, *extra] if kind == "cli" else
               [sys.executable, "-c", code, out])
        t0 = time.perf_counter()
        with open(os.path.join(tmp, "out"), "w+") as so, open(os.path.join(tmp, "err"), "w+") as se:
            child = subprocess.Popen(cmd, env=env, stdout=so, stderr=se, text=True)
            _, status, usage = os.wait4(child.pid, 0)
            child.returncode = os.waitstatus_to_exitcode(status)
            walls[kind].append(time.perf_counter() - t0)
            so.seek(0)
            se.seek(0)
            p = subprocess.CompletedProcess(cmd, child.returncode, so.read(), se.read())
        if p.returncode != 0:
            raise SystemExit(f"python_overhead.py: {cmd} exited {p.returncode}:\n{p.stderr}")
        cpus[kind].append(usage.ru_utime + usage.ru_stime)
        if kind == "cli":
            loops[kind].append(float(re.search(r"threads, ([0-9.]+) s", p.stderr).group(1)))
        else:
            loops[kind].append(float(p.stdout.split()[-1]))
        print(f"run {i + 1} {kind:6s} wall {walls[kind][-1]:7.2f} s, render loop "
              f"{loops[kind][-1]:7.2f} s, process CPU {cpus[kind][-1]:7.2f} s", flush=True)
for name, d in (("wall", walls), ("render loop", loops), ("process CPU", cpus)):
    c, p = statistics.median(d["cli"]), statistics.median(d["python"])
    print(f"median {name}: cli {c:.2f} s, python {p:.2f} s, python/cli {p / c:.4f}")
