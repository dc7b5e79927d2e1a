"""What a student may read of a visible case the grader judged on a private variant.

A private variant (the hidden manifest's "privateVariants", casework/manifest.py) is a scene
of the grader's own standing in for a visible render, so that an image made from the
references students hold earns nothing. Its reference must then stay as unseen as a hidden
case's: every value of it, or of a comparison with it, would let a submission that cannot
render learn it over a few submissions and replay it. So the case's words say where and
which way only (casework/evaluate.py, `_row_text`), its extra_data keeps counts, and its
pictures of the reference and of the comparison are deleted; the student's own image stays.
Course staff keep every number in the case folder's comparison.json.
"""
from __future__ import annotations

import pathlib

import sealed_cases

# compare-images' pictures that carry the variant's reference: itself, and the comparison.
REFERENCE_PICTURES = ("reference.png", "difference.png", "blocks.png")


def note(case) -> str:
    """The line that says a visible case was judged on the grader's own variant of its scene."""
    return (f"Judged on the grader's private variant of {case.shown_as} (its objects and lights moved; its "
            f"reference is not in your copy), so this output gives no reference values. "
            f"check_public.py runs this case on {case.shown_as} itself, with every number.")


def withhold(case_dir: pathlib.Path, extra: dict) -> None:
    """Deletes the variant's reference pictures (first, second and own renders') and reduces
    extra_data's statistics to counts."""
    for folder in (case_dir, case_dir / "confirmation", case_dir / sealed_cases.OWN_FOLDER):
        for name in REFERENCE_PICTURES:
            (folder / name).unlink(missing_ok=True)
    extra["statistics"] = sealed_cases.sealed_statistics(extra.get("statistics") or {})
