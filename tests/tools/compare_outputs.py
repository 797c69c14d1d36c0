#!/usr/bin/env python3
"""Runs the program on every shipped problem and compares the outputs.

    compare_outputs.py record BINARY OUT_DIR [--commands static,modes,...]
        runs BINARY <command> <problem> --json <file> for every problems/*.json
        (from the current folder) and command, and keeps the JSON, the
        standard output, the standard error and the exit status of each run
        in OUT_DIR; then runs BINARY study <study> --jobs 1 (one thread, so
        the records keep their order) for every examples/*.study.json into
        OUT_DIR/<name>.study/;
    compare_outputs.py diff DIR_A DIR_B
        compares two such folders byte for byte and lists every file that
        differs or is missing from one of them; exit status 1 if any does.

The standard error is compared with every occurrence of the binary's path
replaced by "sting", so two builds in different folders compare equal.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys

DEFAULT_COMMANDS = "check,static,influence,modes,divergence,trim,simulate,aeroelastic"


def keep(run, base, binary):
    with open(base + ".stdout", "wb") as f:
        f.write(run.stdout)
    with open(base + ".stderr", "wb") as f:
        f.write(run.stderr.replace(os.fsencode(binary), b"sting"))
    with open(base + ".status", "w") as f:
        f.write(f"{run.returncode}\n")


def record(binary, out, commands, problems):
    os.makedirs(out, exist_ok=True)
    for problem in problems:
        stem = os.path.splitext(os.path.basename(problem))[0]
        for command in commands:
            base = os.path.join(out, f"{stem}.{command}")
            json_path = base + ".json"
            if os.path.exists(json_path):
                os.remove(json_path)
            run = subprocess.run([binary, command, problem, "--json", json_path],
                                 capture_output=True)
            keep(run, base, binary)
            print(f"{stem:24s} {command:12s} exit {run.returncode}")


def record_studies(binary, out, studies):
    for study in studies:
        stem = os.path.basename(study).removesuffix(".study.json")
        folder = os.path.join(out, stem + ".study")
        shutil.rmtree(folder, ignore_errors=True)
        run = subprocess.run([binary, "study", study, "--out", folder, "--jobs", "1", "--quiet"],
                             capture_output=True)
        keep(run, folder, binary)
        print(f"{stem:24s} {'study':12s} exit {run.returncode}")


def files(top):
    found = set()
    for d, _, names in os.walk(top):
        for name in names:
            found.add(os.path.relpath(os.path.join(d, name), top))
    return found


def diff(a, b):
    names = sorted(files(a) | files(b))
    bad = 0
    for name in names:
        pa, pb = os.path.join(a, name), os.path.join(b, name)
        if not os.path.exists(pa) or not os.path.exists(pb):
            print(f"{name}: only in {a if os.path.exists(pa) else b}")
            bad += 1
            continue
        with open(pa, "rb") as fa, open(pb, "rb") as fb:
            if fa.read() != fb.read():
                print(f"{name}: differs")
                bad += 1
    print(f"{len(names)} files compared, {bad} differ")
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="mode", required=True)
    r = sub.add_parser("record")
    r.add_argument("binary")
    r.add_argument("out")
    r.add_argument("--commands", default=DEFAULT_COMMANDS)
    r.add_argument("--problems", nargs="*", default=None)
    r.add_argument("--studies", nargs="*", default=None)
    d = sub.add_parser("diff")
    d.add_argument("a")
    d.add_argument("b")
    args = ap.parse_args()
    if args.mode == "record":
        problems = args.problems or sorted(glob.glob("problems/*.json"))
        studies = (args.studies if args.studies is not None
                   else sorted(glob.glob("examples/*.study.json")))
        binary = os.path.abspath(args.binary)
        record(binary, args.out, args.commands.split(","), problems)
        record_studies(binary, args.out, studies)
        return 0
    return diff(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
