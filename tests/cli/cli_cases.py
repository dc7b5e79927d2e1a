#!/usr/bin/env python3
"""The trace programs as a hostile or clumsy user meets them: outputs, signals, numbers at
the edges, warnings and the command line (issue "A render's output is never lost or
corrupt, and no render is silently wrong").

    cli_cases.py --list
    cli_cases.py --case NAME --trace build/bin/trace-reference --source REPO --work DIR [--reader TRACE]

--list prints one case a line, "name|what it checks"; tests/cli/CMakeLists.txt makes each a
ctest entry. A case renders tiny images (16 pixels wide, 2 samples), so the whole list takes
seconds. Exit status 0 when the case holds; otherwise the problems are printed.
"""
from __future__ import annotations

import argparse
import hashlib
import os
import pathlib
import re
import resource
import shutil
import signal
import subprocess
import sys
import time

CASES: dict[str, tuple[str, callable]] = {}


def case(description):
    def register(function):
        CASES[function.__name__.replace("_", "-")] = (description, function)
        return function
    return register


class Failure(Exception):
    pass


class Context:
    def __init__(self, trace: pathlib.Path, source: pathlib.Path, work: pathlib.Path, reader: pathlib.Path):
        self.trace = str(trace)
        self.reader = str(reader)  # the program whose --info reads the images
        self.canonical = source / "assignments" / "monte-carlo" / "scenes" / "cornell-spheres.ray"
        self.work = work
        self.problems: list[str] = []

    def check(self, condition, message):
        if not condition:
            self.problems.append(message)
        return condition

    def run(self, *arguments, small=True, timeout=120, **options):
        command = [self.trace, *map(str, arguments)]
        if small:
            command += ["--width", "16", "--spp", "2", "--threads", "2", "--quiet"]
        result = subprocess.run(command, capture_output=True, timeout=timeout, cwd=self.work, **options)
        result.out = result.stdout.decode(errors="replace")
        result.err = result.stderr.decode(errors="replace")
        result.command = " ".join(command)
        return result

    def expect_exit(self, result, status):
        if result.returncode != status:
            raise Failure(f"{result.command}\n  exit status {result.returncode}, expected {status}\n"
                          f"  stderr: {result.err.strip()}\n  stdout: {result.out.strip()}")

    def expect_in(self, text, phrase, where="stderr"):
        self.check(phrase in text, f"{where} lacks {phrase!r}; it was:\n{text.strip()}")

    def info(self, path):
        """trace --info: {'size': (w, h), 'channels': {name: (min, mean, max, text)}, 'header': {name: value}}."""
        result = subprocess.run([self.reader, "--info", str(path)], capture_output=True, text=True, timeout=60)
        if result.returncode != 0:
            raise Failure(f"trace --info {path}: exit {result.returncode}: {result.stderr.strip()}")
        parsed = {"channels": {}, "header": {}, "text": result.stdout}
        for line in result.stdout.splitlines():
            kind, _, rest = line.partition(" ")
            rest = rest.strip()
            if kind == "size":
                width, height = rest.split(" x ")
                parsed["size"] = (int(width), int(height))
            elif kind == "channel":
                name = rest.split()[0]
                numbers = dict(re.findall(r"(min|mean|max) (\S+)", rest))
                parsed["channels"][name] = (numbers, rest)
            elif kind == "header":
                name, _type, value = (rest.split(None, 2) + [""])[:3]
                parsed["header"][name] = value
        return parsed

    def scene(self, name, body, camera=True):
        text = "SBT-raytracer 1.0\n"
        if camera:
            text += "camera { position = (0, 1, 3.6); viewdir = (0, 0, -1); updir = (0, 1, 0); fov = 40; }\n"
        path = self.work / name
        path.write_text(text + body)
        return path


FLOOR = "rotate(1, 0, 0, -1.5707963267948966, scale(4, square { material = { diffuse = (0.75, 0.75, 0.75); }; }))\n"
LIGHT = "translate(0, 1.9, 0, rotate(1, 0, 0, 1.5707963267948966, scale(0.5, square { material = { emissive = (15, 15, 15); }; })))\n"


def digest(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def stray_files(directory, expected):
    return sorted(set(os.listdir(directory)) - set(expected))


# ---- Outputs --------------------------------------------------------------------------

@case("-o out.png is refused (it once got the EXR, then the PNG over it)")
def png_output(c):
    result = c.run(c.canonical, "-o", "out.png")
    c.expect_exit(result, 2)
    c.expect_in(result.err, "must end in .exr")
    c.expect_in(result.err, "did you mean -o out.exr?")
    c.check(not (c.work / "out.png").exists(), "out.png was written")


@case("-o naming the input scene is refused and the scene is untouched")
def scene_as_output(c):
    scene = c.work / "scene.ray"
    shutil.copy(c.canonical, scene)
    before = digest(scene)
    result = c.run(scene, "-o", "scene.ray")
    c.expect_exit(result, 2)
    c.expect_in(result.err, "is the scene file itself")
    c.check(digest(scene) == before, "the scene file changed")
    shutil.copy(c.canonical, c.work / "picture.png")  # a scene whose name ends in .png
    result = c.run("picture.png", "-o", "picture.exr")
    c.expect_exit(result, 2)
    c.expect_in(result.err, "would overwrite the scene file")


@case("-o with an empty name, a directory or /dev/null gets a clear message and writes nothing")
def odd_outputs(c):
    for target, phrase in (("", "-o needs a file name ending in .exr"), (".", "is a directory"),
                           ("/dev/null", "is not a regular file")):
        result = c.run(c.canonical, "-o", target)
        c.expect_exit(result, 2)
        c.expect_in(result.err, phrase)
    c.check(not os.path.exists("/dev/null.png"), "/dev/null.png was created")
    c.check(stray_files(c.work, []) == [], f"files were written: {stray_files(c.work, [])}")


@case("two renders to the same -o at once leave a whole EXR, never a corrupt one")
def concurrent_writes(c):
    # Different seeds, as the grader's renders have: two writers of the same bytes would hide
    # the interleaving. Before atomic writes, 6 of 6 such pairs left a corrupt file here.
    for trial in range(4):
        command = [c.trace, c.canonical, "-o", "same.exr", "--width", "256", "--spp", "2", "--threads", "1", "-q"]
        first = subprocess.Popen(command + ["--seed", "1"], cwd=c.work, stderr=subprocess.PIPE)
        second = subprocess.Popen(command + ["--seed", "2"], cwd=c.work, stderr=subprocess.PIPE)
        for process in (first, second):
            _, err = process.communicate(timeout=120)
            c.check(process.returncode == 0, f"trial {trial}: exit {process.returncode}: {err.decode().strip()}")
        parsed = c.info(c.work / "same.exr")
        c.check(parsed["size"] == (256, 256), f"trial {trial}: size {parsed.get('size')}")
        c.check(stray_files(c.work, ["same.exr", "same.png"]) == [],
                f"trial {trial}: temporary files left: {stray_files(c.work, ['same.exr', 'same.png'])}")


@case("an unwritable -o is rescued into the temporary directory, said only once it is saved (exit 3)")
def rescue_after_success(c):
    (c.work / "a-file").write_text("not a directory")
    tmp = c.work / "tmp"
    tmp.mkdir()
    result = c.run(c.canonical, "-o", "a-file/out.exr", env={**os.environ, "TMPDIR": str(tmp)})
    c.expect_exit(result, 3)
    rescued = list(tmp.glob("caustic-rescued-*.exr"))
    if c.check(len(rescued) == 1, f"no rescue file in {tmp}: {os.listdir(tmp)}"):
        c.expect_in(result.err, f"the render is saved instead as {rescued[0]}")
        c.check(c.info(rescued[0])["size"] == (16, 16), "the rescue file is not the image")


@case("when the rescue fails too, one message gives both causes, nothing claims success, exit 5")
def rescue_fails_too(c):
    (c.work / "a-file").write_text("not a directory")
    result = c.run(c.canonical, "-o", "a-file/out.exr", env={**os.environ, "TMPDIR": str(c.work / "missing")})
    c.expect_exit(result, 5)
    c.check("saved instead" not in result.err, f"a rescue was announced that did not happen:\n{result.err}")
    c.expect_in(result.err, "the render could not be saved, so it is lost")
    c.expect_in(result.err, "a-file/out.exr")
    c.expect_in(result.err, "failed too")


def limit_file_size(limit):
    def apply():
        # SIGXFSZ ignored: a write past the limit fails with EFBIG, as on a full disk.
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


@case("a write that fails midway (full disk) leaves the previous EXR and no partial file")
def full_disk_keeps_previous(c):
    c.expect_exit(c.run(c.canonical, "-o", "out.exr"), 0)
    before = digest(c.work / "out.exr")
    tmp = c.work / "tmp"
    tmp.mkdir()
    result = c.run(c.canonical, "-o", "out.exr", "--width", "128", "--spp", "2", "-q", small=False,
                   preexec_fn=limit_file_size(20000), env={**os.environ, "TMPDIR": str(tmp)})
    c.expect_exit(result, 5)
    c.check(digest(c.work / "out.exr") == before, "the previous out.exr was changed")
    c.check(stray_files(c.work, ["out.exr", "out.png", "tmp"]) == [],
            f"partial files left: {stray_files(c.work, ['out.exr', 'out.png', 'tmp'])}")
    c.check(os.listdir(tmp) == [], f"partial rescue files left: {os.listdir(tmp)}")


@case("a preview that cannot be written is a warning, the EXR is the result (exit 0)")
def png_only_fails(c):
    (c.work / "out.png").mkdir()
    result = c.run(c.canonical, "-o", "out.exr")
    c.expect_exit(result, 0)
    c.expect_in(result.err, "only the preview is missing: the result, out.exr, was written")
    c.check(c.info(c.work / "out.exr")["size"] == (16, 16), "out.exr is not the image")


def cpu_seconds(pid):
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def start_long_render(c, output, spp=400):
    # About 6 M samples: many seconds on two cores, 16 x 16-pixel tiles of 0.1 M samples each.
    command = [c.trace, c.canonical, "-o", output, "--width", "128", "--spp", str(spp), "--threads", "2", "-q"]
    process = subprocess.Popen(command, cwd=c.work, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while cpu_seconds(process.pid) < 0.6 and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.02)  # until a few tiles are surely done, however loaded the machine
    return process


@case("SIGINT finishes the tiles in flight and writes what was done, marked interrupted, exit 4")
def sigint_writes_partial(c):
    for name, number in (("SIGINT", signal.SIGINT), ("SIGTERM", signal.SIGTERM)):
        process = start_long_render(c, f"{name}.exr")
        process.send_signal(number)
        _, err = process.communicate(timeout=120)
        err = err.decode()
        if not c.check(process.returncode == 4, f"{name}: exit {process.returncode}, expected 4: {err.strip()}"):
            continue
        c.expect_in(err, f"interrupted ({name})")
        parsed = c.info(c.work / f"{name}.exr")
        header, channels = parsed["header"], parsed["channels"]
        c.check(header.get("interrupted") == "1", f"{name}: interrupted = {header.get('interrupted')}")
        c.check(header.get("varianceKnown") == "0", f"{name}: varianceKnown = {header.get('varianceKnown')}")
        if c.check("estimates" in channels, f"{name}: no channel 'estimates'"):
            numbers = channels["estimates"][0]
            c.check(float(numbers["min"]) == 0 and float(numbers["max"]) == 400,
                    f"{name}: estimates range {numbers}, expected 0 (tiles not rendered) to 400")
        c.check(0 < float(header["cameraSamples"]) < 128 * 128 * 400, f"{name}: cameraSamples {header['cameraSamples']}")


@case("a second SIGINT stops at once: killed by the signal, the previous EXR kept, no temporary file")
def second_signal_stops(c):
    c.expect_exit(c.run(c.canonical, "-o", "out.exr"), 0)
    before = digest(c.work / "out.exr")
    # Tiles of 1 M samples (a second or more each), so the tiles in flight cannot finish
    # between the two signals; the second is sent once the first has been handled (two
    # signals sent at once may arrive as one).
    process = start_long_render(c, "out.exr", spp=4000)
    process.send_signal(signal.SIGINT)
    said = b""
    while b"interrupted (SIGINT)" not in said and process.poll() is None:
        said += os.read(process.stderr.fileno(), 4096)
    process.send_signal(signal.SIGINT)
    said += process.communicate(timeout=120)[1]
    c.check(b"interrupted (SIGINT)" in said and b"stopped at once" in said, f"stderr: {said.decode().strip()}")
    c.check(process.returncode == -signal.SIGINT, f"exit {process.returncode}, expected death by SIGINT")
    c.check(digest(c.work / "out.exr") == before, "the previous out.exr was changed")
    c.check(stray_files(c.work, ["out.exr", "out.png"]) == [],
            f"files left: {stray_files(c.work, ['out.exr', 'out.png'])}")


# ---- Numbers at the edges ---------------------------------------------------------------

@case("samples beyond a 32-bit float are bad samples, counted and located, not +inf pixels")
def float_overflow_counted(c):
    # Intensity 1e38 (a float holds it) 5 cm above a diffuse floor: 0.75/pi * 1e38 / 0.05^2
    # is about 1e40 there, beyond any float.
    scene = c.scene("hot.ray", FLOOR + "point_light { position = (0, 0.05, 0); color = (1e38, 1e38, 1e38); }\n")
    result = c.run(scene, "-o", "hot.exr")
    c.expect_exit(result, 0)
    parsed = c.info(c.work / "hot.exr")
    c.check(float(parsed["header"]["badSamples"]) > 0, f"badSamples = {parsed['header']['badSamples']}")
    for channel in ("R", "G", "B"):
        c.check("NaN or infinite" not in parsed["channels"][channel][1], f"{channel} holds infinite values:\n"
                f"{parsed['text']}")
    # Samples near 1e38 have a variance no float holds: said, and the variance marked unknown.
    c.expect_in(result.err, "have a variance beyond a 32-bit float")
    c.check(parsed["header"].get("varianceKnown") == "0", "varianceKnown is not 0")
    c.expect_in(result.err, "beyond a 32-bit float")
    c.check(re.search(r"the first: pixel \(\d+, \d+\), sample \d+: radiance \S+, beyond a 32-bit float", result.err),
            f"the first bad sample is not named:\n{result.err}")


@case("a light colour or emission that overflows the image's floats is refused with file:line:col")
def overflowing_lights_refused(c):
    for name, body, position in (
            ("emissive.ray", "square { material = { emissive = (1e39, 1e39, 1e39); }; }\n", ":3:34:"),
            ("colour.ray", FLOOR + "point_light { position = (0, 1, 0); color = (1e308, 1, 1); }\n", ":4:45:")):
        result = c.run(c.scene(name, body), "-o", "x.exr")
        c.expect_exit(result, 1)
        c.expect_in(result.err, name + position)
        c.expect_in(result.err, "beyond what the image's 32-bit floats can hold")


@case("viewdir and updir of length 1e200 or 1e-200 render as the unit vectors do")
def extreme_camera_vectors(c):
    images = {}
    for scale in ("1", "1e200", "1e-200"):
        scene = c.work / f"camera-{scale}.ray"
        scene.write_text(c.canonical.read_text().replace("viewdir = (0, 0, -1);", f"viewdir = (0, 0, -{scale});")
                         .replace("updir = (0, 1, 0);", f"updir = (0, {scale}, 0);"))
        c.expect_exit(c.run(scene, "-o", f"camera-{scale}.exr"), 0)
        images[scale] = c.info(c.work / f"camera-{scale}.exr")["channels"]["R"][0]
    for scale in ("1e200", "1e-200"):
        c.check(images[scale] == images["1"], f"viewdir x {scale}: R {images[scale]}, unit vectors: {images['1']}")


@case("an area light too small for double precision is refused with file:line:col, not black")
def tiny_light_refused(c):
    scene = c.scene("tiny.ray", FLOOR + "translate(0, 1, 0, scale(1e-100, square { material = { emissive = (1e30, 1e30, 1e30); }; }))\n")
    result = c.run(scene, "-o", "x.exr")
    c.expect_exit(result, 1)
    c.expect_in(result.err, "tiny.ray:4:34: this emissive square is too small for double precision")


# ---- Silent, wrong or surprising renders ------------------------------------------------

@case("a scene without a camera block, lights or shapes is warned about, naming what is missing")
def missing_parts_warned(c):
    result = c.run(c.scene("no-camera.ray", FLOOR + LIGHT, camera=False), "-o", "a.exr")
    c.expect_exit(result, 0)
    c.expect_in(result.err, "no-camera.ray: no camera block, so the default camera renders it")
    result = c.run(c.scene("no-lights.ray", FLOOR), "-o", "b.exr")
    c.expect_in(result.err, "no-lights.ray: no lights")
    result = c.run(c.scene("empty.ray", ""), "-o", "c.exr")
    c.expect_in(result.err, "empty.ray: no shapes")
    parsed = c.info(c.work / "c.exr")
    c.expect_in(parsed["header"].get("warnings", ""), "no shapes", "the header's warnings")


@case("a point light inside the glass sphere is warned about once with --method path, not with photon")
def enclosed_point_light(c):
    text = c.canonical.read_text() + "point_light { position = (0.45, 0.35, 0.35); }\n"
    scene = c.work / "glass-light.ray"
    scene.write_text(text)
    line = text.count("\n")
    result = c.run(scene, "-o", "path.exr")
    c.expect_exit(result, 0)
    c.check(result.err.count("cannot reach this point light") == 1, f"expected one warning:\n{result.err}")
    c.expect_in(result.err, f"glass-light.ray:{line}:1: path tracing cannot reach this point light")
    result = c.run(scene, "-o", "photon.exr", "--method", "photon", "--passes", "2", "--global-photons", "2000",
                   "--caustic-photons", "2000")
    c.expect_exit(result, 0)
    c.check("cannot reach" not in result.err, f"photon mapping was warned:\n{result.err}")


@case("paths cut at the depth cap are warned about when they are a large share (camera in the mirror)")
def truncated_paths_warned(c):
    # The camera at the mirror sphere's centre: every path bounces until the cap.
    scene = c.work / "in-mirror.ray"
    scene.write_text(c.canonical.read_text().replace("position = (0, 1, 3.6);", "position = (-0.45, 0.35, -0.35);"))
    result = c.run(scene, "-o", "mirror.exr", "--width", "4", small=False)
    c.expect_exit(result, 0)
    c.check(re.search(r"paths \(100% of the \d+ camera samples\) were cut at the depth cap", result.err),
            f"no truncation warning:\n{result.err}")
    result = c.run(c.canonical, "-o", "normal.exr")
    c.check("depth cap" not in result.err, f"the canonical scene was warned about:\n{result.err}")


@case("--spp 1 and --passes 1 warn that the variance is unknown and say varianceKnown = 0")
def variance_unknown(c):
    for name, options in (("spp1", ["--spp", "1"]), ("passes1", ["--method", "photon", "--passes", "1",
                                                                  "--global-photons", "2000", "--caustic-photons",
                                                                  "2000"])):
        result = c.run(c.canonical, "-o", f"{name}.exr", "--width", "16", "--threads", "2", "-q", *options,
                       small=False)
        c.expect_exit(result, 0)
        c.expect_in(result.err, "its variance is unknown, not zero")
        c.check(c.info(c.work / f"{name}.exr")["header"].get("varianceKnown") == "0", f"{name}: varianceKnown not 0")
    result = c.run(c.canonical, "-o", "spp2.exr")
    c.check("variance is unknown" not in result.err, "--spp 2 was warned about")
    c.check(c.info(c.work / "spp2.exr")["header"].get("varianceKnown") == "1", "--spp 2: varianceKnown not 1")


@case("a size too large for memory is refused with the figure, before allocating anything")
def memory_refused(c):
    result = c.run(c.canonical, "-o", "x.exr", "--width", "65536", "--height", "65536", small=False)
    c.expect_exit(result, 1)
    c.check(re.search(r"an image of 65536 x 65536 pixels needs about [\d.]+ GB of memory, and about [\d.]+ [GMT]B is "
                      r"available", result.err), f"no figure:\n{result.err}")
    result = c.run(c.canonical, "-o", "x.exr", "--method", "photon", "--global-photons", "1000000000000000",
                   small=False)
    c.expect_exit(result, 1)
    c.expect_in(result.err, "--global-photons 1000000000000000")
    c.expect_in(result.err, "TB of memory")


def limit_address_space(megabytes):
    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (megabytes << 20, megabytes << 20))
    return apply


@case("a scene file too large for the memory left is refused with the figures, not a bare bad_alloc")
def large_scene_refused(c):
    scene = c.work / "big.ray"
    scene.write_text("SBT-raytracer 1.0\n" + "sphere { material = { diffuse = (0.5, 0.5, 0.5); }; }\n" * 100000)
    result = c.run(scene, "-o", "x.exr", preexec_fn=limit_address_space(48))  # 5.4 MB of text
    c.expect_exit(result, 1)
    c.check(re.search(r"reading \S*big\.ray \(5\.4 MB\) needs about [\d.]+ MB of memory, and about [\d.]+ MB is "
                      r"available", result.err), f"no figure:\n{result.err}")
    # Terse text needs more memory per byte than the estimate: then the message says so.
    terse = c.work / "terse.ray"
    terse.write_text("SBT-raytracer 1.0\n" + "sphere{}\n" * 400000)
    result = c.run(terse, "-o", "x.exr", preexec_fn=limit_address_space(64))
    c.expect_exit(result, 1)
    c.expect_in(result.err, "caustic: out of memory while reading the scene; nothing was written")


# ---- The command line -------------------------------------------------------------------

@case("sizes, threads and seeds out of range get accurate messages (no overflow, no errno text)")
def out_of_range_options(c):
    for options, phrase in ((["--width", "-2147483648"], "--width must be positive, found -2147483648"),
                            (["--width", "2147483648"], "--width 2147483648 is more than 65536"),
                            (["--height", "70000"], "--height 70000 is more than 65536"),
                            (["--threads", "100000"], "--threads 100000 is more than 1024"),
                            (["--seed", "-1"], "--seed must be a whole number from 0 to 18446744073709551615"),
                            (["--seed", "18446744073709551616"], "found '18446744073709551616'")):
        result = c.run(c.canonical, "-o", "x.exr", *options, small=False)
        c.expect_exit(result, 2)
        c.expect_in(result.err, phrase)
        c.check("Resource temporarily unavailable" not in result.err, result.err)
    result = c.run(c.canonical, "-o", "x.exr", "--seed", "18446744073709551615")
    c.expect_exit(result, 0)
    c.check(c.info(c.work / "x.exr")["header"].get("seed") == "18446744073709551615", "the largest seed changed")


@case("an extreme aspect ratio names the options actually given, without an overflowed size")
def extreme_aspect_ratio(c):
    tall = c.scene("tall.ray", FLOOR + LIGHT).read_text().replace("fov = 40;", "fov = 40; aspectratio = 1e-9;")
    (c.work / "tall.ray").write_text(tall)
    result = c.run("tall.ray", "-o", "x.exr", "--width", "10", small=False)
    c.expect_exit(result, 1)
    c.expect_in(result.err, "--width 10 and the camera's aspectratio 1e-09 make the image 1e+10 pixels tall")
    wide = tall.replace("aspectratio = 1e-9;", "aspectratio = 1e9;")
    (c.work / "wide.ray").write_text(wide)
    result = c.run("wide.ray", "-o", "x.exr", small=False)
    c.expect_exit(result, 1)
    c.expect_in(result.err, "the camera's aspectratio 1e+09 cannot be met by an image of 256 x 1 pixels")
    c.check(not re.search(r"--(width|height) \d", result.err),
            f"the message blames options that were not given:\n{result.err}")


@case("usage messages never mention --scene, which --help does not list")
def no_hidden_option_in_messages(c):
    for arguments, phrase in (([], "no scene file given"), (["a.ray", "b.ray", "-o", "x.exr"], "one scene file at a time"),
                              ([c.canonical], "no output file given")):
        result = c.run(*arguments, small=False)
        c.expect_exit(result, 2)
        c.expect_in(result.err, phrase)
        c.check("--scene" not in result.err, f"the message mentions --scene:\n{result.err}")
    result = c.run("--help", small=False)
    c.expect_exit(result, 0)
    for status in ("0", "1", "2", "3", "4", "5"):
        c.check(re.search(rf"^  {status}  \S", result.out, re.M), f"--help does not explain exit status {status}")


@case("a scene with a UTF-8 byte-order mark renders, a non-ASCII name is named with its bytes")
def bom_and_non_ascii(c):
    scene = c.work / "bom.ray"
    scene.write_bytes(b"\xef\xbb\xbf" + c.canonical.read_bytes())
    c.expect_exit(c.run(scene, "-o", "bom.exr"), 0)
    bad = c.scene("accent.ray", "sph\u00e8re { }\n")
    result = c.run(bad, "-o", "x.exr")
    c.expect_exit(result, 1)
    c.expect_in(result.err, r"accent.ray:3:4: the name 'sph\xC3\xA8re' has a non-ASCII character here")


@case("the photon attenuation error names the point light's file:line:col")
def photon_attenuation_location(c):
    scene = c.scene("attenuated.ray", FLOOR + "point_light { position = (0, 1, 0); linear_attenuation_coeff = 1; }\n")
    result = c.run(scene, "-o", "x.exr", "--method", "photon")
    c.expect_exit(result, 1)
    c.expect_in(result.err, "attenuated.ray:4:1: photon mapping needs physical point lights")


@case("file names with terminal escape characters are printed escaped")
def escapes_in_names(c):
    evil = "red\x1b[31m\x1b[2J.ray"
    result = c.run(evil, "-o", "x.exr")
    c.expect_exit(result, 1)
    c.check(b"\x1b" not in result.stderr, f"a raw ESC was printed: {result.stderr!r}")
    c.expect_in(result.err, r"red\x1B[31m\x1B[2J.ray")
    result = c.run(c.canonical, "-o", "out\x1b]0;owned\x07.exr", "--method", "no\x1bpe")
    c.check(b"\x1b" not in result.stderr and b"\x07" not in result.stderr, f"raw control bytes: {result.stderr!r}")


# ---- Reading the result ------------------------------------------------------------------

@case("trace --info prints size, channels and every header key, numbers also stored as NAME.text")
def info_reads_header(c):
    c.expect_exit(c.run(c.canonical, "-o", "out.exr"), 0)
    parsed = c.info(c.work / "out.exr")
    c.check(parsed["size"] == (16, 16), f"size {parsed.get('size')}")
    for channel in ("R", "G", "B", "variance.R", "variance.G", "variance.B"):
        c.check(channel in parsed["channels"], f"channel {channel} missing")
    for key, value in (("spp", "2"), ("passes", "1"), ("independentEstimates", "2"), ("badSamples", "0"),
                       ("seed", "1"), ("method", "path"), ("truncatedPaths", "0"), ("varianceKnown", "1"),
                       ("interrupted", "0")):
        c.check(parsed["header"].get(key) == value, f"header {key} = {parsed['header'].get(key)!r}, expected {value!r}")
    c.check("buildId" in parsed["header"], "no buildId")
    data = (c.work / "out.exr").read_bytes()
    for key in (b"spp.text", b"badSamples.text", b"varianceKnown.text", b"interrupted.text"):
        c.check(key + b"\0string\0" in data, f"no string attribute {key.decode()} in the file")
    result = subprocess.run([c.reader, "--info", str(c.work / "missing.exr")], capture_output=True, text=True)
    c.check(result.returncode == 1 and "missing.exr" in result.stderr, f"--info of a missing file: {result.stderr}")


@case("photon mode's closing line says passes x spp, what rays/s counts, and the stored photon counts")
def photon_closing_line(c):
    result = c.run(c.canonical, "-o", "p.exr", "--method", "photon", "--passes", "2", "--spp", "3", "--width", "16",
                   "--global-photons", "2000", "--caustic-photons", "2000", small=False)
    c.expect_exit(result, 0)
    c.expect_in(result.out, "photon, 2 passes x 3 spp in", "stdout")
    c.expect_in(result.out, "rays/s: camera, shadow and gathering rays; photon tracing is not counted", "stdout")
    c.check(re.search(r"stored in the last pass: \d+ global, \d+ caustic", result.out), f"no stored counts:\n{result.out}")


@case("on a terminal, photon mode's progress bar shows the pass and the photon-tracing phase")
def photon_progress_bar(c):
    import pty
    master, slave = pty.openpty()  # the bar is drawn only when stderr is a terminal
    command = [c.trace, c.canonical, "-o", "p.exr", "--method", "photon", "--passes", "2", "--width", "16",
               "--global-photons", "20000", "--caustic-photons", "20000", "--threads", "2"]
    process = subprocess.Popen(command, cwd=c.work, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    drawn = b""
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:  # EIO: the program closed the terminal
            break
        if not chunk:
            break
        drawn += chunk
    os.close(master)
    c.check(process.wait(timeout=120) == 0, f"exit {process.returncode}")
    text = drawn.decode(errors="replace")
    for stage in ("render pass 1/2, tracing photons [", "render pass 2/2, tracing photons [",
                  "render pass 2/2, rendering ["):
        c.expect_in(text, stage, "the terminal")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--case")
    parser.add_argument("--trace", type=pathlib.Path)
    parser.add_argument("--source", type=pathlib.Path)
    parser.add_argument("--work", type=pathlib.Path)
    parser.add_argument("--reader", type=pathlib.Path, help="the trace program that reads images (default --trace)")
    arguments = parser.parse_args()
    if arguments.list:
        for name, (description, _) in CASES.items():
            print(f"{name}|{description}")
        return 0
    if arguments.case not in CASES or not (arguments.trace and arguments.source and arguments.work):
        parser.error("give --list, or --case NAME with --trace, --source and --work")
    work = arguments.work / arguments.case
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    context = Context(arguments.trace.resolve(), arguments.source.resolve(), work,
                      (arguments.reader or arguments.trace).resolve())
    try:
        CASES[arguments.case][1](context)
    except Failure as failure:
        context.problems.append(str(failure))
    for problem in context.problems:
        print("FAILED: " + problem)
    if not context.problems:
        print("ok: " + CASES[arguments.case][0])
    return 1 if context.problems else 0


if __name__ == "__main__":
    sys.exit(main())
