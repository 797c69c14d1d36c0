#!/usr/bin/env python3
"""Checks the JSON Schemas of the problem and study files with an independent
validator (python3-jsonschema, draft 2020-12), and the manual's JSON examples.

    check_schema.py shipped ROOT STING
        - docs/schema/problem.schema.json and study.schema.json are valid
          against the 2020-12 meta-schema, and `STING schema problem|study`
          prints them byte for byte;
        - every problem file in problems/ and examples/ (and a study's inline
          base) validates against the problem schema, every *.study.json
          against the study schema;
        - every ```json block of README.md, CHANGELOG.md and docs/**/*.md stands under a
          line `<!-- file: PATH -->` (the block is that file) or
          `<!-- file: PATH POINTER -->` (the block is `"key": value`, the
          value at POINTER in that file), and equals it as JSON; every file
          so named validates and, for a problem, `STING check FILE` exits 0.
    check_schema.py valid SCHEMA FILE...     each file validates
    check_schema.py invalid SCHEMA FILE...   each file is rejected

Exit status 0 when everything holds, 1 otherwise (each failure listed).
"""
import glob
from importlib import metadata
import json
import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_links import manual_pages  # noqa: E402  (the pages the link check reads)

try:
    import jsonschema
except ImportError:
    print("check_schema.py needs python3-jsonschema (apt-get install python3-jsonschema)")
    sys.exit(1)


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def validator(schema_path):
    schema = load(schema_path)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def errors_of(v, doc):
    return sorted(v.iter_errors(doc), key=lambda e: list(e.absolute_path))


def describe(e):
    return "/" + "/".join(str(p) for p in e.absolute_path) + ": " + e.message[:200]


def resolve(doc, pointer):
    for token in pointer.split("/")[1:]:
        token = token.replace("~1", "/").replace("~0", "~")
        doc = doc[int(token)] if isinstance(doc, list) else doc[token]
    return doc


def doc_blocks(root):
    for page in manual_pages(root):
        lines = open(os.path.join(root, page), encoding="utf-8").read().split("\n")
        i = 0
        while i < len(lines):
            if lines[i].startswith("```json"):
                j = i + 1
                while j < len(lines) and not lines[j].startswith("```"):
                    j += 1
                k = i - 1
                while k >= 0 and not lines[k].strip():
                    k -= 1
                marker = re.fullmatch(r"<!-- file: (\S+)(?: (/\S*))? -->", lines[k].strip()) if k >= 0 else None
                yield page, i + 1, "\n".join(lines[i + 1:j]), marker
                i = j
            i += 1


def shipped(root, sting):
    failures = []
    problem = validator(os.path.join(root, "docs/schema/problem.schema.json"))
    study = validator(os.path.join(root, "docs/schema/study.schema.json"))
    for which in ("problem", "study"):
        printed = subprocess.run([sting, "schema", which], capture_output=True, text=True)
        with open(os.path.join(root, f"docs/schema/{which}.schema.json"), encoding="utf-8") as f:
            if printed.returncode != 0 or printed.stdout != f.read():
                failures.append(f"`sting schema {which}` is not docs/schema/{which}.schema.json")

    def check(path, label=None):
        doc = load(path)
        is_study = path.endswith(".study.json")
        label = label or os.path.relpath(path, root)
        for e in errors_of(study if is_study else problem, doc):
            failures.append(f"{label}: {describe(e)}")
        if is_study and isinstance(doc.get("base"), dict) and "set" not in doc:
            for e in errors_of(problem, doc["base"]):
                failures.append(f"{label}: /base{describe(e)}")
        return is_study

    files = sorted(glob.glob(os.path.join(root, "problems/*.json")) +
                   glob.glob(os.path.join(root, "examples/**/*.json"), recursive=True))
    for path in files:
        check(path)

    checked = set()
    blocks = 0
    for page, line, text, marker in doc_blocks(root):
        blocks += 1
        where = f"{page}:{line}"
        if not marker:
            failures.append(f"{where}: a JSON example without a `<!-- file: PATH -->` line above it")
            continue
        path = os.path.join(root, marker.group(1))
        if not os.path.exists(path):
            failures.append(f"{where}: no such file {marker.group(1)}")
            continue
        try:
            if marker.group(2):
                shown = json.loads("{" + text + "}")
                key = marker.group(2).rsplit("/", 1)[1]
                expected = {key: resolve(load(path), marker.group(2))}
            else:
                shown, expected = json.loads(text), load(path)
        except (ValueError, KeyError, IndexError) as e:
            failures.append(f"{where}: {e}")
            continue
        if shown != expected:
            failures.append(f"{where}: the example differs from {marker.group(1)} {marker.group(2) or ''}")
        if path not in checked:
            checked.add(path)
            if not check(path) and not path.endswith(".study.json"):
                r = subprocess.run([sting, "check", path], capture_output=True, text=True)
                if r.returncode != 0:
                    failures.append(f"{where}: `sting check {marker.group(1)}` exits {r.returncode}: "
                                    f"{r.stderr.strip()[:300]}")
    for f in failures:
        print(f)
    print(f"{len(files)} shipped files and {blocks} manual examples checked "
          f"(jsonschema {metadata.version('jsonschema')}), {len(failures)} failures")
    return 1 if failures else 0


def each(schema_path, paths, want_valid):
    v = validator(schema_path)
    wrong = 0
    for path in paths:
        errors = errors_of(v, load(path))
        if want_valid and errors:
            wrong += 1
            print(f"{path}: rejected: " + "; ".join(describe(e) for e in errors[:3]))
        elif not want_valid and not errors:
            wrong += 1
            print(f"{path}: accepted, but the program rejects it")
    print(f"{len(paths)} files, {wrong} disagree")
    return 1 if wrong else 0


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "shipped":
        return shipped(sys.argv[2], sys.argv[3])
    if len(sys.argv) >= 3 and sys.argv[1] in ("valid", "invalid"):
        return each(sys.argv[2], sys.argv[3:], sys.argv[1] == "valid")
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main())
