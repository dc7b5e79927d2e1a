#!/usr/bin/env python3
"""The TA handbook's commands name files, options and targets that exist; nothing is run.

    python3 tests/tools/check_handbook_commands.py [--root REPO] [--doc tests/INSTRUCTOR-NOTES.md]
    python3 tests/tools/check_handbook_commands.py --self-test     # plants one mistake of each kind

Reads every fenced ```sh block of the document and takes each command as a TA would type it
at the repository's root (a trailing backslash continues a line; &&, ||, ;, | separate
commands), and checks:
  - every repository path it names exists: a word with a "/" in it, looked up from the
    repository's root, or from the folder of an earlier `cd` in the same block. Excepted:
    paths under build*/, out/ or .tools/ (what the commands make), absolute paths,
    paths after a redirection (> or >>, which makes them), and placeholders, a path with a
    component in capitals (OUT, DIR, ID.ray, OUT1) or <...>;
  - every option given to build/bin/grade is one that tests/grader/grade.py's argparse defines;
  - every target of `cmake --build ... --target X` is defined in the project's CMake files
    (add_custom_target, add_executable, add_library);
  - every option given to `python3 path/script.py` appears in that script's text;
  - every `--preset` is one of CMakePresets.json of its kind (configure, build, test),
    every plain `ctest -L` label is one that some LABELS of the CMake files sets, and every
    `ctest -R` pattern matches the name of some test: add_test's names with their foreach
    loops expanded, and Catch2's test cases as their sources name them.
Outside the blocks, each backticked path of the prose must exist too (from the root or
from the document's folder), with the same exceptions.

Prints one line per problem, "DOC:LINE: what is wrong"; exit status 1 if there is any (or
if the document has no sh block: a check of nothing would pass), 0 otherwise. Python 3
standard library only.
"""
from __future__ import annotations

import argparse
import dataclasses
import glob
import json
import os
import pathlib
import re
import shlex
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOC = pathlib.Path("tests") / "INSTRUCTOR-NOTES.md"
GRADE_SCRIPT = pathlib.Path("tests") / "grader" / "grade.py"

FENCE = re.compile(r"^\s*```\s*([\w-]*)")
SHELL_FENCES = ("sh", "bash", "shell")
# A word that may be a path: letters, digits, . _ - * and placeholders' <>, with a "/".
PATH_LIKE = re.compile(r"^(?:\.{1,2}/)*[\w.*<>+-]+(?:/[\w.*<>+-]*)+$")
# A component in capitals stands for the TA's own name (OUT, DIR, ID.ray, OUT1); <...> too.
PLACEHOLDER = re.compile(r"^[A-Z][A-Z0-9_]*(?:\.[\w.]+)?$|<|>|^\.\.\.$")
OPERATORS = {"&&", "||", ";", "|", "&", "(", ")"}
REDIRECTIONS = {">", ">>", "<", "2>", "&>"}
# Words that run the next word as the command (nice ctest ..., time build/bin/grade ...).
WRAPPERS = {"nice", "time", "sudo", "env", "exec"}
# Options whose value is a pattern, a message or a name, never a path.
NOT_PATH_VALUE = {"-R", "-E", "-L", "-LE", "--tests-regex", "--label-regex", "-m", "--shard"}
TARGET_DEFINITION = re.compile(r"\badd_(?:custom_target|executable|library)\(\s*([\w.+-]+)(?=[\s)])")
LABELS = re.compile(r"\bLABELS\s+(?:\"([^\"]*)\"|([^\s)\"]+))")
CMAKE_BUILTIN_TARGETS = {"all", "clean", "help", "install"}
BACKTICKS = re.compile(r"`([^`]+)`")


@dataclasses.dataclass
class Command:
    line: int  # the document's line where the command starts
    words: list
    cwd: pathlib.Path | None  # where its relative paths are looked up; None: a placeholder folder


@dataclasses.dataclass
class Project:
    """What the commands are checked against, read once from the repository."""
    root: pathlib.Path
    grade_options: set
    targets: set
    labels: set
    presets: dict  # kind (configure, build, test) -> names
    test_names: set  # ctest entries' names, as far as the CMake files spell them out

    @classmethod
    def read(cls, root: pathlib.Path) -> "Project":
        return cls(root, grade_options(root / GRADE_SCRIPT), cmake_definitions(root, TARGET_DEFINITION),
                   cmake_labels(root), presets(root), test_names(root))


def grade_options(script: pathlib.Path) -> set:
    """The option strings of grade.py's add_argument calls (and argparse's own --help)."""
    options = {"-h", "--help"}
    for call in re.finditer(r"add_argument\(((?:\s*\"[^\"]+\"\s*,?)+)", script.read_text()):
        options.update(name for name in re.findall(r"\"([^\"]+)\"", call.group(1)) if name.startswith("-"))
    return options


def cmake_files(root: pathlib.Path) -> list:
    """The project's CMake files. Build trees (which copy and generate some), out/ and hidden
    folders (.git) are not walked: they are not the project's, and a build tree is large."""
    found = []
    for folder, subfolders, files in os.walk(root):
        subfolders[:] = [d for d in subfolders if not (d.startswith(("build", ".")) or d == "out")]
        found += [pathlib.Path(folder) / f for f in files if f == "CMakeLists.txt" or f.endswith(".cmake")]
    return sorted(found)


def cmake_definitions(root: pathlib.Path, pattern: re.Pattern) -> set:
    # A name built from a variable (lights-abi-probe-${side}) cannot be matched: left out.
    return {name for path in cmake_files(root) for name in pattern.findall(path.read_text())} | CMAKE_BUILTIN_TARGETS


def cmake_labels(root: pathlib.Path) -> set:
    labels = set()
    for path in cmake_files(root):
        for quoted, bare in LABELS.findall(path.read_text()):
            labels.update(label for label in (quoted or bare).split(";") if label and "$" not in label)
    return labels


def test_names(root: pathlib.Path) -> set:
    """The names of add_test (and of set(name ...) before it), with foreach variables expanded;
    Catch2's test cases and TEST_PREFIXes, whose entries are discovered at build time, as they are."""
    names = set()
    for path in cmake_files(root):
        text = path.read_text()
        values: dict = {}
        # Every foreach of a variable in the file lends it its values: a few names too many
        # (two loops over ${suite}), never one too few.
        for variable, items in re.findall(r"foreach\(\s*(\w+)\s+([^)]*)\)", text):
            words = [w.strip('"') for w in items.split()]
            if "LISTS" not in words:  # a list known only at configure time stays ${variable}
                values.setdefault(variable, []).extend(w for w in words if w not in ("IN", "ITEMS"))
        templates = re.findall(r"add_test\(\s*NAME\s+\"([^\"]+)\"", text)
        templates += re.findall(r"set\(\s*name\s+\"([^\"]+)\"", text)
        for template in templates:
            if template != "${name}":  # add_test(NAME "${name}"): its set(name ...) is the template
                names.update(expand(template, values))
        names.update(re.findall(r"TEST_PREFIX\s+\"([^\"]+)\"", text))
    for path in [*root.glob("tests/**/*.cpp"), *root.glob("skeleton/tests/**/*.cpp")]:
        names.update(re.findall(r"TEST_CASE\(\s*\"((?:[^\"\\]|\\.)*)\"", path.read_text()))
    return names


def expand(template: str, values: dict) -> tuple:
    """Every name a template gives with the foreach values of its variables."""
    match = re.search(r"\$\{(\w+)\}", template)
    if not match or match.group(1) not in values:
        return (template,)
    return tuple(name for value in values[match.group(1)]
                 for name in expand(template[:match.start()] + value + template[match.end():], values))


def presets(root: pathlib.Path) -> dict:
    file = root / "CMakePresets.json"
    data = json.loads(file.read_text()) if file.is_file() else {}
    return {kind: {p["name"] for p in data.get(f"{kind}Presets", [])} for kind in ("configure", "build", "test")}


def shell_blocks(text: str):
    """(first line number, [(line number, line)]) for each fenced sh block."""
    block, kind = None, None
    for number, line in enumerate(text.splitlines(), start=1):
        fence = FENCE.match(line)
        if fence and kind is None:
            kind = fence.group(1) or "text"
            block = (number + 1, []) if kind in SHELL_FENCES else None
        elif fence:
            if block is not None:
                yield block
            block, kind = None, None
        elif block is not None:
            block[1].append((number, line))


def logical_lines(lines: list):
    """(number, text) with backslash continuations joined."""
    pending, start = "", None
    for number, line in lines:
        if start is None:
            start = number
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1] + " "
            continue
        yield start, pending + line
        pending, start = "", None
    if start is not None:
        yield start, pending


def split_words(text: str) -> list:
    """The line's words, shell-quoted as bash would read them, with operators as words of their own."""
    text = re.sub(r"<[^<>\s]*>", "PLACEHOLDER", text)  # <name> is a placeholder, not a redirection
    lexer = shlex.shlex(text, posix=True, punctuation_chars=";&|()<>")
    lexer.whitespace_split = True
    lexer.commenters = "#"
    return list(lexer)


def commands_of(blocks, root: pathlib.Path, problems: list, doc: str):
    """Every command of the blocks, with the folder its relative paths are looked up in."""
    for _, lines in blocks:
        cwd: pathlib.Path | None = root  # each block starts at the root, as the handbook says
        for number, text in logical_lines(lines):
            try:
                words = split_words(text)
            except ValueError as error:
                problems.append(f"{doc}:{number}: cannot be read as a shell line ({error})")
                continue
            current: list = []
            for word in words + [";"]:
                if word not in OPERATORS:
                    current.append(word)
                    continue
                while current and (re.match(r"^\w+=", current[0]) or current[0] in WRAPPERS):
                    current = current[1:]
                if current:
                    yield Command(number, current, cwd)
                    if current[0] == "cd" and len(current) > 1:
                        cwd = moved(cwd, current[1])
                current = []


def moved(cwd: pathlib.Path | None, target: str) -> pathlib.Path | None:
    if cwd is None or target.startswith(("/", "~", "$")) or is_placeholder(target) or excepted_root(target):
        return None  # somewhere this check cannot see: later relative paths are not checked
    return (cwd / target).resolve()


def is_placeholder(word: str) -> bool:
    return any(PLACEHOLDER.search(part) for part in word.split("/"))


def excepted_root(word: str) -> bool:
    """Made by the commands, not kept in the repository: build trees, out/, and .tools/ (the
    pinned formatter that .ci/install-dependencies.sh installs)."""
    first = word.split("/")[0]
    return first.startswith("build") or first in ("out", ".tools")


def path_problem(word: str, bases: list) -> str | None:
    """Why `word`, a path named by the document, is wrong; None when it exists or is excepted."""
    if not PATH_LIKE.match(word) or "://" in word:
        return None
    if all(part.isdigit() or len(part) <= 1 for part in word.split("/") if part):
        return None  # 1/3 or k/n: a fraction, not a path
    if any(base is None for base in bases):
        return None
    for base in bases:
        candidate = str(base / word)
        if glob.glob(candidate) if "*" in word else pathlib.Path(candidate).exists():
            return None
    if excepted_root(word) or is_placeholder(word):
        return None
    return f"names {word}, which does not exist"


def check_paths(command: Command) -> list:
    problems, skip_next = [], False
    for word in command.words:
        if skip_next:
            skip_next = False
            continue
        if word in REDIRECTIONS or word in NOT_PATH_VALUE:
            skip_next = True
            continue
        if word.startswith("-"):
            if "=" not in word:
                continue
            word = word.split("=", 1)[1]
        if word.startswith(("/", "~", "$")):
            continue
        problem = path_problem(word, [command.cwd])
        if problem:
            problems.append(problem)
    return problems


def options_of(words: list) -> list:
    """The options among the words: --name (before any =) and -x, not negative numbers."""
    return [w.split("=", 1)[0] for w in words if re.match(r"^--?[A-Za-z]", w)]


def check_grade(command: Command, project: Project) -> list:
    if not re.search(r"(^|/)bin/grade$", command.words[0]):
        return []
    return [f"build/bin/grade has no option {option} ({GRADE_SCRIPT}'s argparse does not define it)"
            for option in options_of(command.words[1:]) if option not in project.grade_options]


def check_cmake(command: Command, project: Project) -> list:
    words, problems = command.words, []
    if words[0] not in ("cmake", "ctest"):
        return []
    building = words[0] == "cmake" and "--build" in words
    for index, word in enumerate(words):
        value = word.split("=", 1)[1] if "=" in word else (words[index + 1] if index + 1 < len(words) else "")
        name = word.split("=", 1)[0]
        if building and name in ("--target", "-t"):
            following = [value] if "=" in word else _until_option(words[index + 1:])
            for target in following:
                if target not in project.targets:
                    problems.append(f"cmake --build: no CMake file of the project defines the target {target}")
        if name == "--preset":
            kind = "test" if words[0] == "ctest" else "build" if building else "configure"
            if value not in project.presets[kind]:
                problems.append(f"{words[0]}: CMakePresets.json has no {kind} preset {value}")
        if words[0] == "ctest" and name in ("-R", "--tests-regex") and value:
            problems += test_pattern_problems(value, project)
        if words[0] == "ctest" and name in ("-L", "--label-regex", "-LE", "--label-exclude"):
            if re.match(r"^[\w-]+$", value) and value not in project.labels:
                problems.append(f"ctest: no CMake file of the project gives a test the label {value}")
    return problems


def test_pattern_problems(pattern: str, project: Project) -> list:
    try:
        compiled = re.compile(pattern)
    except re.error as error:
        return [f"ctest -R {pattern!r} is not a regular expression ({error})"]
    if any(compiled.search(name) for name in project.test_names):
        return []
    return [f"ctest -R {pattern!r} matches no test the project's CMake files name"]


def _until_option(words: list) -> list:
    taken = []
    for word in words:
        if word.startswith("-"):
            break
        taken.append(word)
    return taken


def check_python(command: Command) -> list:
    words = command.words
    if not re.match(r"^python3?(\.\d+)?$", words[0]) or command.cwd is None:
        return []
    rest = words[1:]
    while rest and rest[0].startswith("-") and rest[0] not in ("-c", "-m", "-"):
        rest = rest[1:]  # the interpreter's own options (-u, -B)
    if not rest or rest[0] in ("-c", "-m", "-"):
        return []
    script = command.cwd / rest[0]
    if not script.is_file():
        return []  # check_paths says so, unless it is a placeholder
    text = script.read_text()
    return [f"{rest[0]} has no option {option} (it does not appear in the script)"
            for option in options_of(rest[1:])
            if not re.search(r"(?<![\w-])" + re.escape(option) + r"(?![\w-])", text)]


def prose_problems(text: str, root: pathlib.Path, doc_dir: pathlib.Path) -> list:
    """(line, problem) for every backticked path of the prose (outside fences) that is wrong."""
    found, fenced = [], False
    for number, line in enumerate(text.splitlines(), start=1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if fenced:
            continue
        for span in BACKTICKS.findall(line):
            for word in span.split():
                word = word.rstrip(".,;:)").lstrip("(")
                if word.startswith(("/", "~", "$", "-")):
                    continue
                problem = path_problem(word, [root, doc_dir])
                if problem:
                    found.append((number, problem))
    return found


def shown(doc: pathlib.Path, root: pathlib.Path) -> str:
    """The document's name as a TA finds it: from the root when it lies there."""
    return str(doc.relative_to(root)) if doc.is_relative_to(root) else str(doc)


def check(root: pathlib.Path, doc: pathlib.Path) -> tuple[list, int]:
    """(problems, commands checked) for the document."""
    project = Project.read(root)
    text = doc.read_text()
    name = shown(doc, root)
    problems: list = []
    blocks = list(shell_blocks(text))
    if not blocks:
        return [f"{name}: no fenced sh block: nothing to check"], 0
    count = 0
    for command in commands_of(blocks, root, problems, name):
        count += 1
        for problem in (check_paths(command) + check_grade(command, project) + check_cmake(command, project)
                        + check_python(command)):
            problems.append(f"{name}:{command.line}: {problem}")
    problems += [f"{name}:{number}: {problem}" for number, problem in prose_problems(text, root, doc.parent)]
    return problems, count


# One planted mistake of each kind, with a word of the line the check must print for it.
PLANTS = [
    ("build/bin/grade --assignment assignments/monte-carlo --submision DIR --out OUT", "--submision"),
    ("python3 tests/tools/make_student_copy.py OUT --zip", "--zip"),
    ("cmake --build build --target fairness-studies", "fairness-studies"),
    ("python3 tests/tools/strip_solutions.py", "strip_solutions.py"),
    ("ctest --preset quick", "quick"),
    ("ctest --test-dir build -L stabilty", "stabilty"),
    ('ctest --test-dir build -R "grader: ReferenceTestz"', "ReferenceTestz"),
]
CLEAN = ["cd assignments/monte-carlo && ls scenes/cornell-box.ray",
         'ctest --test-dir build -R "grader: (ReferenceTests|SkeletonTests)" -L grader',
         "build/bin/grade --assignment assignments/monte-carlo --batch DIR --out OUT --shard 1/3 --jobs 2",
         "head -n 1 OUT1/summary.csv > summary.csv  # a comment naming no/such/file"]


def self_test(root: pathlib.Path) -> int:
    """The check finds each planted mistake once and nothing in lines that are right."""
    failures = 0
    with tempfile.TemporaryDirectory(prefix="check-handbook-") as scratch:
        for line in CLEAN + [plant for plant, _ in PLANTS]:
            doc = pathlib.Path(scratch) / "doc.md"
            doc.write_text(f"# A document\n\n```sh\n{line}\n```\n")
            problems, _ = check(root, doc)
            expected = next((word for plant, word in PLANTS if plant == line), None)
            right = (not problems) if expected is None else (len(problems) == 1 and expected in problems[0])
            print(f"{'ok' if right else 'FAILED'}: {line}" + "".join(f"\n    {p}" for p in problems))
            failures += not right
    print(f"check_handbook_commands: self-test: {len(PLANTS) + len(CLEAN) - failures} of "
          f"{len(PLANTS) + len(CLEAN)} lines judged right")
    return 1 if failures else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=pathlib.Path, default=ROOT, help="repository root (default: this script's)")
    parser.add_argument("--doc", type=pathlib.Path, help=f"the document (default: ROOT/{DOC})")
    parser.add_argument("--self-test", action="store_true",
                        help="plant one mistake of each kind and expect each to be found")
    arguments = parser.parse_args()
    root = arguments.root.resolve()
    if arguments.self_test:
        return self_test(root)
    doc = (arguments.doc or root / DOC).resolve()
    problems, count = check(root, doc)
    for problem in problems:
        print(problem)
    if problems:
        print(f"check_handbook_commands: {len(problems)} problem(s); fix the document, or the code it describes")
        return 1
    print(f"check_handbook_commands: {count} commands of {shown(doc, root)}: every path, option, target, "
          "preset, label and test name they use exists")
    return 0


if __name__ == "__main__":
    sys.exit(main())
