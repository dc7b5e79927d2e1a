"""report.html: one self-contained page a student can read offline, and the console table.

Every picture is embedded (data: URIs), so the page works when mailed, zipped or opened
from Gradescope's download. Small images are scaled up without smoothing, so a rejected
block stays a sharp square.
"""
from __future__ import annotations

import base64
import html
import pathlib

PICTURES = (("submission.png", "your image"), ("reference.png", "reference"),
            ("difference.png", "relative difference (red: yours brighter, blue: darker; full colour at 50%)"),
            ("blocks.png", "block tests (colour: z up to the threshold; yellow frame: rejected)"))
# A rejected case's second render (evaluate.judge_case), in the case folder's confirmation/.
SECOND_PICTURES = (("submission.png", "second render, fresh seeds"),
                   ("blocks.png", "second render's block tests (the verdict reads only the first's rejected tests)"))

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 72em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.15em; margin-top: 2em; }
table.summary { border-collapse: collapse; } table.summary td, table.summary th { padding: .25em .8em;
  border-bottom: 1px solid #ddd; text-align: left; }
.passed { color: #176a2c; } .failed { color: #b00020; } .muted { color: #666; }
.case { border: 1px solid #ccc; border-radius: .4em; padding: .2em 1em 1em; margin: 1em 0; }
figure { display: inline-block; margin: .4em; vertical-align: top; max-width: 17em; }
figure img { width: 16em; height: auto; image-rendering: pixelated; border: 1px solid #999; }
figcaption { font-size: .8em; color: #444; }
pre { background: #f6f6f6; padding: .6em; overflow-x: auto; font-size: .85em; white-space: pre-wrap; }
"""


# For a browser test (tests/grader/tests/test_report_browser.py): once loaded, the page records on
# <body> how many pictures failed to decode and how many test cases it shows.
CHECK_SCRIPT = ("<script>addEventListener('load', () => { const broken = [...document.images].filter("
                "i => !(i.complete && i.naturalWidth > 0)).length; document.body.dataset.brokenImages = broken; "
                "document.body.dataset.cases = document.querySelectorAll('.case').length; });</script>")


def _embedded(path: pathlib.Path) -> str | None:
    if not path.is_file():
        return None
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode()


def write_report(path: pathlib.Path, title: str, results: dict, case_dirs: dict):
    """results: the Gradescope document; case_dirs: test name -> folder holding its pictures."""
    e = html.escape
    rows, sections = [], []
    for number, test in enumerate(results["tests"]):
        status = test["status"]
        anchor = f"case-{number}"
        rows.append(f"<tr><td><a href='#{anchor}'>{e(test['name'])}</a></td><td class='{status}'>{status}</td>"
                    f"<td>{test['score']:g} / {test['max_score']:g}</td>"
                    f"<td class='muted'>{test['extra_data'].get('seconds', '')}</td></tr>")
        figures = []
        folder = case_dirs.get(test["name"])
        if folder:
            pictures = [(pathlib.Path(folder) / file, caption) for file, caption in PICTURES]
            pictures += [(pathlib.Path(folder) / "confirmation" / file, caption) for file, caption in SECOND_PICTURES]
            for file, caption in pictures:
                source = _embedded(file)
                if source:
                    figures.append(f"<figure><img src='{source}' alt='{e(caption)}'>"
                                   f"<figcaption>{e(caption)}</figcaption></figure>")
        sections.append(f"<div class='case' id='{anchor}'><h2>{e(test['name'])} "
                        f"<span class='{status}'>{status}</span> ({test['score']:g} / {test['max_score']:g})</h2>"
                        f"<pre>{e(test['output'])}</pre>{''.join(figures)}</div>")
    extra = results.get("extra_data", {})
    facts = "".join(f"<li>{e(str(k))}: {e(str(v))}</li>" for k, v in extra.items() if not isinstance(v, (dict, list)))
    page = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{e(title)}</title>"
            f"<style>{STYLE}</style></head><body><h1>{e(title)}</h1>"
            f"<p><strong>Score {results['score']:g} of {extra.get('max_score', 0):g}</strong></p>"
            f"<pre>{e(results.get('output', ''))}</pre>"
            f"<table class='summary'><tr><th>test case</th><th>verdict</th><th>points</th><th>seconds</th></tr>"
            f"{''.join(rows)}</table>{''.join(sections)}<h2>How this was graded</h2><ul>{facts}</ul>"
            f"<p class='muted'>Each image test compares your render with the reference, block by block and region "
            f"by region, against the noise the reference itself shows at this sample count; the threshold keeps "
            f"the chance that a correct solution fails anywhere in the assignment below the stated family-wise "
            f"rate. A rejected case is rendered again with fresh seeds and fails only if that second render "
            f"rejects again, in the same direction, a test the first rejected.</p>{CHECK_SCRIPT}</body></html>")
    temporary = path.with_name(path.name + ".partial")
    temporary.write_text(page)
    temporary.replace(path)


def console_table(results: dict) -> str:
    lines = [f"{'test case':<72} {'verdict':<8} {'points':>11} {'s':>6}"]
    for test in results["tests"]:
        seconds = test["extra_data"].get("seconds", "")
        lines.append(f"{test['name'][:72]:<72} {test['status']:<8} "
                     f"{test['score']:>5g} / {test['max_score']:<3g} {seconds!s:>6}")
        if test["status"] != "passed":
            lines += [f"    {line[:110]}" for line in _why(test.get("output", ""))]
    lines.append(f"{'total':<72} {'':<8} {results['score']:>5g} / {results['extra_data'].get('max_score', 0):<3g}")
    return "\n".join(lines)


def _why(output: str) -> list[str]:
    """A failed test's reason for the terminal: its verdict line, and the lines that say
    another task's code is involved (stubs reached, a hint) or that a bound was reached."""
    lines = [line.strip() for line in output.splitlines() if line.strip()]
    if not lines:
        return []
    involved = [line for line in lines[1:] if line.startswith(("(stubs of other tasks", "Hint:", "Note:"))]
    return [lines[0]] + involved

