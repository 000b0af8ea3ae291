#!/usr/bin/env bash
# Subsurface cost: blanch shader vs subsurface mode, and Cycles' Principled BSDF without vs with
# random-walk subsurface, on the same scene at equal spp, in the same run.
#
#   bench/compare_sss.sh [--job JOB.json] [--spp N] [--res WxH] [--threads N] [--runs N]
#                        [--blanch PATH] [--out DIR] [--no-default-job]
#
# Defaults: bench/skin_job.json (bench/default_job.json's scene, camera and lights with blanch's
# skin material at zero force, so its albedo is the baked base texture), 64 spp, 512x512,
# 2 threads, 2 runs, fastest run of each of the four renders kept. Each run alternates
# blanch shader, Cycles Subsurface 0, blanch subsurface, Cycles Subsurface 1 (random walk:
# RANDOM_WALK_FIXED_RADIUS at Radius 4 pi mfp, blanch's medium; see cycles_scene.py).
# Cycles reads the same albedo: `blanch bake JOB` writes base.exr, which cycles_scene.py maps
# through the glTF UVs (--albedo-texture). Unless --no-default-job, each run also times blanch
# shader vs subsurface on the built-in default job (`blanch render` with no JOB: closer camera,
# index and middle at 8 N), the job whose subsurface cost docs/performance.md bounds at 3x.
# blanch: build/blanch (the lead's build); if it is missing, builds build-sss2/blanch.
#
# Prints the table (blanch seconds: its own render-loop timer; Cycles: render.render() minus
# its sync, and the render call itself), the ratios, and the hand's mean linear colour of each
# PNG. Files in OUT (default renders/out/sss_compare/): the PNGs, sheet.png (2x2: blanch shader,
# blanch subsurface / Cycles SSS 0, Cycles SSS 1), summary.json, logs.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/bench/lib.sh"
compare_setup compare_sss.sh 2,22 --no-default-job DEFAULT_JOB "$ROOT/bench/skin_job.json" \
  "$ROOT/renders/out/sss_compare" build-sss2 "$@"
# Run a private copy: a colleague relinking build/blanch mid-run must not swap binaries between
# the runs (or remove it). BLANCH_SOURCE_DIR is compiled in, so the copy finds scenes/ as well.
blanch_src="$BLANCH ($(date -r "$BLANCH" '+%F %T'))"
cp "$BLANCH" "$OUT/blanch.bin"
BLANCH="$OUT/blanch.bin"

"$BLANCH" bake "$JOB" -o "$OUT/bake" -q
[ -f "$OUT/bake/base.exr" ] || { echo "compare_sss.sh: blanch bake wrote no base.exr" >&2; exit 1; }

# blanch NAME MODE [JOB]: one render, appends "NAME<TAB>seconds<TAB>Mrays/s<TAB>wall" to runs.tsv
blanch() {
  local name="$1" mode="$2" job=("${@:3}")
  local t0 t1 s mr
  t0=$(now)
  "$BLANCH" render "${job[@]}" --mode "$mode" --spp "$SPP" --res "$RES" --threads "$THREADS" \
    -o "$OUT/$name.exr" 2> "$OUT/${name}_run$run.log"
  t1=$(now)
  s=$(sed -n 's/.* threads, \([0-9.e+-]*\) s, \([0-9.e+-]*\) Mrays\/s.*/\1/p' "$OUT/${name}_run$run.log")
  mr=$(sed -n 's/.* threads, \([0-9.e+-]*\) s, \([0-9.e+-]*\) Mrays\/s.*/\2/p' "$OUT/${name}_run$run.log")
  [ -n "$s" ] || { cat "$OUT/${name}_run$run.log" >&2; echo "compare_sss.sh: blanch $name failed" >&2; exit 1; }
  printf '%s\t%s\t%s\t%s\t%s\n' "$run" "$name" "$s" "$mr" "$(echo "$t1 - $t0" | bc -l)" >> "$OUT/runs.tsv"
  printf 'run %d: %-26s %7.2f s (%s Mrays/s)\n' "$run" "blanch $name" "$s" "$mr" >&2
}

# cycles SSS: one render, appends "NAME<TAB>trace<TAB>render<TAB>wall"
cycles() {
  local name="cycles_sss$1" t0 t1 tr rr
  t0=$(now)
  blender -b --factory-startup --python-exit-code 1 --python "$ROOT/bench/cycles_scene.py" -- \
    --job "$JOB" --material skin --sss "$1" --albedo-texture "$OUT/bake/base.exr" \
    --spp "$SPP" --res "$RES" --threads "$THREADS" \
    --out "$OUT/$name.png" --json "$OUT/${name}_run$run.json" > "$OUT/${name}_run$run.log" 2>&1 ||
    { tail -20 "$OUT/${name}_run$run.log" >&2; echo "compare_sss.sh: Cycles failed" >&2; exit 1; }
  t1=$(now)
  read -r tr rr < <(python3 -c "
import json, sys; d = json.load(open(sys.argv[1]))
print(d['trace_s'] if d['trace_s'] is not None else d['render_s'], d['render_s'])" "$OUT/${name}_run$run.json")
  printf '%s\t%s\t%s\t%s\t%s\n' "$run" "$name" "$tr" "$rr" "$(echo "$t1 - $t0" | bc -l)" >> "$OUT/runs.tsv"
  printf 'run %d: %-26s %7.2f s (render call %.2f s)\n' "$run" "Cycles Subsurface $1" "$tr" "$rr" >&2
}

load_before="$(uptime)"
: > "$OUT/runs.tsv"
for run in $(seq 1 "$RUNS"); do
  blanch shader shader "$JOB"
  cycles 0
  blanch subsurface subsurface "$JOB"
  cycles 1
  if [ "$DEFAULT_JOB" = 1 ]; then
    blanch default_shader shader
    blanch default_subsurface subsurface
  fi
done
load_after="$(uptime)"

# Image statistics and the contact sheet in Blender's Python (numpy and a PNG reader at hand).
cat > "$OUT/summarize.py" <<'PY'
import json, os, sys

import bpy
import numpy as np

argv = sys.argv[sys.argv.index("--") + 1:]
out, job, spp, res, threads, blanch, load_before, load_after = argv[:8]


def srgb_png(path):
    """8-bit sRGB PNG -> linear float RGB, row 0 at the top. bpy gives byte images' stored values."""
    im = bpy.data.images.load(path)
    w, h = im.size
    a = np.array(im.pixels[:], np.float32).reshape(h, w, 4)[::-1, :, :3]
    bpy.data.images.remove(im)
    return np.where(a <= 0.04045, a / 12.92, ((a + 0.055) / 1.055) ** 2.4), a


names = ["shader", "subsurface", "cycles_sss0", "cycles_sss1"]
imgs = {n: srgb_png(os.path.join(out, n + ".png")) for n in names}
enc = imgs["shader"][1]
mask = np.abs(enc - enc[0, 0]).max(-1) > 3.5 / 255  # hand: away from the background colour
npx = int(mask.sum())
means = {n: [float(x) for x in imgs[n][0][mask].mean(0)] for n in names}

# 2x2 contact sheet: blanch shader, blanch subsurface / Cycles SSS 0, Cycles SSS 1
sheet = np.concatenate([np.concatenate([imgs[a][1], imgs[b][1]], 1)
                        for a, b in (("shader", "subsurface"), ("cycles_sss0", "cycles_sss1"))], 0)
H, W = sheet.shape[:2]
rgba = np.concatenate([sheet[::-1], np.ones((H, W, 1), np.float32)], -1)
im = bpy.data.images.new("sheet", W, H)
im.pixels = rgba.ravel()
im.filepath_raw = os.path.join(out, "sheet.png")
im.file_format = "PNG"
im.save()

runs = [l.split("\t") for l in open(os.path.join(out, "runs.tsv")).read().split("\n") if l.strip()]
best = {}
for r in runs:
    name, t = r[1], float(r[2])
    if name not in best or t < best[name][0]:
        best[name] = (t, float(r[3]), float(r[4]))
bs, bss = best["shader"][0], best["subsurface"][0]
cs, css = best["cycles_sss0"][0], best["cycles_sss1"][0]
csr, cssr = best["cycles_sss0"][1], best["cycles_sss1"][1]
cj = json.load(open(os.path.join(out, "cycles_sss1_run1.json")))
summary = {"job": job, "spp": int(spp), "res": res, "threads": int(threads), "runs": int(max(int(r[0]) for r in runs)),
           "blanch": blanch, "blender": cj["blender"], "load_before": load_before.strip(), "load_after": load_after.strip(),
           "best": {k: {"s": v[0], "mrays_or_render_s": v[1], "wall_s": v[2]} for k, v in best.items()},
           "blanch_ratio": bss / bs, "cycles_ratio_trace": css / cs, "cycles_ratio_render": cssr / csr,
           "blanch_subsurface_over_cycles_sss": bss / css, "blanch_shader_over_cycles_nosss": bs / cs,
           "hand_pixels": npx, "hand_mean_linear": means, "cycles_material": cj["albedo"],
           "cycles_settings": cj["settings"], "all_runs": runs}
if "default_subsurface" in best:
    summary["default_job_ratio"] = best["default_subsurface"][0] / best["default_shader"][0]
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=2)

print()
print("Subsurface cost, blanch vs Cycles %s: %s, %s, %s spp, %s threads, fastest of %d alternating runs"
      % (cj["blender"], os.path.basename(job), res, spp, threads, summary["runs"]))
print("load before: %s" % load_before.strip())
print("load after:  %s" % load_after.strip())
print("blanch: %s" % blanch)
print()
print("| renderer | without subsurface (s) | with subsurface (s) | ratio |")
print("|---|---|---|---|")
print("| blanch: shader / subsurface mode | %.2f | %.2f | **%.2f** |" % (bs, bss, bss / bs))
print("| Cycles: Principled, Subsurface 0 / 1 (random walk), path tracing | %.2f | %.2f | **%.2f** |" % (cs, css, css / cs))
print("| Cycles: the same, render call incl. sync | %.2f | %.2f | %.2f |" % (csr, cssr, cssr / csr))
print("| blanch / Cycles (path tracing) | %.2f | %.2f | |" % (bs / cs, bss / css))
if "default_subsurface" in best:
    ds, dss = best["default_shader"][0], best["default_subsurface"][0]
    print("| blanch, built-in default job (8 N, closer camera) | %.2f | %.2f | **%.2f** |" % (ds, dss, dss / ds))
print()
print("same-run pairs (run: blanch subsurface/shader, Cycles SSS 1/0, blanch/Cycles with SSS%s):"
      % (", default job subsurface/shader" if "default_subsurface" in best else ""))
per = {}
for r in runs:
    per.setdefault(r[0], {})[r[1]] = float(r[2])
for k in sorted(per, key=int):
    t = per[k]
    line = "  run %s: %.2f  %.2f  %.2f" % (k, t["subsurface"] / t["shader"], t["cycles_sss1"] / t["cycles_sss0"],
                                          t["subsurface"] / t["cycles_sss1"])
    if "default_subsurface" in t:
        line += "  %.2f" % (t["default_subsurface"] / t["default_shader"])
    print(line)
print()
print("hand mean linear RGB (%d px, sRGB PNGs):" % npx)
for n in names:
    print("  %-12s %.4f %.4f %.4f" % ((n,) + tuple(means[n])))
print()
print("files: %s/{shader,subsurface,cycles_sss0,cycles_sss1,sheet}.png, summary.json" % out)
sys.stdout.flush()
PY
blender -b --factory-startup --python-exit-code 1 --python "$OUT/summarize.py" -- \
  "$OUT" "$JOB" "$SPP" "$RES" "$THREADS" "$blanch_src" "$load_before" "$load_after" > "$OUT/summarize.log" 2>&1 ||
  { tail -20 "$OUT/summarize.log" >&2; echo "compare_sss.sh: summary failed" >&2; exit 1; }
sed -n '/^Subsurface cost/,/^files:/p' "$OUT/summarize.log" | tee "$OUT/table.md"
