#!/usr/bin/env python3
"""Regenerates every chart and handout figure of caustic from fresh renders (issue 11).

    cmake --build build --target figures
    # or: /usr/bin/python3 tests/benchmark/make_figures.py --bin build/bin --source . --work build/figures-work

17.7 CPU-minutes, i.e. about 9 minutes on 2 idle cores (measured: 1061 CPU-seconds; the
BVH part alone 5 s, --plot-only 3 s). Every render uses --threads 2, and its seconds are its
CPU time / 2: its wall time on 2 idle cores, which stays the same on a shared machine. Each
chart is drawn from a CSV written beside it; --plot-only redraws them without rendering.
Writes:

  handouts/figures/   (students)
    error-vs-time.csv/.png          relMSE against time on cornell-spheres, per method and
    error-vs-time-regions.png       setting, median of 3 seeds with min-max bars; the same per
                                    region (caustic, ceiling, directly lit floor)
    photon-parameters.csv/.png      error (bias^2 and variance) and time against k, maxRadius
                                    and the caustic photon count
    bvh-vs-flat.csv/.png            the flat primitive loop against a BVH, 1 - 10,000 spheres
    refraction-fresnel.png          glass without and with Schlick's Fresnel term
    methods-equal-time.png          cornell-spheres by each method in the same time
    soft-shadow-two-points.png      a soft shadow by correct light sampling and by the
                                    two-point bug of A1.2
    photon-maps.png                 the global and caustic photons as points (--view)
  tests/docs/figures/ (instructors)
    stability-runs.csv, stability-regions.csv, stability.png; the table in tests/docs/stability.md

Needs numpy and matplotlib (Debian: python3-matplotlib). --only picks parts:
speed, parameters, stability, bvh, handout.
"""
import argparse
import csv
import os
import resource
import re
import statistics
import subprocess
import sys
import time

SCENE = "assignments/monte-carlo/scenes/cornell-spheres.ray"
REFERENCE = "assignments/monte-carlo/references/cornell-spheres.path.exr"
THREADS = 2
SEEDS = (101, 102, 103)
QUICK = False  # --quick: few points, for trying the script out
# Pixel rectangles of cornell-spheres at 256 x 256 (x0, y0, x1, y1 from the top left), drawn
# on the reference in error-vs-time-regions.png.
REGIONS = {
    "caustic": (168, 228, 206, 246),  # under the glass sphere: light -> glass -> floor
    "ceiling": (48, 2, 208, 22),  # lit only indirectly
    "floor": (20, 232, 120, 256),  # directly lit floor in front of the mirror sphere
}
PHOTON_DEFAULTS = {"global": 25000, "caustic": 200000, "k": 50, "radius": 0.1, "gather": 4}


def log(message):
    print(f"[{time.strftime('%H:%M:%S')}] {message}", flush=True)


class Renderer:
    def __init__(self, args):
        self.bin = args.bin
        self.source = args.source
        self.work = args.work
        os.makedirs(self.work, exist_ok=True)
        self.reference = os.path.join(args.source, REFERENCE)
        self.seconds = {}
        self.last_cpu = 0.0

    def program(self, name):
        return os.path.join(self.bin, name)

    def run(self, command):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        result = subprocess.run(command, capture_output=True, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if result.returncode != 0:
            sys.exit(f"make_figures: {' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
        self.last_cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return result.stdout + result.stderr

    def render(self, name, options, scene=SCENE, program="trace-reference"):
        """Renders; the time it took is kept in self.seconds[name]: the process's CPU time
        divided by the thread count, i.e. its wall time on that many idle cores. CPU time,
        because the machine the figures are made on is shared and wall time there depends on
        who else runs (it includes reading the scene and writing the files, ~0.05 s)."""
        out = os.path.join(self.work, name + ".exr")
        self.run([self.program(program), os.path.join(self.source, scene), "-o", out, "--threads", str(THREADS), "-q"]
                 + [str(o) for o in options])
        self.seconds[out] = self.last_cpu / THREADS
        return out

    def error(self, exr, reference=None, regions=REGIONS):
        """relMSE, relVariance, relBias2, maxPixel for the image and each region, and the header."""
        command = [self.program("image-error"), exr, reference or self.reference]
        for name, (x0, y0, x1, y1) in regions.items():
            command += ["--region", name, str(x0), str(y0), str(x1), str(y1)]
        values = {}
        for line in self.run(command).splitlines():
            parts = line.split()
            if len(parts) == 2:
                values[parts[0]] = float(parts[1])
            elif len(parts) == 4 and parts[0] == "region":
                values[f"{parts[1]}_{parts[2]}"] = float(parts[3])
        return values


# ---- Error against time ------------------------------------------------------------------

def photon_label(global_photons, caustic_photons, gather):
    k = lambda n: f"{n // 1000}k"
    return f"photon {k(global_photons)}/{k(caustic_photons)}, {gather} gather"


def speed_runs():
    """(method label, kind, options, effort) for the error-against-time chart."""
    runs = []
    for spp in ((4, 16) if QUICK else (16, 64, 256, 1024)):
        runs.append(("path", "path", ["--spp", spp], spp))
        runs.append(("path-no-nee", "path-no-nee", ["--method", "path-no-nee", "--spp", spp], spp))
    photon_settings = [
        (25000, 200000, 4, (1, 2, 4, 8, 16)),  # the defaults
        (6250, 50000, 4, (1, 2, 4, 8, 16)),
        (100000, 800000, 4, (1, 2, 4, 8)),
        (25000, 200000, 1, (1, 2, 4, 8, 16)),
        (25000, 200000, 16, (1, 2, 4, 8)),
    ]
    if QUICK:
        photon_settings = [(25000, 200000, 4, (1, 2)), (6250, 50000, 4, (1, 2))]
    for global_photons, caustic_photons, gather, passes_list in photon_settings:
        for passes in passes_list:
            runs.append((photon_label(global_photons, caustic_photons, gather), "photon",
                         ["--method", "photon", "--passes", passes, "--global-photons", global_photons,
                          "--caustic-photons", caustic_photons, "--gather-rays", gather], passes))
    return runs


SPEED_FIELDS = ["method", "kind", "effort", "seed", "seconds", "wallSeconds", "relMSE", "relVariance", "relBias2", "maxPixel"] + [
    f"{r}_{q}" for r in REGIONS for q in ("relMSE", "relVariance", "relBias2")]


def measure_speed(renderer, path):
    rows = []
    runs = speed_runs()
    for i, (label, kind, options, effort) in enumerate(runs):
        for seed in SEEDS:
            exr = renderer.render(f"speed-{i}-{seed}", options + ["--seed", seed])
            e = renderer.error(exr)
            row = {"method": label, "kind": kind, "effort": effort, "seed": seed, "seconds": renderer.seconds[exr],
                   "wallSeconds": e["renderSeconds"]}
            row.update({f: e[f] for f in SPEED_FIELDS if f in e})
            rows.append(row)
        log(f"  {label}, effort {effort}: {statistics.median(r['seconds'] for r in rows[-len(SEEDS):]):.2f} s, "
            f"relMSE {statistics.median(r['relMSE'] for r in rows[-len(SEEDS):]):.4f}")
    write_csv(path, SPEED_FIELDS, rows)


def write_csv(path, fields, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})


def read_csv(path):
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    for row in rows:
        for key, value in row.items():
            try:
                row[key] = float(value)
            except (TypeError, ValueError):
                pass
    return rows


def curves(rows, error_field):
    """method -> sorted list of (median seconds, median error, min error, max error)."""
    grouped = {}
    for row in rows:
        grouped.setdefault(row["method"], {}).setdefault(row["effort"], []).append(row)
    result = {}
    for method, by_effort in grouped.items():
        points = []
        for effort, group in sorted(by_effort.items()):
            errors = [g[error_field] for g in group]
            points.append((statistics.median(g["seconds"] for g in group), statistics.median(errors), min(errors),
                           max(errors)))
        result[method] = points
    return result


def crossing(rows, prefix, photon_method):
    """Path tracing's relMSE ~ a / t against photon mapping's ~ b + c / t (b its bias floor):
    returns (a, b, c, t*), t* the time from which path tracing has the lower error."""
    path = [r for r in rows if r["method"] == "path"]
    photon = [r for r in rows if r["method"] == photon_method]
    a = statistics.median(r[prefix + "relMSE"] * r["seconds"] for r in path)
    most = max(r["effort"] for r in photon)  # passes: a single pass has no variance estimate
    b = max(1e-12, statistics.median(r[prefix + "relBias2"] for r in photon if r["effort"] == most))
    c = statistics.median(max(0.0, r[prefix + "relMSE"] - b) * r["seconds"] for r in photon)
    return a, b, c, ((a - c) / b if a > c else None)


def speed_table(rows):
    """Per method: relMSE x time (constant for an unbiased method), the bias floor, and the
    time to relMSE 0.01 (interpolated on the measured curve, log-log)."""
    import math

    lines = ["| method | relMSE x seconds (median) | bias floor relBias2 (most passes) | seconds to relMSE 0.01 |",
             "|---|---|---|---|"]
    for method, points in curves(rows, "relMSE").items():
        group = [r for r in rows if r["method"] == method]
        product = statistics.median(r["relMSE"] * r["seconds"] for r in group)
        most = max(r["effort"] for r in group)
        bias = statistics.median(r["relBias2"] for r in group if r["effort"] == most)
        reach = "-"
        for (t0, e0, _, _), (t1, e1, _, _) in zip(points, points[1:]):
            if e0 >= 0.01 >= e1:
                f = (math.log(e0) - math.log(0.01)) / (math.log(e0) - math.log(e1))
                reach = f"{math.exp(math.log(t0) + f * (math.log(t1) - math.log(t0))):.2f}"
        if reach == "-" and points[0][1] <= 0.01:
            reach = f"< {points[0][0]:.2f}"
        elif reach == "-" and bias < 0.01:
            reach = f"~{product / 0.01:.0f} (extrapolated as 1/t)"
        lines.append(f"| {method} | {product:.3g} | {bias:.2g} | {reach} |")
    return "\n".join(lines)


def plot_speed(csv_path, out_dir, source):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_csv(csv_path)
    replace_between_markers(os.path.join(source, "tests", "docs", "performance-charts.md"), "speed-table",
                            speed_table(rows))
    default_photon = photon_label(PHOTON_DEFAULTS["global"], PHOTON_DEFAULTS["caustic"], PHOTON_DEFAULTS["gather"])
    styles = {"path": dict(color="black", marker="o"), "path-no-nee": dict(color="grey", marker="s", ls="--")}
    palette = ["tab:blue", "tab:cyan", "tab:purple", "tab:orange", "tab:red"]
    photon_methods = sorted({r["method"] for r in rows if r["kind"] == "photon"},
                            key=lambda m: (m != default_photon, m))
    for i, method in enumerate(photon_methods):
        styles[method] = dict(color=palette[i % len(palette)], marker="^", lw=2.5 if method == default_photon else 1.2)

    def panel(ax, prefix, title):
        all_t, all_e = [], []
        for method, points in curves(rows, prefix + "relMSE").items():
            t = [p[0] for p in points]
            m = [p[1] for p in points]
            lo = [p[1] - p[2] for p in points]
            hi = [p[3] - p[1] for p in points]
            ax.errorbar(t, m, yerr=[lo, hi], label=method, capsize=2, ms=4, **styles.get(method, {}))
            all_t += t
            all_e += [p[2] for p in points] + [p[3] for p in points]
        a, b, c, t_cross = crossing(rows, prefix, default_photon)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(min(all_t) / 1.5, max(all_t) * 3)
        smallest = min(p[1] for p in curves(rows, prefix + "relMSE")[default_photon])
        measurable = b >= 0.1 * smallest  # else the bias estimate is lost in the noise
        ax.set_ylim(min(min(all_e), b if measurable else min(all_e)) / 2, max(all_e) * 2)
        color = styles[default_photon]["color"]
        label_box = dict(facecolor="white", alpha=0.85, edgecolor="none", pad=1)  # readable over the curves
        if measurable:
            ax.axhline(b, color=color, ls=":", lw=1)
            ax.annotate(f"bias floor of the photon defaults ({b:.2g})", (ax.get_xlim()[0] * 1.1, b * 1.12),
                        fontsize=7, color=color, bbox=label_box)
        else:
            ax.annotate("photon defaults: bias below their noise", (ax.get_xlim()[0] * 1.1, ax.get_ylim()[0] * 1.3),
                        fontsize=7, color=color)
        if not measurable:  # no crossing to claim
            t_cross = None
        # Beyond path tracing's slowest measured point the crossing is the fitted a / t and
        # b + c / t extended, not a measurement: say so.
        measured_until = max(r["seconds"] for r in rows if r["method"] == "path")
        if t_cross and t_cross < ax.get_xlim()[1]:
            ax.axvline(t_cross, color="black", ls=":", lw=1)
            how = "" if t_cross <= measured_until else "\n(extrapolated from the fits)"
            ax.annotate(f"path tracing has the lower\nerror after {t_cross:.3g} s{how}",
                        (t_cross / 1.08, ax.get_ylim()[0] * 3), fontsize=7, ha="right", bbox=label_box)
        else:
            text = (f"path tracing overtakes the photon defaults\nafter ~{t_cross:.3g} s (extrapolated)" if t_cross
                    else "no crossing measurable: the photon\ndefaults' bias is below their noise")
            ax.annotate(text, (ax.get_xlim()[1] / 1.1, ax.get_ylim()[1] / 1.5), fontsize=7, ha="right", va="top")
        ax.set_xlabel("seconds on 2 cores (CPU time / 2)")
        ax.set_ylabel("relMSE against the converged image")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.25)

    fig, ax = plt.subplots(figsize=(8, 6))
    panel(ax, "", "cornell-spheres, 256 x 256: error against time")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "error-vs-time.png"), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(1, 4, figsize=(20, 5.2))
    reference = os.path.join(source, REFERENCE.replace(".exr", ".png"))
    if os.path.exists(reference):
        axes[0].imshow(plt.imread(reference))
        for name, (x0, y0, x1, y1) in REGIONS.items():
            axes[0].add_patch(matplotlib.patches.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, color="yellow"))
            axes[0].text(x0, y0 - 3 if y0 > 10 else y1 + 10, name, color="yellow", fontsize=9)
    axes[0].set_title("the regions, on the converged image", fontsize=10)
    axes[0].axis("off")
    for ax, (name, title) in zip(axes[1:], [("caustic", "caustic under the glass sphere"),
                                           ("ceiling", "ceiling (indirect light only)"),
                                           ("floor", "directly lit floor")]):
        panel(ax, name + "_", title)
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="center right")
    fig.tight_layout(rect=(0, 0, 0.88, 1))
    fig.savefig(os.path.join(out_dir, "error-vs-time-regions.png"), dpi=100)
    plt.close(fig)


# ---- Photon-mapping parameters -----------------------------------------------------------

def parameter_runs():
    d = PHOTON_DEFAULTS
    runs = []
    for k in ((25, 50) if QUICK else (10, 25, 50, 100, 200)):
        runs.append(("k", k, dict(d, k=k)))
    for radius in ((0.05, 0.1) if QUICK else (0.025, 0.05, 0.1, 0.2, 0.4)):
        runs.append(("max radius", radius, dict(d, radius=radius)))
    for caustic in ((50000, 200000) if QUICK else (25000, 50000, 100000, 200000, 400000, 800000)):
        runs.append(("caustic photons", caustic, dict(d, caustic=caustic)))
    return runs


PARAMETER_FIELDS = ["method", "parameter", "value", "seed", "seconds", "wallSeconds", "relMSE", "relVariance", "relBias2",
                    "caustic_relMSE", "caustic_relBias2"]


def measure_parameters(renderer, path):
    rows = []
    for i, (parameter, value, s) in enumerate(parameter_runs()):
        for seed in SEEDS:
            options = ["--method", "photon", "--passes", 4, "--global-photons", s["global"], "--caustic-photons",
                       s["caustic"], "--k-nearest", s["k"], "--max-radius", s["radius"], "--gather-rays", s["gather"],
                       "--seed", seed]
            exr = renderer.render(f"parameter-{i}-{seed}", options)
            e = renderer.error(exr)
            row = {"method": "photon", "parameter": parameter, "value": value, "seed": seed,
                   "seconds": renderer.seconds[exr], "wallSeconds": e["renderSeconds"]}
            row.update({f: e[f] for f in PARAMETER_FIELDS if f in e})
            rows.append(row)
        log(f"  {parameter} = {value}: relMSE {statistics.median(r['relMSE'] for r in rows[-len(SEEDS):]):.4f}")
    write_csv(path, PARAMETER_FIELDS, rows)


def parameter_table(rows):
    lines = ["| parameter | value | seconds | relMSE | relVariance | relBias2 | caustic relMSE | caustic relBias2 |",
             "|---|---|---|---|---|---|---|---|"]
    for parameter in dict.fromkeys(r["parameter"] for r in rows):
        for value in sorted({r["value"] for r in rows if r["parameter"] == parameter}):
            group = [r for r in rows if r["parameter"] == parameter and r["value"] == value]
            med = lambda f: statistics.median(r[f] for r in group)
            lines.append(f"| {parameter} | {value:g} | {med('seconds'):.2f} | {med('relMSE'):.4f} | "
                         f"{med('relVariance'):.4f} | {med('relBias2'):.4f} | {med('caustic_relMSE'):.3f} | "
                         f"{med('caustic_relBias2'):.3f} |")
    return "\n".join(lines)


def plot_parameters(csv_path, out_dir, source):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_csv(csv_path)
    replace_between_markers(os.path.join(source, "tests", "docs", "performance-charts.md"), "parameter-table",
                            parameter_table(rows))
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    for ax, parameter in zip(axes, ("k", "max radius", "caustic photons")):
        group = [r for r in rows if r["parameter"] == parameter]
        values = sorted({r["value"] for r in group})

        def med(field):
            return [statistics.median(r[field] for r in group if r["value"] == v) for v in values]

        ax.plot(values, med("relMSE"), "o-", color="black", label="relMSE (total)")
        ax.plot(values, [max(1e-5, b) for b in med("relBias2")], "s--", color="tab:red", label="bias^2 part")
        ax.plot(values, med("relVariance"), "^:", color="tab:blue", label="variance part")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(parameter + (" (m)" if parameter == "max radius" else ""))
        ax.set_ylabel("relMSE, 4 passes (median of 3 seeds)")
        ax.grid(True, which="both", alpha=0.25)
        twin = ax.twinx()
        twin.plot(values, med("seconds"), "x-", color="tab:green", alpha=0.7, label="seconds (right axis)")
        twin.set_ylabel("seconds on 2 cores (CPU time / 2)", color="tab:green")
        twin.set_ylim(0, max(med("seconds")) * 1.3)  # from 0: the time's noise is not a trend
        default = {"k": PHOTON_DEFAULTS["k"], "max radius": PHOTON_DEFAULTS["radius"],
                   "caustic photons": PHOTON_DEFAULTS["caustic"]}[parameter]
        ax.axvline(default, color="grey", lw=0.8, ls=":")
        ax.set_title(f"photon mapping: {parameter} (default {default:g})", fontsize=10)
        if parameter == "k":
            lines = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
            ax.legend(lines, [line.get_label() for line in lines], fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "photon-parameters.png"), dpi=100)
    plt.close(fig)


# ---- Stability ---------------------------------------------------------------------------

def measure_stability(renderer, out_dir):
    renderer.run([renderer.program("stability-report"), out_dir, "--seeds", "2" if QUICK else "8", "--threads",
                  str(THREADS)])


def stability_summary(out_dir):
    runs = read_csv(os.path.join(out_dir, "stability-runs.csv"))
    table = {}
    for r in runs:
        table.setdefault((r["scene"], r["method"]), []).append(r)
    return table


def plot_stability(out_dir, notes_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = stability_summary(out_dir)
    scenes = list(dict.fromkeys(s for s, _ in table))
    methods = list(dict.fromkeys(m for _, m in table))
    fig, ax = plt.subplots(figsize=(14, 5))
    width = 0.8 / len(methods)
    colors = plt.cm.tab10.colors
    for j, method in enumerate(methods):
        xs, meds, lo, hi = [], [], [], []
        for i, scene in enumerate(scenes):
            errors = [max(1e-8, r["relMSE"]) for r in table.get((scene, method), [])]
            if not errors:
                continue
            m = statistics.median(errors)
            xs.append(i + (j - len(methods) / 2 + 0.5) * width)
            meds.append(m)
            lo.append(m - min(errors))
            hi.append(max(errors) - m)
        ax.bar(xs, meds, width, yerr=[lo, hi], capsize=2, label=method, color=colors[j % 10], log=True)
        for x, method_scene in zip(xs, [s for s in scenes if table.get((s, method))]):
            group = table[(method_scene, method)]
            if statistics.median(r["relMSE"] for r in group) <= 1e-8:
                exact = all(r["relMSE"] == 0 for r in group)
                ax.annotate("0" if exact else "<", (x, 2e-8), ha="center", fontsize=6)
    ax.set_xticks(range(len(scenes)))
    ax.set_xticklabels(scenes, rotation=20, fontsize=8)
    ax.set_ylabel("relMSE against the scene's reference\n(median of 8 seeds, min-max bars)")
    ax.set_ylim(1e-8, 1e4)
    ax.legend(fontsize=7, ncol=3)
    bad = int(sum(r["badSamples"] + r["nonFinitePixels"] + r["negativePixels"] for g in table.values() for r in g))
    ax.set_title(f"stability suite, 32 x 32 pixels: relMSE per scene and method ('0': exactly 0 in every run, '<': "
                 f"median below 1e-8); NaN, Inf or negative samples in all runs: {bad}", fontsize=10)
    ax.grid(True, axis="y", which="both", alpha=0.25)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "stability.png"), dpi=100)
    plt.close(fig)

    # The table, between markers in the instructor notes.
    lines = ["| scene | method | relMSE median | spread (min - max) | largest pixel | bad samples | truncated paths |",
             "|---|---|---|---|---|---|---|"]
    for (scene, method), group in table.items():
        errors = [r["relMSE"] for r in group]
        lines.append(f"| {scene} | {method} | {statistics.median(errors):.3g} | {min(errors):.3g} - {max(errors):.3g} | "
                     f"{max(r['maxPixel'] for r in group):.3g} | {int(sum(r['badSamples'] for r in group))} | "
                     f"{int(sum(r['truncatedPaths'] for r in group))} |")
    replace_between_markers(notes_path, "stability-table", "\n".join(lines))


def replace_between_markers(path, name, text):
    if not os.path.exists(path):
        log(f"  {path} missing: table not written")
        return
    with open(path, encoding="utf-8") as handle:
        content = handle.read()
    begin, end = f"<!-- {name}: begin (make_figures.py writes this) -->", f"<!-- {name}: end -->"
    if begin not in content or end not in content:
        log(f"  {path} has no {name} markers: table not written")
        return
    head, rest = content.split(begin, 1)
    _, tail = rest.split(end, 1)
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(head + begin + "\n" + text + "\n" + end + tail)


# ---- BVH ---------------------------------------------------------------------------------

def measure_bvh(renderer, path):
    log(renderer.run([renderer.program("bvh-benchmark"), "--csv", path] + (["--quick"] if QUICK else [])).rstrip())


def bvh_table(rows):
    lines = ["| spheres | flat ns/ray (spheres) | BVH ns/ray (spheres) | flat / BVH | flat ns/ray (room) | BVH ns/ray (room) | flat / BVH |",
             "|---|---|---|---|---|---|---|"]
    for n in sorted({r["spheres"] for r in rows}):
        a = next(r for r in rows if r["series"] == "spheres" and r["spheres"] == n)
        b = next(r for r in rows if r["series"] == "room" and r["spheres"] == n)
        lines.append(f"| {n:g} | {a['flat_ns_per_ray']:.0f} | {a['bvh_ns_per_ray']:.0f} | {a['flat_over_bvh']:.2f} | "
                     f"{b['flat_ns_per_ray']:.0f} | {b['bvh_ns_per_ray']:.0f} | {b['flat_over_bvh']:.2f} |")
    return "\n".join(lines)


def plot_bvh(csv_path, out_dir, source):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_csv(csv_path)
    replace_between_markers(os.path.join(source, "tests", "docs", "performance-charts.md"), "bvh-table",
                            bvh_table(rows))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for series, color in (("spheres", "tab:blue"), ("room", "tab:red")):
        group = [r for r in rows if r["series"] == series]
        n = [r["spheres"] for r in group]
        axes[0].plot(n, [r["flat_ns_per_ray"] for r in group], "o-", color=color, label=f"flat loop ({series})")
        axes[0].plot(n, [r["bvh_ns_per_ray"] for r in group], "s--", color=color, label=f"BVH ({series})")
        axes[1].plot(n, [r["flat_over_bvh"] for r in group], "o-", color=color, label=series)
        crossing = next((r["spheres"] for i, r in enumerate(group)
                         if all(g["flat_over_bvh"] > 1 for g in group[i:])), None)
        if crossing:
            axes[1].axvline(crossing, color=color, ls=":", lw=1)
            axes[1].annotate(f"BVH faster from\n{crossing:g} spheres ({series})", (crossing * 1.1, 0.35 if series == "room" else 0.6),
                             fontsize=8, color=color)
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_xlabel("spheres")
    axes[0].set_ylabel("ns per closest-hit ray (1 thread)")
    axes[0].legend(fontsize=7)
    axes[0].grid(True, which="both", alpha=0.25)
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].axhline(1, color="black", lw=0.8)
    axes[1].axvspan(1, 10, color="tab:green", alpha=0.12)
    axes[1].annotate("the course scenes", (1.2, 3), fontsize=8, color="tab:green")
    axes[1].set_xlabel("spheres")
    axes[1].set_ylabel("flat loop time / BVH time (> 1: the BVH wins)")
    axes[1].legend(fontsize=7)
    axes[1].grid(True, which="both", alpha=0.25)
    machine = rows[0].get("machine") or "machine not recorded"
    fig.suptitle(f"the flat primitive loop against a BVH: closest-hit queries, 1 thread, the thread's CPU time, "
                 f"median of 5 rounds; {machine}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "bvh-vs-flat.png"), dpi=100)
    plt.close(fig)


# ---- Handout figures ---------------------------------------------------------------------

def panels(out_path, images, titles, crop=None, suptitle=None, diff=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    count = len(images) + (1 if diff is not None else 0)
    fig, axes = plt.subplots(1, count, figsize=(4.2 * count, 4.4))
    for ax, image, title in zip(axes, images, titles):
        picture = plt.imread(image)
        if crop:
            x0, y0, x1, y1 = crop
            picture = picture[y0:y1, x0:x1]
        ax.imshow(picture, interpolation="nearest")
        ax.set_title(title, fontsize=9)
        ax.axis("off")
    if diff is not None:
        data, title = diff
        shown = axes[-1].imshow(data, cmap="RdBu_r", vmin=-0.3, vmax=0.3)
        axes[-1].set_title(title, fontsize=9)
        axes[-1].axis("off")
        fig.colorbar(shown, ax=axes[-1], fraction=0.04)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.93) if suptitle else (0, 0, 1, 1))
    fig.savefig(out_path, dpi=100)
    plt.close(fig)


def read_rgb(renderer, exr):
    """The EXR's mean radiance as a numpy array (height, width, 3), top row first."""
    import numpy as np

    pfm = exr.replace(".exr", ".pfm")
    renderer.run([renderer.program("image-error"), exr, exr, "--write-pfm", pfm])
    with open(pfm, "rb") as handle:
        _, size, _, data = handle.read().split(b"\n", 3)
    width, height = map(int, size.split())
    return np.frombuffer(data, "<f4").reshape(height, width, 3)[::-1]


def effort(spp):
    return max(4, spp // 16) if QUICK else spp


def handout_figures(renderer, out_dir):
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # Refraction without and with the Fresnel term: the glass sphere of cornell-spheres.
    if os.path.exists(renderer.program("trace-figure-no-fresnel")):
        without = renderer.render("fresnel-without", ["--spp", effort(512), "--seed", 7], program="trace-figure-no-fresnel")
        with_ = renderer.render("fresnel-with", ["--spp", effort(512), "--seed", 7])
        panels(os.path.join(out_dir, "refraction-fresnel.png"),
               [without.replace(".exr", ".png"), with_.replace(".exr", ".png")],
               ["refraction only (no Fresnel term)", "Schlick's Fresnel: reflection grows to 1 at the rim"],
               crop=(128, 136, 240, 248))
        log("  refraction-fresnel.png")
    else:
        log("  refraction-fresnel.png skipped: no trace-figure-no-fresnel (see figures.cmake)")

    # Each method in about the same time as the default photon render.
    photon = renderer.render("equal-photon", ["--method", "photon", "--seed", 7])
    seconds = renderer.seconds[photon]
    probe = renderer.render("equal-probe", ["--spp", 64, "--seed", 8])
    per_spp = renderer.seconds[probe] / 64
    probe = renderer.render("equal-probe-nonee", ["--method", "path-no-nee", "--spp", 64, "--seed", 8])
    per_spp_nonee = renderer.seconds[probe] / 64
    path = renderer.render("equal-path", ["--spp", max(1, int(seconds / per_spp)), "--seed", 7])
    nonee = renderer.render("equal-nonee", ["--method", "path-no-nee", "--spp", max(1, int(seconds / per_spp_nonee)),
                                            "--seed", 7])
    titles = []
    for exr, name in ((nonee, "path tracing without light sampling"), (path, "path tracing (A1)"),
                      (photon, "photon mapping (A2), defaults")):
        e = renderer.error(exr)
        titles.append(f"{name}\n{e['spp']:.0f} spp, {renderer.seconds[exr]:.1f} s, relMSE {e['relMSE']:.4f}")
    panels(os.path.join(out_dir, "methods-equal-time.png"), [x.replace(".exr", ".png") for x in (nonee, path, photon)],
           titles, suptitle="cornell-spheres by each method in about the same time (seconds on 2 cores)")
    log("  methods-equal-time.png")

    # A soft shadow: correct light sampling, the two-point bug, and their relative difference.
    if os.path.exists(renderer.program("trace-figure-two-point-bug")):
        scene = "tests/scenes/figures/soft-shadow.ray"
        good = renderer.render("shadow-correct", ["--spp", effort(1024), "--width", 240, "--seed", 7], scene=scene)
        bad = renderer.render("shadow-bug", ["--spp", effort(1024), "--width", 240, "--seed", 8], scene=scene,
                              program="trace-figure-two-point-bug")
        # Relative difference of the linear luminance, smoothed 7 x 7 against the noise: red
        # where the bug is brighter than the correct image, blue where darker.
        good_rgb, bad_rgb = read_rgb(renderer, good).mean(axis=2), read_rgb(renderer, bad).mean(axis=2)
        kernel = np.ones(7) / 7
        smooth = lambda a: np.apply_along_axis(lambda r: np.convolve(r, kernel, "same"), 0,
                                               np.apply_along_axis(lambda r: np.convolve(r, kernel, "same"), 1, a))
        relative = smooth(bad_rgb - good_rgb) / (smooth(good_rgb) + 0.02)
        e = renderer.error(bad, good, regions={})
        panels(os.path.join(out_dir, "soft-shadow-two-points.png"),
               [good.replace(".exr", ".png"), bad.replace(".exr", ".png")],
               ["one light point per shading point (correct)",
                f"direction and attenuation from two points (bias^2 {e['relBias2']:.2g})"],
               diff=(relative, "(bug - correct) / correct, smoothed 7 x 7"))
        log("  soft-shadow-two-points.png")
    else:
        log("  soft-shadow-two-points.png skipped: no trace-figure-two-point-bug (see figures.cmake)")

    # The photon maps as points, if the trace program has the debug views.
    help_text = subprocess.run([renderer.program("trace-reference"), "--help"], capture_output=True, text=True).stdout
    if "global-photons" in help_text and "caustic-photons" in help_text:
        views = [renderer.render(f"view-{v}", ["--method", "photon", "--passes", 1, "--spp", 4, "--view", v, "--seed", 7])
                 for v in ("global-photons", "caustic-photons")]
        panels(os.path.join(out_dir, "photon-maps.png"), [v.replace(".exr", ".png") for v in views],
               ["global photon map (--view global-photons)", "caustic photon map (--view caustic-photons)"])
        log("  photon-maps.png")
    else:
        log("  photon-maps.png skipped: trace-reference has no --view global-photons / caustic-photons")


# ---- Main --------------------------------------------------------------------------------

def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="the build's bin/ folder")
    parser.add_argument("--source", default=".", help="repository root")
    parser.add_argument("--work", required=True, help="scratch folder for the renders (in the build tree)")
    parser.add_argument("--only", default="speed,parameters,stability,bvh,handout")
    parser.add_argument("--plot-only", action="store_true", help="redraw the charts from the CSVs, render nothing")
    parser.add_argument("--quick", action="store_true", help="a smoke test: one seed, few points (not for the handouts)")
    parser.add_argument("--figures", help="output folder instead of handouts/figures/")
    parser.add_argument("--docs", help="output folder instead of tests/docs/figures/")
    args = parser.parse_args()
    parts = set(args.only.split(","))
    renderer = Renderer(args)
    figures = args.figures or os.path.join(args.source, "handouts", "figures")
    docs = args.docs or os.path.join(args.source, "tests", "docs", "figures")
    if args.quick:
        global SEEDS, QUICK
        SEEDS, QUICK = SEEDS[:1], True
    os.makedirs(figures, exist_ok=True)
    os.makedirs(docs, exist_ok=True)
    start = time.time()
    if "speed" in parts:
        if not args.plot_only:
            log("error against time (cornell-spheres)")
            measure_speed(renderer, os.path.join(figures, "error-vs-time.csv"))
        plot_speed(os.path.join(figures, "error-vs-time.csv"), figures, args.source)
    if "parameters" in parts:
        if not args.plot_only:
            log("photon-mapping parameters")
            measure_parameters(renderer, os.path.join(figures, "photon-parameters.csv"))
        plot_parameters(os.path.join(figures, "photon-parameters.csv"), figures, args.source)
    if "stability" in parts:
        if not args.plot_only:
            log("stability suite report")
            measure_stability(renderer, docs)
        plot_stability(docs, os.path.join(args.source, "tests", "docs", "stability.md"))
    if "bvh" in parts:
        if not args.plot_only:
            log("flat loop against BVH")
            measure_bvh(renderer, os.path.join(figures, "bvh-vs-flat.csv"))
        plot_bvh(os.path.join(figures, "bvh-vs-flat.csv"), figures, args.source)
    if "handout" in parts and not args.plot_only:
        log("handout figures")
        handout_figures(renderer, figures)
    log(f"done in {time.time() - start:.0f} s")


if __name__ == "__main__":
    main()
