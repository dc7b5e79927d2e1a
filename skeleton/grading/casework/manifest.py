"""The grading manifest: which scenes are rendered how, and which test cases judge them.

One reader for the grader (tests/grader/) and for a student's self-check
(skeleton/grading/check_public.py), so both see the same test cases, settings and seeds.
The manifest is assignments/<name>/grading.json; its optional "include" names a second file
(the cases students do not receive), which is merged in when it exists. That file may also
name, for a visible render, a private variant: a scene of its own with its own reference,
on which the grader judges the visible cases of that render (TestCase.shown_as), so that an
image made from the references students hold earns nothing there.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import pathlib
import secrets

VISIBILITIES = ("visible", "after_due_date", "after_published", "hidden")
METHODS = ("path", "photon")
# Seeds at or above this are the references' own (regeneration); grading
# seeds stay below, so a submission is never graded with a reference's random numbers.
REFERENCE_SEED_BASE = 1 << 62
PHOTON_SETTINGS = {"globalPhotons": "--global-photons", "causticPhotons": "--caustic-photons",
                   "kNearest": "--k-nearest", "maxRadius": "--max-radius", "gatherRays": "--gather-rays",
                   "view": "--view"}
# The debug views a case may grade (trace --view): each shows one part of the photon image
# (direct light alone, the global map's estimate, the caustic map's estimate, the final
# gather): a case built on one measures that part without the noise of the others.
# The photon-dot views are pictures for the eye, not estimates, and are not gradeable.
GRADEABLE_VIEWS = ("direct", "radiance-estimate", "caustics", "gather")


class ManifestError(Exception):
    """A manifest that cannot be used; the message names the file and what to fix."""


@dataclasses.dataclass(frozen=True)
class Render:
    """How one scene is rendered for grading: the same for the reference and every submission."""
    id: str
    scene: pathlib.Path
    method: str
    width: int
    height: int
    block_size: int
    spp: int  # per pass for photon mapping
    passes: int  # 1 for path tracing
    photon: dict
    regions: tuple  # (name, (left, top, right, bottom)) pairs
    hidden: bool  # defined in the included (hidden) file: its reference lives there too

    @property
    def units(self) -> int:
        """The render's independent units: camera samples (path) or passes (photon)."""
        return self.spp if self.method == "path" else self.passes

    def layout(self) -> dict:
        return {"width": self.width, "height": self.height, "blockSize": self.block_size,
                "regions": [{"name": name, "rect": list(rect)} for name, rect in self.regions]}

    def trace_arguments(self, seed: int, *, spp: int | None = None, passes: int | None = None) -> list[str]:
        """trace's options for this render (the scene path and -o come first, from the caller)."""
        arguments = ["--method", self.method, "--width", str(self.width), "--height", str(self.height),
                     "--spp", str(spp or self.spp), "--seed", str(seed), "--quiet"]
        if self.method == "photon":
            arguments += ["--passes", str(passes or self.passes)]
            for key, flag in PHOTON_SETTINGS.items():
                if key in self.photon:
                    arguments += [flag, str(self.photon[key])]
        return arguments

    def fingerprint(self, scene_text: str) -> str:
        """What a reference must have been rendered from: the settings and the scene's bytes."""
        settings = {"scene": scene_text, "method": self.method, "width": self.width, "height": self.height,
                    "spp": self.spp, "passes": self.passes, "photon": self.photon, "layout": self.layout()}
        return hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest()


@dataclasses.dataclass(frozen=True)
class TestCase:
    id: str
    title: str  # starts with the task id, as Gradescope shows it
    tasks: tuple
    render: Render
    points: float
    visibility: str
    build: str  # "task": the submission's files of these tasks over the reference; "submission": all its own
    time_limit: float
    # "two-call": an A1.2 case whose program asks the lights getDirection then getAttenuation
    # (the reference's two-call direct lighting) whatever interface the submission uses, so
    # that the pair, which the framework offers beside getAllLightInformation, is graded too.
    lights_interface: str | None = None
    # The visible render students have (and their self-check renders) when the grader judges
    # this case on a private variant of it instead (the included file's "privateVariants"):
    # `render` is then the variant, whose reference only the grader holds. None otherwise.
    shown_as: str | None = None

    @property
    def on_private_variant(self) -> bool:
        return self.shown_as is not None


@dataclasses.dataclass(frozen=True)
class Manifest:
    path: pathlib.Path
    assignment: str
    family_alpha: float
    reference_spp: int
    reference_passes: int
    renders: dict
    cases: tuple
    hidden_dir: pathlib.Path | None  # the included file's folder, when it was found
    # A case whose first render fails is rendered again with fresh seeds, and fails only if
    # the second render confirms the first's rejections at this level (evaluate.judge_case).
    confirm_alpha: float
    # The bound on one submission's whole grading (build, renders, unit tests), in seconds:
    # defaults.gradingTimeLimitSeconds; None when the manifest sets none (grade --time-limit).
    grading_time_limit: float | None = None
    # Below this mean z^2 over its block tests an image is a copy of the reference, not a
    # render (image_statistics.h, Comparison::tooClose): it scores 0. 0: not checked.
    replay_floor: float = 0.0

    @property
    def directory(self) -> pathlib.Path:
        return self.path.parent

    def reference_dir(self, render: Render) -> pathlib.Path:
        if render.hidden:
            return self.hidden_dir / "references"
        return self.directory / "references" / "grading"

    def case_alpha(self) -> float:
        """Each case's share of the family-wise false-failure rate (Sidak over the cases)."""
        return 1.0 - (1.0 - self.family_alpha) ** (1.0 / len(self.cases))

    def case_seed(self, grading_seed: int, case: TestCase) -> int:
        """A case's own seed, so that the cases are independent of one another."""
        return seed_of(f"{grading_seed}:{case.id}")

    def confirm_seed(self, grading_seed: int, case: TestCase) -> int:
        """The seed of a case's second render, independent of its first."""
        return seed_of(f"{grading_seed}:{case.id}:confirm")


def seed_of(text: str) -> int:
    """A grading seed derived from text (a case's, a test's): in [1, 2^62), below the references' own."""
    digest = hashlib.sha256(text.encode()).digest()
    return int.from_bytes(digest[:8], "little") % (REFERENCE_SEED_BASE - 1) + 1


def fresh_grading_seed() -> int:
    """A new grading's seed, in [1, 2^62)."""
    return secrets.randbelow(REFERENCE_SEED_BASE - 1) + 1


def _require(condition: bool, file: pathlib.Path, message: str):
    if not condition:
        raise ManifestError(f"{file}: {message}")


# The keys each level of a manifest may hold ("comment" anywhere): a misspelt key is refused
# with its name, never read as its default ("familyAlfa": 0.5 would otherwise grade at 0.001).
TOP_KEYS = {"assignment", "comment", "familyAlpha", "confirmAlpha", "confirmComment", "replayFloor",
            "replayComment", "include", "references", "unitTests", "defaults", "renders", "testCases"}
INCLUDED_KEYS = {"comment", "renders", "testCases", "privateVariants"}
DEFAULT_KEYS = {"width", "height", "blockSize", "timeLimitSeconds", "gradingTimeLimitSeconds"}
REFERENCE_KEYS = {"path": {"spp"}, "photon": {"passes"}}
CASE_KEYS = {"id", "title", "tasks", "render", "points", "visibility", "build", "timeLimitSeconds", "lightsInterface"}
RENDER_KEYS = {"scene", "method", "spp", "passes", "width", "height", "blockSize", "regions", *PHOTON_SETTINGS}


def _known_keys(entry, known, file: pathlib.Path, where: str):
    _require(isinstance(entry, dict), file, f"{where} must be an object")
    unknown = set(entry) - set(known) - {"comment"}
    _require(not unknown, file, f"{where}: unknown key(s) {sorted(unknown)}; known: {sorted(known)}")


def _read_json(file: pathlib.Path) -> dict:
    try:
        return json.loads(file.read_text())
    except FileNotFoundError:
        raise ManifestError(f"{file}: no such file (give --assignment the folder that holds grading.json)")
    except json.JSONDecodeError as error:
        raise ManifestError(f"{file}:{error.lineno}:{error.colno}: not valid JSON: {error.msg}")


def _render(render_id: str, entry: dict, defaults: dict, folder: pathlib.Path, file: pathlib.Path,
            hidden: bool) -> Render:
    where = f"render '{render_id}'"
    _known_keys(entry, RENDER_KEYS, file, where)
    method = entry.get("method")
    _require(method in METHODS, file, f"{where}: method must be one of {METHODS}, not {method!r}")
    scene = (folder / str(entry.get("scene", ""))).resolve()
    _require(scene.is_file(), file, f"{where}: scene {scene} does not exist")
    value = {key: entry.get(key, defaults.get(key)) for key in ("width", "height", "blockSize")}
    for key in ("width", "height", "blockSize"):
        _require(isinstance(value[key], int) and value[key] > 0, file, f"{where}: {key} must be a positive integer")
    spp = entry.get("spp")
    _require(isinstance(spp, int) and spp >= 1, file, f"{where}: spp must be a positive integer")
    passes = entry.get("passes", 1)
    _require(isinstance(passes, int) and passes >= 1, file, f"{where}: passes must be a positive integer")
    _require(method == "photon" or passes == 1, file, f"{where}: passes are for photon mapping only")
    _require(method == "path" or passes >= 2, file,
             f"{where}: photon mapping needs at least 2 passes (a pass is its unit of independence)")
    regions = []
    for region in entry.get("regions", []):
        rect = region.get("rect", [])
        _require(isinstance(region.get("name"), str) and len(rect) == 4 and rect[0] < rect[2] and rect[1] < rect[3]
                 and all(0 <= x <= 1 for x in rect), file,
                 f"{where}: a region needs a name and rect [left, top, right, bottom] in [0, 1], left < right, top < bottom")
        regions.append((region["name"], tuple(rect)))
    photon = {key: entry[key] for key in PHOTON_SETTINGS if key in entry}
    _require(method == "photon" or "view" not in entry, file, f"{where}: a view is for photon mapping only")
    _require("view" not in entry or entry["view"] in GRADEABLE_VIEWS, file,
             f"{where}: view must be one of {GRADEABLE_VIEWS}, not {entry.get('view')!r}")
    return Render(render_id, scene, method, value["width"], value["height"], value["blockSize"], spp, passes,
                  photon, tuple(regions), hidden)


def _private_variants(entry, renders: dict, file: pathlib.Path) -> dict:
    """The included file's "privateVariants": visible render id -> the hidden render the grader
    judges its visible cases on. A variant measures what its render measures, only on another
    scene: same method, size, blocks, samples and photon settings (the regions are its own)."""
    _require(isinstance(entry, dict), file, "privateVariants must map a visible render to a hidden one")
    same = ("method", "width", "height", "block_size", "spp", "passes", "photon")
    for public, private in entry.items():
        where = f"privateVariants: '{public}' -> '{private}'"
        _require(public in renders and not renders[public].hidden, file,
                 f"{where}: '{public}' is not a render of the visible grading.json")
        _require(private in renders and renders[private].hidden, file,
                 f"{where}: '{private}' is not a render defined in this file")
        differ = [key for key in same if getattr(renders[public], key) != getattr(renders[private], key)]
        _require(not differ, file, f"{where}: a variant must be rendered as its render is; {differ} differ")
    _require(len(set(entry.values())) == len(entry), file, "privateVariants: each variant stands for one render")
    return dict(entry)


def load(assignment_dir: pathlib.Path, *, include_hidden: bool = True) -> Manifest:
    """Reads assignments/<a>/grading.json (and its include, when present and wanted)."""
    file = pathlib.Path(assignment_dir) / "grading.json"
    data = _read_json(file)
    _known_keys(data, TOP_KEYS, file, "the manifest")
    defaults = data.get("defaults", {})
    _known_keys(defaults, DEFAULT_KEYS, file, "defaults")
    references = data.get("references", {})
    _known_keys(references, REFERENCE_KEYS, file, "references")
    for method in ("path", "photon"):
        _known_keys(references.get(method, {}), REFERENCE_KEYS[method], file, f"references.{method}")
    renders = {}
    raw_cases = [(case, file) for case in data.get("testCases", [])]
    for render_id, entry in data.get("renders", {}).items():
        renders[render_id] = _render(render_id, entry, defaults, file.parent, file, False)
    hidden_dir = None
    variants: dict = {}
    if include_hidden and data.get("include"):
        included = (file.parent / data["include"]).resolve()
        if included.is_file():
            hidden_dir = included.parent
            extra = _read_json(included)
            _known_keys(extra, INCLUDED_KEYS, included, "the included manifest")
            for render_id, entry in extra.get("renders", {}).items():
                _require(render_id not in renders, included, f"render '{render_id}' is defined twice")
                renders[render_id] = _render(render_id, entry, defaults, included.parent, included, True)
            raw_cases += [(case, included) for case in extra.get("testCases", [])]
            variants = _private_variants(extra.get("privateVariants", {}), renders, included)
    cases, seen = [], set()
    for entry, where in raw_cases:
        _known_keys(entry, CASE_KEYS, where, f"test case {entry.get('id', '?') if isinstance(entry, dict) else '?'}")
        case_id = entry.get("id", "")
        _require(case_id and case_id not in seen, where, f"test case ids must be present and unique: {case_id!r}")
        seen.add(case_id)
        tasks = tuple(entry.get("tasks", ()))
        title = entry.get("title", "")
        _require(tasks and title.startswith(tasks[0].split(".")[0]), where,
                 f"test case {case_id}: needs tasks, and a title that starts with its task id")
        _require(entry.get("render") in renders, where, f"test case {case_id}: unknown render {entry.get('render')!r}")
        _require(entry.get("visibility") in VISIBILITIES, where,
                 f"test case {case_id}: visibility must be one of {VISIBILITIES}")
        build = entry.get("build", "task")
        _require(build in ("task", "submission"), where, f"test case {case_id}: build is 'task' or 'submission'")
        points = entry.get("points")
        _require(isinstance(points, (int, float)) and points >= 0, where, f"test case {case_id}: points >= 0")
        interface = entry.get("lightsInterface")
        _require(interface in (None, "two-call") and (interface is None or (build == "task" and tasks == ("A1.2",))),
                 where, f"test case {case_id}: lightsInterface is 'two-call', for a per-task case of A1.2 alone")
        render = renders[entry["render"]]
        shown_as = None
        if entry["visibility"] == "visible" and render.id in variants:
            shown_as, render = render.id, renders[variants[render.id]]
        cases.append(TestCase(case_id, title, tasks, render, float(points), entry["visibility"],
                              build, float(entry.get("timeLimitSeconds", defaults.get("timeLimitSeconds", 120))),
                              interface, shown_as))
    _require(cases, file, "lists no test cases")
    # The two alphas are stated in the manifest alone (no default here or in compare-images).
    alpha, confirm_alpha = data.get("familyAlpha"), data.get("confirmAlpha")
    _require(isinstance(alpha, (int, float)) and 0 < alpha < 1, file, "familyAlpha must be given, in (0, 1)")
    _require(isinstance(confirm_alpha, (int, float)) and 0 < confirm_alpha < 1, file,
             "confirmAlpha must be given, in (0, 1)")
    replay_floor = data.get("replayFloor", 0.0)
    _require(isinstance(replay_floor, (int, float)) and 0 <= replay_floor < 1, file,
             "replayFloor must be in [0, 1) (0: copies of the reference are not looked for)")
    grading_time_limit = defaults.get("gradingTimeLimitSeconds")
    _require(grading_time_limit is None or (isinstance(grading_time_limit, (int, float)) and grading_time_limit > 0),
             file, "defaults.gradingTimeLimitSeconds must be a positive number of seconds")
    return Manifest(file, data.get("assignment", file.parent.name), alpha, int(references.get("path", {}).get("spp", 16384)),
                    int(references.get("photon", {}).get("passes", 128)),
                    renders, tuple(cases), hidden_dir, float(confirm_alpha), grading_time_limit, float(replay_floor))
