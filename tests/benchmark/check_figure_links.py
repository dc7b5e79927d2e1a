#!/usr/bin/env python3
"""Every figure a handout links exists: each Markdown image or link in handouts/*.md and
tests/docs/*.md whose target is a local file (figures/..., ../tests/..., a CSV) must name
a file in the repository. A missing figure would show students a broken image.

    check_figure_links.py --root REPOSITORY
"""
import argparse
import os
import re
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def local_targets(text):
    for match in LINK.finditer(text):
        target = match.group(1).split("#", 1)[0]
        if not target or re.match(r"^[a-z]+:", target):  # http:, https:, mailto:
            continue
        yield target


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", required=True)
    args = parser.parse_args()
    missing, checked = [], 0
    for folder in ("handouts", os.path.join("tests", "docs")):
        directory = os.path.join(args.root, folder)
        if not os.path.isdir(directory):
            continue
        for name in sorted(os.listdir(directory)):
            if not name.endswith(".md"):
                continue
            path = os.path.join(directory, name)
            with open(path, encoding="utf-8") as handle:
                text = handle.read()
            for target in local_targets(text):
                # Only figures and the data they are drawn from: other links are prose.
                if not re.search(r"\.(png|svg|jpg|csv)$", target):
                    continue
                checked += 1
                if not os.path.isfile(os.path.normpath(os.path.join(directory, target))):
                    missing.append(f"{os.path.join(folder, name)}: {target}")
    if missing:
        print("figures linked but missing (regenerate with `cmake --build build --target figures`):")
        for line in missing:
            print("  " + line)
        return 1
    print(f"all {checked} linked figures exist")
    return 0


if __name__ == "__main__":
    sys.exit(main())
