#!/usr/bin/python3
"""Bias of adaptive sampling on a heavy-tailed scene (docs/rendering.md, "Adaptive sampling's
bias"): K adaptive renders against a fixed-spp reference, per pixel and channel.

  bench/adaptive_bias.py --job JOB [--res 64x64] [--threshold 0.1] [--metric image|pixel]
                         [--max-spp 1024] [--seeds 16] [--ref-spp 4096] [--ref-renders 8]
                         [--threads 2] [--blanch PATH] [--out DIR]

The reference is --ref-renders fixed renders of ref_spp / ref_renders samples each (seeds 5001...),
the adaptive image K renders at the threshold (seeds 1...). Each pixel's two means have standard
errors from their own spread over the renders; z = (adaptive - reference) / sqrt(se_a^2 + se_r^2)
for each of R, G, B. Printed for the whole image and for the hand (alpha > 0.5): mean z^2 (about
1.1-1.2 for unbiased estimates with these degrees of freedom; heavy tails make the variance
estimates noisy, which raises it), the share of |z| > 4, and the region's mean adaptive /
reference per channel with its standard error. A pixel metric or threshold that locks pixels out
shows as a ratio below 1 and a large share of |z| > 4. Needs /usr/bin/python3 with numpy and
OpenImageIO.
"""

import argparse
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import equal_error as ee  # noqa: E402


def read_samples(path):
    import OpenImageIO as oiio
    inp = oiio.ImageInput.open(path)
    spec = inp.spec()
    px = np.asarray(inp.read_image(0, 0, 0, spec.nchannels, "float"))
    inp.close()
    px = px.reshape(spec.height, spec.width, spec.nchannels)
    return px[..., list(spec.channelnames).index("samples")]


def render(a, spp, seed, out, extra):
    cmd = [a.blanch, "render", a.job, "--res", a.res, "--spp", str(spp), "--seed", str(seed),
           "--threads", str(a.threads), "-q", "-o", out] + extra
    if not os.path.exists(out):
        subprocess.run(cmd, check=True)
    return out


def stats(imgs):
    s = np.stack(imgs)
    return s.mean(axis=0), s.std(axis=0, ddof=1) / np.sqrt(len(imgs))


def main():
    ap = argparse.ArgumentParser(prog="adaptive_bias.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--job", required=True)
    ap.add_argument("--res", default="64x64")
    ap.add_argument("--threshold", type=float, default=0.1)
    ap.add_argument("--metric", default="image", choices=["image", "pixel"])
    ap.add_argument("--max-spp", type=int, default=1024)
    ap.add_argument("--seeds", type=int, default=16)
    ap.add_argument("--ref-spp", type=int, default=4096)
    ap.add_argument("--ref-renders", type=int, default=8)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--blanch", default=os.path.join(ee.ROOT, "build", "blanch"))
    ap.add_argument("--out", default=os.path.join(ee.ROOT, "renders", "out", "adaptive_bias"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    per = a.ref_spp // a.ref_renders
    ref, alpha = [], None
    for k in range(a.ref_renders):
        p = render(a, per, 5001 + k, os.path.join(a.out, "ref_%d_%d.exr" % (per, k)), [])
        px, alpha = ee.read_rgba(p)
        ref.append(px)
    ada, spp = [], []
    tag = "%s_%g_%d" % (a.metric, a.threshold, a.max_spp)
    for k in range(a.seeds):
        p = render(a, a.max_spp, 1 + k, os.path.join(a.out, "ada_%s_%d.exr" % (tag, k)),
                   ["--noise-threshold", str(a.threshold), "--noise-metric", a.metric])
        ada.append(ee.read_rgba(p)[0])
        spp.append(read_samples(p))
    mr, sr = stats(ref)
    ma, sa = stats(ada)
    se2 = sa * sa + sr * sr
    # Noiseless pixels (a constant sky seen directly) differ only by float rounding of sums
    # over different sample counts: left out of the z-test, their largest difference printed.
    noisy = se2 > 1e-10 * (ma * ma + mr * mr)
    z = (ma - mr) / np.sqrt(np.maximum(se2, 1e-30))
    spp = np.mean(spp, axis=0)
    hand = alpha > 0.5
    print("%s, %s metric, T %g, <= %d spp, %d seeds; reference %d x %d spp; %s" %
          (os.path.basename(a.job), a.metric, a.threshold, a.max_spp, a.seeds, a.ref_renders,
           per, a.res))
    for name, m in (("image", np.ones_like(hand)), ("hand", hand)):
        zz = z[m & noisy.all(axis=2)]
        flat = m & ~noisy.any(axis=2)
        flat_diff = (np.abs(ma - mr)[flat] / np.maximum(mr[flat], 1e-30)).max() if flat.any() else 0
        ratio = ma[m].mean(axis=0) / mr[m].mean(axis=0)
        # the region mean's standard error from the per-pixel ones (pixels independent)
        n = m.sum()
        se = np.sqrt((sa[m] ** 2).sum(axis=0) / n**2 + (sr[m] ** 2).sum(axis=0) / n**2)
        se_ratio = se / mr[m].mean(axis=0)
        print("  %-5s %5d px (%d noiseless, off by <= %.1e)  mean spp %6.1f  mean z^2 %.3f  "
              "|z|>4 %.2f %%  adaptive/ref R G B %s (se %s)" %
              (name, n, flat.sum(), flat_diff, spp[m].mean(), (zz ** 2).mean(),
               100 * (np.abs(zz) > 4).mean(), " ".join("%.4f" % r for r in ratio),
               " ".join("%.4f" % s for s in se_ratio)))


if __name__ == "__main__":
    main()
