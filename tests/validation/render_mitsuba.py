#!/usr/bin/env python3
"""Render caustic's canonical Cornell scene with Mitsuba 3, as an independent reference.

    render_mitsuba.py --out FILE.exr --spp N --passes K --seed S

The image is rendered K times with independent seeds. The EXR holds
  R, G, B                          mean over the K passes (linear radiance)
  variance.R, variance.G, variance.B   variance of that mean (sample variance / K)
and header attributes spp_per_pass, passes, seed, render_script_sha256 (the same
values also go to FILE.exr.json), so compare_blocks.py can test within noise.

The scene mirrors the canonical caustic scene; every choice that could make the two
renderers disagree for reasons other than a bug is spelled out below.
"""
import argparse
import hashlib
import json
import os
import sys
import time


def find_libllvm():
    """Dr.Jit dlopens libLLVM; Debian's libllvm19 does not use the name it looks for."""
    if os.environ.get("DRJIT_LIBLLVM_PATH"):
        return
    for cand in ("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1",
                 "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
                 "/usr/lib/x86_64-linux-gnu/libLLVM-19.so.1"):
        if os.path.exists(cand):
            os.environ["DRJIT_LIBLLVM_PATH"] = cand
            return


find_libllvm()
import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402
import numpy as np  # noqa: E402

# A Python BSDF is called once per wavefront, not per ray, only in a JIT variant.
mi.set_variant("llvm_ad_rgb")

T = mi.ScalarTransform4f
IOR = 1.5


class SchlickDielectric(mi.BSDF):
    """Smooth dielectric with Schlick's Fresnel and *no* eta^2 radiance scaling.

    This is caustic's glass, not Mitsuba's `dielectric` (which uses exact Fresnel and
    divides refracted radiance by eta^2). Schlick's cosine is taken on the less dense
    side: the incidence angle when entering, the refracted angle when leaving; total
    internal reflection gives F = 1. Reflection is chosen with probability F, so both
    lobes carry weight 1.
    """

    def __init__(self, props):
        mi.BSDF.__init__(self, props)
        self.eta = props.get("eta", IOR)  # inside / outside
        self.m_components = [mi.BSDFFlags.DeltaReflection | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide,
                             mi.BSDFFlags.DeltaTransmission | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
                             | mi.BSDFFlags.NonSymmetric]
        self.m_flags = self.m_components[0] | self.m_components[1]

    def _fresnel(self, cos_i):
        """Return (F, cos_t, eta_rel) for a local incident cosine of either sign."""
        entering = cos_i > 0
        eta_rel = dr.select(entering, self.eta, 1.0 / self.eta)  # n_transmitted / n_incident
        sin2_t = (1.0 - cos_i * cos_i) / (eta_rel * eta_rel)
        tir = sin2_t >= 1.0
        cos_t = dr.safe_sqrt(1.0 - sin2_t)
        f0 = ((self.eta - 1.0) / (self.eta + 1.0)) ** 2
        # Less dense side: outside when entering (|cos_i|), the refracted ray when leaving.
        c = dr.select(entering, dr.abs(cos_i), cos_t)
        f = f0 + (1.0 - f0) * dr.power(1.0 - c, 5)
        return dr.select(tir, 1.0, f), cos_t, eta_rel

    def sample(self, ctx, si, sample1, sample2, active):
        cos_i = mi.Frame3f.cos_theta(si.wi)
        f, cos_t, eta_rel = self._fresnel(cos_i)

        has_r = ctx.is_enabled(mi.BSDFFlags.DeltaReflection, 0)
        has_t = ctx.is_enabled(mi.BSDFFlags.DeltaTransmission, 1)
        # With both lobes enabled pick proportionally to F (weight 1); with one lobe
        # only (a restricted context) the weight is that lobe's probability instead.
        if has_r and has_t:
            pick_r = sample1 <= f
            weight_r, weight_t = mi.Float(1.0), mi.Float(1.0)
            pdf = dr.select(pick_r, f, 1.0 - f)
        else:
            pick_r = mi.Bool(has_r)
            weight_r, weight_t = f, 1.0 - f
            pdf = mi.Float(1.0)

        bs = dr.zeros(mi.BSDFSample3f)
        wo_r = mi.Vector3f(-si.wi.x, -si.wi.y, si.wi.z)
        # Snell in the local frame: tangential part scales by 1/eta_rel, and the ray
        # continues on the other side of the surface.
        wo_t = mi.Vector3f(-si.wi.x / eta_rel, -si.wi.y / eta_rel, -dr.sign(cos_i) * cos_t)
        bs.wo = dr.select(pick_r, wo_r, wo_t)
        bs.pdf = pdf
        bs.eta = dr.select(pick_r, 1.0, eta_rel)  # only used by Russian roulette
        bs.sampled_component = dr.select(pick_r, mi.UInt32(0), mi.UInt32(1))
        bs.sampled_type = dr.select(pick_r, mi.UInt32(+mi.BSDFFlags.DeltaReflection),
                                    mi.UInt32(+mi.BSDFFlags.DeltaTransmission))
        weight = dr.select(pick_r, weight_r, weight_t)
        ok = active & (cos_i != 0) & (pdf > 0)
        return bs, dr.select(ok, mi.Color3f(weight), mi.Color3f(0.0))

    # A delta BSDF has no value or density for any direction chosen by someone else.
    def eval(self, ctx, si, wo, active):
        return mi.Color3f(0.0)

    def pdf(self, ctx, si, wo, active):
        return mi.Float(0.0)

    def eval_pdf(self, ctx, si, wo, active):
        return mi.Color3f(0.0), mi.Float(0.0)

    def traverse(self, callback):
        pass

    def parameters_changed(self, keys):
        pass

    def to_string(self):
        return f"SchlickDielectric[eta={self.eta}]"


mi.register_bsdf("schlick_dielectric", lambda props: SchlickDielectric(props))


def lambert(rgb):
    # caustic's surfaces reflect from both sides; Mitsuba's diffuse is one-sided.
    return {"type": "twosided", "bsdf": {"type": "diffuse",
                                          "reflectance": {"type": "rgb", "value": rgb}}}


def scene_dict(spp, size=256):
    white, red, blue = [0.75, 0.75, 0.75], [0.75, 0.25, 0.25], [0.25, 0.25, 0.75]
    # Mitsuba's `rectangle` spans [-1,1]^2 in z=0 with normal +z; each transform below
    # puts it on one face of the [-1,1] x [0,2] x [-1,1] room (normals point inwards).
    return {
        "type": "scene",
        # Path tracing without a depth limit; Russian roulette keeps it finite and
        # unbiased. Rays that leave through the open front see black (no emitter).
        "integrator": {"type": "path", "max_depth": -1},
        "sensor": {
            "type": "perspective",
            "fov": 40.0,
            "fov_axis": "y",
            "to_world": T().look_at(origin=[0, 1, 3.6], target=[0, 1, 0], up=[0, 1, 0]),
            "sampler": {"type": "independent", "sample_count": spp},
            "film": {
                "type": "hdrfilm", "width": size, "height": size,
                "pixel_format": "rgb", "component_format": "float32",
                # Box filter: a pixel is the plain mean of radiance over its square.
                "rfilter": {"type": "box"},
            },
        },
        "floor": {"type": "rectangle", "to_world": T().rotate([1, 0, 0], -90),
                  "bsdf": lambert(white)},
        "ceiling": {"type": "rectangle",
                    "to_world": T().translate([0, 2, 0]).rotate([1, 0, 0], 90),
                    "bsdf": lambert(white)},
        "back": {"type": "rectangle", "to_world": T().translate([0, 1, -1]),
                 "bsdf": lambert(white)},
        "left": {"type": "rectangle",
                 "to_world": T().translate([-1, 1, 0]).rotate([0, 1, 0], 90),
                 "bsdf": lambert(red)},
        "right": {"type": "rectangle",
                  "to_world": T().translate([1, 1, 0]).rotate([0, 1, 0], -90),
                  "bsdf": lambert(blue)},
        # 0.5 x 0.5 square light just below the ceiling; `area` emits only on the
        # front side, which the rotation turns to face -y. It reflects nothing.
        "light": {"type": "rectangle",
                  "to_world": T().translate([0, 1.98, 0]).rotate([1, 0, 0], 90).scale(0.25),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.0}},
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [15.0, 15.0, 15.0]}}},
        # material "none" is Mitsuba's ideal mirror (reflectance 1).
        "mirror_ball": {"type": "sphere", "center": [-0.45, 0.35, -0.35], "radius": 0.35,
                        "bsdf": {"type": "conductor", "material": "none"}},
        "glass_ball": {"type": "sphere", "center": [0.45, 0.35, 0.35], "radius": 0.35,
                       "bsdf": {"type": "schlick_dielectric", "eta": IOR}},
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="output EXR")
    ap.add_argument("--spp", type=int, default=256, help="samples per pixel per pass")
    ap.add_argument("--passes", type=int, default=16, help="independent passes (>= 2)")
    ap.add_argument("--seed", type=int, default=1, help="base seed; pass k uses seed*1000003+k")
    ap.add_argument("--size", type=int, default=256, help="image width = height (default 256)")
    args = ap.parse_args(argv)
    if args.passes < 2:
        ap.error("--passes must be >= 2 to estimate the variance")

    with open(__file__, "rb") as fh:
        script_hash = hashlib.sha256(fh.read()).hexdigest()

    scene = mi.load_dict(scene_dict(args.spp, args.size))
    # Accumulate in float64: the mean and the variance estimate both come from these.
    total = np.zeros((args.size, args.size, 3))
    total_sq = np.zeros_like(total)
    t_start = time.time()
    for k in range(args.passes):
        t0 = time.time()
        # Seeds are spread so that renders with neighbouring --seed never share a pass.
        img = np.array(mi.render(scene, spp=args.spp, seed=args.seed * 1000003 + k), dtype=np.float64)
        if not np.all(np.isfinite(img)):
            print(f"render_mitsuba: pass {k} produced non-finite pixels", file=sys.stderr)
            return 1
        total += img
        total_sq += img * img
        print(f"render_mitsuba: pass {k + 1}/{args.passes}: {time.time() - t0:.1f} s, "
              f"mean RGB {img.reshape(-1, 3).mean(axis=0)}", flush=True)
    k = args.passes
    mean = total / k
    sample_var = np.maximum(total_sq - k * mean * mean, 0.0) / (k - 1)
    var_of_mean = sample_var / k

    data = np.concatenate([mean, var_of_mean], axis=2).astype(np.float32)
    bmp = mi.Bitmap(data, mi.Bitmap.PixelFormat.MultiChannel,
                    ["R", "G", "B", "variance.R", "variance.G", "variance.B"])
    meta = {"spp_per_pass": args.spp, "passes": k, "seed": args.seed,
            "renderer": f"mitsuba {mi.__version__} {mi.variant()}",
            "render_script_sha256": script_hash}
    md = bmp.metadata()
    for key, value in meta.items():
        md[key] = value
    bmp.write(args.out)
    meta["seconds_total"] = round(time.time() - t_start, 1)
    meta["mean_rgb"] = [float(x) for x in mean.reshape(-1, 3).mean(axis=0)]
    with open(args.out + ".json", "w") as fh:
        json.dump(meta, fh, indent=2)
    print(f"render_mitsuba: wrote {args.out} ({k} x {args.spp} spp, {meta['seconds_total']} s), "
          f"mean RGB {meta['mean_rgb']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
