#!/usr/bin/env bash
# Side-by-side benchmark: blanch vs Blender Cycles (CPU) on the same scene, in the same run.
#
#   bench/compare_cycles.sh [--job JOB.json] [--spp N] [--res WxH] [--threads N] [--runs N]
#                           [--blanch PATH] [--out DIR] [--no-noise-floor]
#
# Defaults: bench/default_job.json (= blanch's built-in job), 64 spp, 512x512, 2 threads,
# 2 runs of each renderer, alternating blanch / Cycles, fastest run of each kept.
# blanch: build/blanch (the lead's build); if it is missing, builds build-cycles/blanch.
# Cycles: blender -b --factory-startup --python bench/cycles_scene.py (Blender 3.4.1, Debian).
#
# Prints a table: blanch render seconds (its own timer: path tracing only) and wall clock;
# Cycles render-call seconds, its sync part, the path-tracing rest, and wall clock (Blender
# start-up, import, sync, render, PNG); the ratios blanch/Cycles; and the image difference
# of the two PNGs (8-bit sRGB), next to blanch-vs-blanch with another seed (the noise floor).
# Everything lands in OUT (default renders/out/cycles_compare/), incl. summary.json and
# diff.png (|blanch - Cycles| x 4).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/bench/lib.sh"
compare_setup compare_cycles.sh 2,17 --no-noise-floor NOISE_FLOOR "$ROOT/bench/default_job.json" \
  "$ROOT/renders/out/cycles_compare" build-cycles "$@"
load_before="$(uptime)"

: > "$OUT/runs.tsv"
for run in $(seq 1 "$RUNS"); do
  # blanch (its stderr line: "... 2 threads, 12.3 s, 4.5 Mrays/s")
  t0=$(now)
  "$BLANCH" render "$JOB" --spp "$SPP" --res "$RES" --threads "$THREADS" \
    -o "$OUT/blanch.exr" 2> "$OUT/blanch_run$run.log"
  t1=$(now)
  b_s=$(sed -n 's/.* threads, \([0-9.e+-]*\) s, \([0-9.e+-]*\) Mrays\/s.*/\1/p' "$OUT/blanch_run$run.log")
  b_mr=$(sed -n 's/.* threads, \([0-9.e+-]*\) s, \([0-9.e+-]*\) Mrays\/s.*/\2/p' "$OUT/blanch_run$run.log")
  [ -n "$b_s" ] || { cat "$OUT/blanch_run$run.log" >&2; echo "compare_cycles.sh: blanch failed" >&2; exit 1; }
  b_wall=$(echo "$t1 - $t0" | bc -l)

  # Cycles
  t0=$(now)
  blender -b --factory-startup --python-exit-code 1 --python "$ROOT/bench/cycles_scene.py" -- \
    --job "$JOB" --spp "$SPP" --res "$RES" --threads "$THREADS" \
    --out "$OUT/cycles.png" --json "$OUT/cycles_run$run.json" > "$OUT/cycles_run$run.log" 2>&1 ||
    { tail -20 "$OUT/cycles_run$run.log" >&2; echo "compare_cycles.sh: Cycles failed" >&2; exit 1; }
  t1=$(now)
  c_wall=$(echo "$t1 - $t0" | bc -l)
  read -r c_render c_sync c_trace < <(python3 -c "
import json, sys; d = json.load(open(sys.argv[1]))
print(d['render_s'], d['sync_s'] if d['sync_s'] is not None else 'nan', d['trace_s'] if d['trace_s'] is not None else 'nan')" \
    "$OUT/cycles_run$run.json")
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$run" "$b_s" "$b_mr" "$b_wall" "$c_render" "$c_sync" "$c_trace" "$c_wall" >> "$OUT/runs.tsv"
  printf 'run %d: blanch %.2f s (wall %.2f s) | Cycles render %.2f s = sync %.2f + trace %.2f (wall %.2f s)\n' \
    "$run" "$b_s" "$b_wall" "$c_render" "$c_sync" "$c_trace" "$c_wall" >&2
done
load_after="$(uptime)"

if [ "$NOISE_FLOOR" = 1 ]; then
  "$BLANCH" render "$JOB" --spp "$SPP" --res "$RES" --threads "$THREADS" --seed 1 -q \
    -o "$OUT/blanch_seed1.exr"
fi

python3 - "$OUT" "$JOB" "$SPP" "$RES" "$THREADS" "$BLANCH" "$load_before" "$load_after" <<'PY'
import json, os, struct, sys, zlib

out, job, spp, res, threads, blanch, load_before, load_after = sys.argv[1:9]

def read_png(path):
    """8-bit RGB/RGBA, non-interlaced PNG -> (w, h, channels, bytearray of rows)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, typ = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if typ == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, (path, depth, ctype)
            nc = 3 if ctype == 2 else 4
        elif typ == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * nc
    img = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(nc, stride):
                line[i] = (line[i] + line[i - nc]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                a = line[i - nc] if i >= nc else 0
                line[i] = (line[i] + ((a + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - nc] if i >= nc else 0
                b, c = prev[i], (prev[i - nc] if i >= nc else 0)
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if (pa <= pb and pa <= pc) else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        img[y * stride:(y + 1) * stride] = line
        prev = line
    return w, h, nc, img

def rgb(path):
    w, h, nc, px = read_png(path)
    return w, h, [px[i + c] for i in range(0, len(px), nc) for c in range(3)]

lin = [((v / 255) / 12.92) if v / 255 <= 0.04045 else (((v / 255) + 0.055) / 1.055) ** 2.4 for v in range(256)]

def compare(a, b, mask):
    n = len(a)
    mad = sum(abs(x - y) for x, y in zip(a, b)) / n
    bias = sum(y - x for x, y in zip(a, b)) / n
    la, lb = [lin[v] for v in a], [lin[v] for v in b]
    sel = [i for i in range(n) if mask[i // 3]]
    ma = sum(la[i] for i in sel) / max(1, len(sel))
    mb = sum(lb[i] for i in sel) / max(1, len(sel))
    mad_hand = sum(abs(a[i] - b[i]) for i in sel) / max(1, len(sel))
    return {"mean_abs_diff_8bit": mad, "mean_abs_diff_pct": 100 * mad / 255, "mean_signed_diff_8bit": bias,
            "mean_abs_diff_8bit_hand": mad_hand, "hand_pixels": len(sel) // 3,
            "hand_mean_linear_a": ma, "hand_mean_linear_b": mb, "hand_brightness_ratio_b_over_a": mb / ma if ma else None}

w, h, bl = rgb(os.path.join(out, "blanch.png"))
w2, h2, cy = rgb(os.path.join(out, "cycles.png"))
assert (w, h) == (w2, h2), ((w, h), (w2, h2))
# Hand mask: blanch pixels away from the background (constant environment) colour of the corners.
bgc = bl[0:3]
mask = [max(abs(bl[3 * p + c] - bgc[c]) for c in range(3)) > 3 for p in range(w * h)]
cmp_cy = compare(bl, cy, mask)
cmp_floor = None
seed1 = os.path.join(out, "blanch_seed1.png")
if os.path.exists(seed1):
    cmp_floor = compare(bl, rgb(seed1)[2], mask)

# |blanch - Cycles| x 4 as a grey PNG
rows = b"".join(b"\x00" + bytes(min(255, 4 * max(abs(bl[3 * (y * w + x) + c] - cy[3 * (y * w + x) + c]) for c in range(3)))
                                for x in range(w)) for y in range(h))
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
with open(os.path.join(out, "diff.png"), "wb") as f:
    f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 6)) + chunk(b"IEND", b""))

runs = [l.split("\t") for l in open(os.path.join(out, "runs.tsv")).read().split("\n") if l.strip()]
col = lambda i: [float(r[i]) for r in runs]
b_s, b_mr, b_wall = min(col(1)), max(col(2)), min(col(3))
c_render, c_trace, c_wall = min(col(4)), min(col(6)), min(col(7))
c_sync = min(col(5))
cjson = json.load(open(os.path.join(out, "cycles_run1.json")))
summary = {"job": job, "spp": int(spp), "res": res, "threads": int(threads), "runs": len(runs), "blanch": blanch,
           "blender": cjson["blender"], "load_before": load_before.strip(), "load_after": load_after.strip(),
           "blanch_render_s": b_s, "blanch_mrays_s": b_mr, "blanch_wall_s": b_wall,
           "cycles_render_s": c_render, "cycles_sync_s": c_sync, "cycles_trace_s": c_trace, "cycles_wall_s": c_wall,
           "ratio_blanch_render_over_cycles_trace": b_s / c_trace, "ratio_blanch_render_over_cycles_render": b_s / c_render,
           "ratio_wall": b_wall / c_wall, "image_blanch_vs_cycles": cmp_cy, "image_blanch_seed0_vs_seed1": cmp_floor,
           "cycles_settings": cjson["settings"], "cycles_lights": cjson["lights"], "all_runs": runs}
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=2)

print()
print("blanch vs Cycles %s, %s, %s spp, %s threads, fastest of %d alternating runs" % (cjson["blender"], res, spp, threads, len(runs)))
print("load before: %s" % load_before.strip())
print("load after:  %s" % load_after.strip())
print()
print("| measure | blanch | Cycles | blanch/Cycles |")
print("|---|---|---|---|")
print("| path tracing only (s) | %.2f | %.2f | %.2f |" % (b_s, c_trace, b_s / c_trace))
print("| Cycles render call incl. sync (s) | | %.2f (sync %.2f) | %.2f |" % (c_render, c_sync, b_s / c_render))
print("| wall clock incl. start-up, load, output (s) | %.2f | %.2f | %.2f |" % (b_wall, c_wall, b_wall / c_wall))
print()
def line(name, c):
    print("| %s | %.2f (%.2f %%) | %.2f | %+.2f | %.4f |" % (name, c["mean_abs_diff_8bit"], c["mean_abs_diff_pct"],
          c["mean_abs_diff_8bit_hand"], c["mean_signed_diff_8bit"], c["hand_brightness_ratio_b_over_a"]))
print("| images (8-bit sRGB) | mean abs diff, all px | on the hand | mean signed diff | hand linear mean ratio |")
print("|---|---|---|---|---|")
line("blanch vs Cycles", cmp_cy)
if cmp_floor:
    line("blanch seed 0 vs seed 1 (noise floor)", cmp_floor)
print()
print("files: %s/{blanch.png,cycles.png,diff.png,summary.json}" % out)
PY
