#!/usr/bin/env python3
"""Block-by-block test of two renders of the same scene, within their noise.

    compare_blocks.py CAUSTIC.exr MITSUBA.exr [--block 16] [--alpha 0.01] [--report DIR]
    compare_blocks.py --self-test MITSUBA_A.exr MITSUBA_B.exr [--report DIR]

Each EXR needs channels R, G, B (per-pixel mean radiance) and variance.R, variance.G,
variance.B (variance of that per-pixel mean). Row 0 is the top of the image.

For every B x B block and channel the block means are compared with a two-sided z
test on their difference (Welch: the two variances simply add). Block variance is
sum of pixel variances / B^4, which assumes pixels are independent; that holds for
renderers that draw fresh samples for every pixel. The three whole-image channel
means are tested as well (they catch small biases that are spread thinly over all
blocks). The family of all these tests is held at --alpha with the Sidak correction.

Exit status: 0 all tests pass, 1 some test fails, 2 bad input (named on stderr).
In --self-test mode the two files are independent Mitsuba renders, and the script
checks that the comparison passes on them and fails on doctored copies.
"""
import argparse
import json
import math
import os
import sys
import tempfile
from statistics import NormalDist

import mitsuba as mi
import numpy as np

# Reading and writing bitmaps needs no JIT; the scalar variant avoids needing LLVM.
mi.set_variant("scalar_rgb")

CHANNELS = ["R", "G", "B"]
VAR_CHANNELS = ["variance." + c for c in CHANNELS]


class BadInput(Exception):
    pass


def load(path):
    """Return (mean HxWx3, var HxWx3, metadata dict) in float64."""
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    try:
        bmp = mi.Bitmap(path)
    except Exception as exc:  # Mitsuba raises RuntimeError with its own message
        raise BadInput(f"{path}: cannot read as an image ({exc})")
    names = [bmp.struct_()[i].name for i in range(bmp.channel_count())]
    missing = [c for c in CHANNELS + VAR_CHANNELS if c not in names]
    if missing:
        raise BadInput(f"{path}: missing channel(s) {', '.join(missing)} "
                       f"(has {', '.join(names)})")
    data = np.array(bmp, dtype=np.float64).reshape(bmp.height(), bmp.width(), len(names))
    mean = data[:, :, [names.index(c) for c in CHANNELS]]
    var = data[:, :, [names.index(c) for c in VAR_CHANNELS]]
    if not (np.all(np.isfinite(mean)) and np.all(np.isfinite(var))):
        raise BadInput(f"{path}: non-finite pixel values")
    if np.any(var < 0):
        raise BadInput(f"{path}: negative variance values")
    md = bmp.metadata()
    meta = {k: md[k] for k in md.keys()
            if k in ("spp_per_pass", "passes", "seed", "renderer", "spp")}
    return mean, var, meta


def block_sums(img, b):
    h, w, c = img.shape
    return img.reshape(h // b, b, w // b, b, c).sum(axis=(1, 3))


def compare(a, b, block, alpha, labels=("caustic", "mitsuba"), report=None, out=sys.stdout):
    """Run the tests on two (mean, var, meta) triples.

    Returns (all tests passed, set of (block x, block y) that failed in any channel)."""
    (ma, va, meta_a), (mb, vb, meta_b) = a, b
    if ma.shape != mb.shape:
        raise BadInput(f"{labels[1]} image is {mb.shape[1]}x{mb.shape[0]} but {labels[0]} "
                       f"image is {ma.shape[1]}x{ma.shape[0]}")
    h, w, _ = ma.shape
    if h % block or w % block:
        raise BadInput(f"image size {w}x{h} is not a multiple of --block {block}")
    p = print if out is None else (lambda *x: print(*x, file=out))

    n2 = float(block * block)
    # Block means, and the variance of each block mean (pixels independent).
    bma, bmb = block_sums(ma, block) / n2, block_sums(mb, block) / n2
    bva, bvb = block_sums(va, block) / n2 ** 2, block_sums(vb, block) / n2 ** 2
    npix = float(h * w)
    ga, gb = ma.reshape(-1, 3).mean(axis=0), mb.reshape(-1, 3).mean(axis=0)
    gva, gvb = va.reshape(-1, 3).sum(axis=0) / npix ** 2, vb.reshape(-1, 3).sum(axis=0) / npix ** 2

    def zscore(x, y, vx, vy):
        sd = np.sqrt(vx + vy)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = (x - y) / sd
        # Zero variance on both sides (e.g. pixels that see only the light): values
        # equal up to float rounding agree, anything else is a failure.
        return np.where(sd > 0, z, np.where(np.isclose(x, y, rtol=1e-5, atol=0.0), 0.0, np.inf))

    zb = zscore(bma, bmb, bva, bvb)            # (blocks_y, blocks_x, 3)
    zg = zscore(ga, gb, gva, gvb)              # (3,)
    ntests = zb.size + zg.size
    # Sidak: each test at 1-(1-alpha)^(1/m) keeps P(any false failure) = alpha.
    alpha_one = -math.expm1(math.log1p(-alpha) / ntests)
    zcrit = -NormalDist().inv_cdf(alpha_one / 2)

    nby, nbx = zb.shape[:2]
    p(f"images: {w}x{h}  {labels[0]} {meta_a or ''}  {labels[1]} {meta_b or ''}")
    p(f"blocks: {nbx}x{nby} = {nbx * nby} of {block}x{block} px; tests: {ntests} "
      f"(blocks x 3 channels + 3 whole-image means); family alpha {alpha} (Sidak) -> |z| < {zcrit:.3f}")
    for va_, name in ((va, labels[0]), (vb, labels[1])):
        if not np.any(va_ > 0):
            p(f"WARNING: {name} variance channels are all zero; the test relies on the other image's noise only")

    p("")
    p(f"{'channel':8}{labels[0] + ' mean':>16}{labels[1] + ' mean':>16}{'rel diff':>11}{'z':>9}"
      f"{'median block rel sigma':>25}{'mean z^2':>10}")
    with np.errstate(divide="ignore", invalid="ignore"):
        rel_sigma = np.sqrt(bva + bvb) / np.abs(bmb)
    for c, name in enumerate(CHANNELS):
        rel = (ga[c] - gb[c]) / gb[c] if gb[c] != 0 else float("nan")
        finite_z = zb[:, :, c][np.isfinite(zb[:, :, c])]
        p(f"{name:8}{ga[c]:16.6f}{gb[c]:16.6f}{rel * 100:10.3f}%{zg[c]:9.2f}"
          f"{np.nanmedian(rel_sigma[:, :, c]) * 100:24.3f}%{np.mean(finite_z ** 2):10.3f}")
    p("(rel sigma: noise of a block difference relative to the block value, i.e. roughly the\n"
      " smallest relative error one block can show; mean z^2 should be near 1 if the two agree)")

    worst = np.unravel_index(np.argmax(np.abs(zb)), zb.shape)
    p(f"\nworst block |z| = {abs(zb[worst]):.2f} at block (x {worst[1]}, y {worst[0]}) "
      f"channel {CHANNELS[worst[2]]}; worst whole-image |z| = {np.max(np.abs(zg)):.2f}")

    fails = np.argwhere(np.abs(zb) >= zcrit)
    gfails = [c for c in range(3) if abs(zg[c]) >= zcrit]
    if len(fails):
        p(f"\nFAILING blocks ({len(fails)}):")
        p(f"{'block x,y':>10}{'pixels x':>12}{'pixels y':>12}{'ch':>4}"
          f"{labels[0]:>22}{labels[1]:>22}{'z':>8}")
        order = sorted(fails.tolist(), key=lambda t: -abs(zb[tuple(t)]))
        for by, bx, c in order[:50]:
            p(f"{bx:>5},{by:<4}{bx * block:>6}-{(bx + 1) * block - 1:<5}{by * block:>6}-{(by + 1) * block - 1:<5}"
              f"{CHANNELS[c]:>4}{bma[by, bx, c]:>12.5f} ±{math.sqrt(bva[by, bx, c]):<8.5f}"
              f"{bmb[by, bx, c]:>12.5f} ±{math.sqrt(bvb[by, bx, c]):<8.5f}{zb[by, bx, c]:>8.2f}")
        if len(order) > 50:
            p(f"  ... and {len(order) - 50} more")
    for c in gfails:
        p(f"FAILING whole-image mean, channel {CHANNELS[c]}: {ga[c]:.6f} vs {gb[c]:.6f} (z {zg[c]:.2f})")
    ok = not len(fails) and not gfails
    p(f"\nRESULT: {'PASS' if ok else 'FAIL'} ({len(fails) + len(gfails)} of {ntests} tests beyond |z| {zcrit:.3f})")

    if report:
        write_report(report, zb, zg, zcrit, block, bma, bmb, bva, bvb, ok, labels)
        p(f"report written to {report}/ (zmap.png, zmap.txt, summary.json)")
    return ok, {(int(bx), int(by)) for by, bx, _ in fails}


def write_report(d, zb, zg, zcrit, block, bma, bmb, bva, bvb, ok, labels):
    os.makedirs(d, exist_ok=True)
    nby, nbx = zb.shape[:2]
    # PNG: each colour channel shows |z| / z_crit of that colour, so a block at full
    # intensity failed; it is upscaled to the image size to lay over the render.
    inten = np.clip(np.nan_to_num(np.abs(zb) / zcrit, posinf=1.0), 0.0, 1.0)
    img = np.repeat(np.repeat(inten, block, axis=0), block, axis=1)
    mi.Bitmap(np.ascontiguousarray((img * 255 + 0.5).astype(np.uint8)),
              mi.Bitmap.PixelFormat.RGB).write(os.path.join(d, "zmap.png"))
    with open(os.path.join(d, "zmap.txt"), "w") as fh:
        fh.write(f"# signed z = ({labels[0]} - {labels[1]}) / sigma per {block}x{block} block; "
                 f"row 0 = top; fail at |z| >= {zcrit:.3f}\n")
        for c, name in enumerate(CHANNELS):
            fh.write(f"\n# channel {name}\n")
            for by in range(nby):
                fh.write(" ".join(f"{zb[by, bx, c]:6.2f}" for bx in range(nbx)) + "\n")
    summary = {
        "pass": bool(ok), "z_crit": zcrit, "block": block,
        "worst_block_abs_z": float(np.max(np.abs(zb))),
        "whole_image_z": [float(x) for x in zg],
        "blocks": [{"bx": int(bx), "by": int(by), "channel": CHANNELS[c], "z": float(zb[by, bx, c]),
                    labels[0]: float(bma[by, bx, c]), labels[1]: float(bmb[by, bx, c]),
                    labels[0] + "_sigma": float(math.sqrt(bva[by, bx, c])),
                    labels[1] + "_sigma": float(math.sqrt(bvb[by, bx, c]))}
                   for by in range(nby) for bx in range(nbx) for c in range(3)],
    }
    with open(os.path.join(d, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)


def save(path, mean, var):
    data = np.concatenate([mean, var], axis=2).astype(np.float32)
    mi.Bitmap(np.ascontiguousarray(data), mi.Bitmap.PixelFormat.MultiChannel,
              CHANNELS + VAR_CHANNELS).write(path)


def self_test(path_a, path_b, block, alpha, report):
    """Show the test passes on two honest renders and fails on doctored ones."""
    a, b = load(path_a), load(path_b)
    ma, va, _ = a
    mb, vb, meta_b = b
    h, w, _ = mb.shape
    # A diffuse back-wall block near the image centre: moderate, well-converged radiance.
    by, bx = (h // block) // 2 - 2, (w // block) // 2
    results = []

    def case(name, expect_pass, x, report_sub):
        print(f"\n===== self-test: {name} (expect {'PASS' if expect_pass else 'FAIL'}) =====")
        ok, failed = compare(x, a, block, alpha, labels=("test", "ref"),
                             report=os.path.join(report, report_sub) if report else None)
        results.append((name, ok == expect_pass))
        return failed

    case("independent render vs reference", True, b, "independent")
    case("independent render scaled by 1.02", False, (mb * 1.02, vb * 1.02 ** 2, meta_b), "scaled")
    bumped = mb.copy()
    bumped[by * block:(by + 1) * block, bx * block:(bx + 1) * block, :] *= 1.05
    failed = case(f"one block (x {bx}, y {by}) brightened by 5%", False, (bumped, vb, meta_b), "one_block")
    results.append(("the only failing block is the doctored one", failed == {(bx, by)}))
    # Bad input must be reported as such (exit 2), not as a render mismatch.
    with tempfile.TemporaryDirectory() as tmp:
        small = os.path.join(tmp, "small.exr")
        save(small, mb[: h // 2], vb[: h // 2])
        code = main([small, path_a, "--block", str(block)])
        results.append(("size mismatch gives exit 2", code == 2))
        novar = os.path.join(tmp, "novar.exr")
        mi.Bitmap(np.ascontiguousarray(mb.astype(np.float32)), mi.Bitmap.PixelFormat.RGB).write(novar)
        code = main([novar, path_a, "--block", str(block)])
        results.append(("missing variance channels give exit 2", code == 2))

    print("\n===== self-test summary =====")
    for name, good in results:
        print(f"{'ok  ' if good else 'BAD '} {name}")
    npass = sum(g for _, g in results)
    print(f"self-test: {npass} passed, {len(results) - npass} failed")
    return 0 if npass == len(results) else 1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("caustic", help="caustic's render (or, with --self-test, Mitsuba render A)")
    ap.add_argument("mitsuba", help="Mitsuba reference (or, with --self-test, Mitsuba render B)")
    ap.add_argument("--block", type=int, default=16, help="block size in pixels (default 16)")
    ap.add_argument("--alpha", type=float, default=0.01, help="family-wise false-failure rate (default 0.01)")
    ap.add_argument("--report", help="directory for zmap.png, zmap.txt, summary.json")
    ap.add_argument("--self-test", action="store_true",
                    help="treat the two files as independent Mitsuba renders and check the test itself")
    args = ap.parse_args(argv)
    if args.block < 1 or not 0 < args.alpha < 1:
        print("compare_blocks: --block must be >= 1 and 0 < --alpha < 1", file=sys.stderr)
        return 2
    try:
        if args.self_test:
            return self_test(args.caustic, args.mitsuba, args.block, args.alpha, args.report)
        ok, _ = compare(load(args.caustic), load(args.mitsuba), args.block, args.alpha, report=args.report)
        return 0 if ok else 1
    except BadInput as exc:
        print(f"compare_blocks: bad input: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
