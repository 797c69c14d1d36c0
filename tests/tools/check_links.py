#!/usr/bin/env python3
"""Checks that the documentation's references resolve.

    check_links.py ROOT

In README.md, CHANGELOG.md and docs/**/*.md: every relative Markdown link
[text](path#anchor) names a file that exists (relative to the page) and,
for a Markdown page, an anchor that one of its headings makes (GitHub's
rule: lowercase, punctuation other than '-' and '_' dropped, spaces to
'-'); every repository path written in backticks (`problems/...`,
`examples/...`, `src/...`, ...) exists; and a code block that is not JSON
under a line `<!-- file: PATH -->` (a script shown whole) equals that file
(JSON blocks are compared by check_schema.py). Exit status 1, listing each
broken reference with its page and line.
"""
import os
import re
import sys

PAGES = ["README.md", "CHANGELOG.md"]
PATH_ROOTS = ("problems/", "examples/", "materials/", "tests/", "src/", "cli/", "docs/", ".ci/")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\s]+)`")


def slug(heading):
    text = heading.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    out = set()
    in_code = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                in_code = not in_code
            elif not in_code and line.startswith("#"):
                out.add(slug(line.lstrip("#")))
    return out


MARKER = re.compile(r"<!-- file: (\S+) -->")


def check(root, page, errors):
    base = os.path.dirname(os.path.join(root, page))
    in_code = False
    shown = None  # (file, first line, lines) of a block that shows a file whole
    previous = ""
    with open(os.path.join(root, page), encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if line.startswith("```"):
                in_code = not in_code
                marker = MARKER.fullmatch(previous.strip())
                if in_code and marker and not line.startswith("```json"):
                    shown = (marker.group(1), number, [])
                elif not in_code and shown:
                    path = os.path.join(root, shown[0])
                    if not os.path.exists(path):
                        errors.append(f"{page}:{shown[1]}: no such file {shown[0]}")
                    elif open(path, encoding="utf-8").read().rstrip("\n") != "".join(shown[2]).rstrip("\n"):
                        errors.append(f"{page}:{shown[1]}: the block differs from {shown[0]}")
                    shown = None
                previous = line
                continue
            if line.strip():
                previous = line
            if shown:
                shown[2].append(line)
            where = f"{page}:{number}"
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    continue  # http:, https:, mailto:
                path, _, anchor = target.partition("#")
                full = os.path.normpath(os.path.join(base, path)) if path else os.path.join(root, page)
                if not os.path.exists(full):
                    errors.append(f"{where}: link to a missing file: {target}")
                elif anchor and full.endswith(".md") and anchor not in anchors(full):
                    errors.append(f"{where}: link to a missing heading: {target}")
            if in_code:
                continue
            for token in CODE.findall(line):
                token = token.rstrip(".,;:)")
                if not token.startswith(PATH_ROOTS) or any(c in token for c in "*<>[]{}$|"):
                    continue
                if not os.path.exists(os.path.join(root, token)):
                    errors.append(f"{where}: no such path in the repository: {token}")


def manual_pages(root):
    """README.md, CHANGELOG.md and every page under docs/, as paths from root."""
    pages = list(PAGES)
    for folder, _, files in sorted(os.walk(os.path.join(root, "docs"))):
        pages += sorted(os.path.relpath(os.path.join(folder, p), root) for p in files if p.endswith(".md"))
    return pages


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    pages = manual_pages(root)
    errors = []
    for page in pages:
        if os.path.exists(os.path.join(root, page)):
            check(root, page, errors)
    for e in errors:
        print(e)
    print(f"{len(pages)} pages checked, {len(errors)} broken references")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
