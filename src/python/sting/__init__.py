"""sting: design and analysis of wind-tunnel stings, from Python.

    import sting
    r = sting.static("problems/hirt_steel.json", cases=["condition 7"])
    r["load_cases"][0]["tip"]["deflection"]
    sting.frame(r, "load_cases/0/stations")      # a pandas DataFrame

Every analysis command of the program runs in this process, through the
program's own command line and code: `sting.run(command, problem,
**options)` returns the dictionary that `sting COMMAND PROBLEM --json -`
prints, the options being the command's flags in snake_case (`--target-alpha
8` is `target_alpha=8`, `--case A --case B` is `cases=["A", "B"]`, a flag is
`full=True`). Nothing is printed unless `progress=True`.

Errors: bad input raises InputError (with .file and .pointer); a numerical
failure NumericalError; a requested check that failed (a stress past the
allowable in trim, no feasible design in optimize, ...) CheckFailed, whose
.result is the dictionary the program still writes; Ctrl-C during a long
call Interrupted, a KeyboardInterrupt with .result. All but Interrupted
derive from sting.Error.
"""
import contextlib
import csv
import json
import os
import tempfile

from . import _sting

__all__ = ["run", "study", "frame", "Error", "InputError", "NumericalError", "CheckFailed",
           "Interrupted", "COMMANDS", "__version__", "__commit__"] 

__version__ = _sting.version
__commit__ = _sting.commit

# The commands that analyse one input file (study has its own function).
COMMANDS = ("check", "static", "influence", "modes", "divergence", "aeroelastic", "trim", "simulate",
            "optimize", "identify", "weibull")


class Error(Exception):
    """A run of sting that did not give its result. str() is the program's message."""

    def __init__(self, message, messages=""):
        super().__init__(message)
        self.message = message
        self.messages = messages  # the notes and warnings the program would have printed


class InputError(Error):
    """Bad input: the file and the JSON pointer of the value at fault ("" when none)."""

    def __init__(self, message, file="", pointer="", messages=""):
        super().__init__(message, messages)
        self.file = file
        self.pointer = pointer


class NumericalError(Error):
    """The numbers could not be computed (.result: what was written, or None)."""

    def __init__(self, message, result=None, messages=""):
        super().__init__(message, messages)
        self.result = result


class CheckFailed(Error):
    """A check the command makes failed; .result is the full result all the same."""

    def __init__(self, message, result=None, messages=""):
        super().__init__(message, messages)
        self.result = result


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a call; .result holds what the run kept (or None)."""

    def __init__(self, message="interrupted", result=None):
        super().__init__(message)
        self.result = result


_options_cache = {}


def _options(command):
    if command not in _options_cache:
        _options_cache[command] = {name: (flag, repeatable) for name, flag, repeatable in _sting.options(command)}
    return _options_cache[command]


def _text(key, value):
    if isinstance(value, bool):
        raise TypeError(f"{key}={value!r}: a value is expected, not a boolean")
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return str(value)


def _decode(raw):
    """The program's text: UTF-8, with what is not (echoed input) replaced."""
    return raw.decode("utf-8", "replace")


def _arguments(command, options):
    """The command line for keyword options; TypeError names the unknown ones."""
    known = _options(command)
    args, unknown = [], []
    for key, value in options.items():
        name = "--" + key.replace("_", "-")
        if name not in known and key.endswith("s") and known.get(name[:-1], (False, False))[1]:
            name = name[:-1]  # cases=[...] for --case NAME ...
        if name not in known or name == "--json":
            unknown.append(key)
            continue
        flag, repeatable = known[name]
        if value is None:
            continue
        if flag:
            if not isinstance(value, bool):
                raise TypeError(f"{key}={value!r}: {key} is a flag, True or False")
            if value:
                args.append(name)
        elif isinstance(value, (list, tuple)):
            if repeatable:
                for item in value:
                    args += [name, _text(key, item)]
            else:
                args += [name, ",".join(_text(key, item) for item in value)]
        else:
            args += [name, _text(key, value)]
    if unknown:
        valid = ", ".join(sorted(n[2:].replace("-", "_") for n in known if n != "--json"))
        raise TypeError(f"sting.{command}() got unknown option(s) {', '.join(sorted(unknown))} "
                        f"(valid: {valid})")
    return args


def _call(args, progress, in_memory=None):
    """Runs a command line (paths as the file system's bytes) in the module."""
    return _sting.run([os.fsencode(a) for a in args], progress, in_memory)


def _outcome(out, command, interrupted_result=None):
    """The result dict of a run, or the exception that its outcome means."""
    text = _decode(out["stdout"])
    result = json.loads(text) if text.strip() else interrupted_result
    reason, messages = _decode(out["reason"]), _decode(out["messages"])
    if out["interrupted"]:
        raise Interrupted(reason or "interrupted", result)
    kind = out["kind"]
    if kind in ("input", "usage"):
        raise InputError(reason, os.fsdecode(out["file"]), _decode(out["pointer"]), messages)
    if kind == "numerical":
        raise NumericalError(reason, None, messages)
    if kind:
        raise RuntimeError(f"sting {command}: internal error: {reason}")
    failure = out["failure"]
    if failure == "check":
        raise CheckFailed(reason, result, messages)
    if failure == "numerical":
        raise NumericalError(reason, result, messages)
    if failure == "interrupted":
        raise Interrupted(reason, result)
    return result


def _read_history(path):
    """A simulate CSV as a dict of columns (header: list of floats)."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [float(row[i]) for row in body] for i, name in enumerate(header)}


def run(command, problem, *, base_dir=None, progress=False, history=False, **options):
    """Runs `sting COMMAND PROBLEM --json -` in this process; returns its result as a dict.

    problem: a path (str or os.PathLike) or a dict, a problem held in memory whose
    relative paths (material library, traces) resolve against base_dir (default the
    working folder). options: the command's flags in snake_case. progress: print the
    program's notes and warnings, and the progress line of a long command (simulate,
    optimize, identify) on standard error. history (simulate): add the time history, the
    columns of the CSV, as result["history"].
    """
    if command not in COMMANDS:
        raise ValueError(f"unknown command {command!r} (commands: {', '.join(COMMANDS)}; "
                         f"a study runs with sting.study)")
    if history and command != "simulate":
        raise TypeError("history=True applies to simulate")
    if history and options.get("csv") is not None:
        raise TypeError("history=True reads the time history itself: give it or csv=, not both")
    if base_dir is not None and not isinstance(problem, dict):
        raise TypeError("base_dir= applies to a problem given as a dict (a file's paths resolve "
                        "against its own folder)")
    in_memory = None
    if isinstance(problem, dict) and command == "weibull":
        raise TypeError("sting.weibull() reads a CSV file of strengths: give its path")
    if isinstance(problem, dict):
        path = os.path.join(os.path.abspath(base_dir or os.getcwd()), "<dict>")
        in_memory = (os.fsencode(path), json.dumps(problem))
    else:
        path = os.fspath(problem)
    # The input after "--": a path that starts with "-" is not an option.
    args = [command, "--json", "-"] + _arguments(command, options)
    if progress and "--progress" in _options(command):
        args.append("--progress")  # the long commands' progress line on stderr
    with tempfile.TemporaryDirectory(prefix="sting-") if history else contextlib.nullcontext() as work:
        if history:
            csv_path = os.path.join(work, "history.csv")
            args += ["--csv", csv_path]
        result = _outcome(_call(args + ["--", path], progress, in_memory), command)
        if history:
            result["history"] = _read_history(csv_path)
    return result


def _shortcut(command):
    def call(problem, **options):
        return run(command, problem, **options)
    call.__name__ = command
    call.__doc__ = f"sting.run({command!r}, problem, **options): `sting {command}` in this process."
    return call


for _command in COMMANDS:
    globals()[_command] = _shortcut(_command)
    __all__.append(_command)


def interrupt():
    """Stops every call running, as Ctrl-C does: for a call made from a thread other
    than the main one, which sees no signal (it raises sting.Interrupted)."""
    _sting.interrupt()


def _study_rows(folder):
    """The finished cases of a study folder (cases.jsonl), in case order."""
    rows = []
    jsonl = os.path.join(folder, "cases.jsonl")
    if not os.path.exists(jsonl):
        return rows
    with open(os.path.join(folder, "study.json"), encoding="utf-8") as f:
        definition = json.load(f)["definition"]
    factors = [f["pointer"] for f in definition.get("factors", [])]
    responses = list(definition.get("responses", []))
    with open(jsonl, encoding="utf-8") as f:
        for line in f:
            if not line.strip():
                continue
            case = json.loads(line)
            row = {"case": case["case"]}
            row.update(zip(factors, case["factors"]))
            row.update(zip(responses, case.get("responses") or [None] * len(responses)))
            row["feasible"] = case.get("feasible")
            row["status"] = case.get("status")
            rows.append(row)
    rows.sort(key=lambda r: r["case"])
    return rows


def study(study_file, out=None, jobs=0, resume=False, progress=False):
    """Runs `sting study STUDY --out OUT`; returns its rows, one dict per case in order.

    Each row holds "case", every factor by its JSON pointer, every response by its name,
    "feasible" and "status": each factor's level as the study gives it (results.csv
    holds a level with a unit as a number in the factor's unit), the responses typed
    (numbers, null for a response a case did not give). out: the study folder (default a
    temporary one, removed afterwards); jobs: cases in parallel (0: every core).
    """
    path = os.fspath(study_file)
    with (contextlib.nullcontext() if out else tempfile.TemporaryDirectory(prefix="sting-study-")) as work:
        folder = os.fspath(out) if out else os.path.join(work, "study")
        args = ["study", "--out", folder, "--jobs", str(jobs or 0)]
        if resume:
            args.append("--resume")
        args.append("--progress" if progress else "--quiet")
        out_ = _call(args + ["--", path], progress)
        if out_["interrupted"] or out_["failure"] == "interrupted":
            # The finished cases are the result; in a temporary folder they go
            # with it (give out= to resume).
            rows = _study_rows(folder)
            where = folder if out else "the temporary folder, now removed (give out= to resume)"
            raise Interrupted(f"interrupted: {len(rows)} cases done, in {where}", rows)
        _outcome(out_, "study")
        return _study_rows(folder)


def frame(result, path):
    """A pandas DataFrame of the list of records (or dict of columns) at `path` in a result.

    path: keys and indices separated by "/", e.g. "load_cases/0/stations", "history".
    """
    import pandas as pd

    node = result
    for token in [t for t in path.split("/") if t]:
        node = node[int(token)] if isinstance(node, list) else node[token]
    return pd.DataFrame(node)
