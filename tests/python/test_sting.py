"""The Python module against the program: the same dictionaries as `sting COMMAND
PROBLEM --json -`, the errors as exceptions, threads, Ctrl-C, options.

Run by ctest (python_module) with PYTHONPATH=build/python and STING the program.
"""
import csv
import glob
import json
import os
import signal
import subprocess
import threading
import time

import pytest

import sting

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STING = os.environ["STING"]
PROBLEMS = sorted(glob.glob(os.path.join(ROOT, "problems", "*.json")))


def cli(args, cwd=ROOT):
    """The program's exit status and its --json - result (None when it wrote none)."""
    r = subprocess.run([STING, *args, "--json", "-"], cwd=cwd, capture_output=True, text=True)
    return r.returncode, (json.loads(r.stdout) if r.stdout.strip() else None), r.stderr


def untimed(result):
    """A result without its run times ("seconds"), which differ from run to run."""
    if isinstance(result, dict):
        return {k: untimed(v) for k, v in result.items() if k != "seconds"}
    if isinstance(result, list):
        return [untimed(v) for v in result]
    return result


def module(command, problem, **options):
    """The module's result, or the .result of the exception it raised, with its status."""
    try:
        return 0, sting.run(command, problem, **options)
    except (sting.CheckFailed, sting.NumericalError) as e:
        return 1, e.result
    except sting.InputError:
        return 2, None


CASES = [(os.path.basename(p), c) for p in PROBLEMS
         for c in ("check", "static", "influence", "modes", "divergence", "aeroelastic", "trim", "simulate")]


@pytest.mark.parametrize("name,command", CASES)
def test_every_shipped_problem_and_command_equals_the_program(name, command):
    path = os.path.join(ROOT, "problems", name)
    status, expected, _ = cli([command, path])
    got_status, got = module(command, path)
    assert got_status == status
    assert got == expected


def test_optimize_and_identify_equal_the_program():
    sizing = os.path.join(ROOT, "problems", "hirt_sizing.json")
    assert untimed(sting.optimize(sizing)) == untimed(cli(["optimize", sizing])[1])
    fit = os.path.join(ROOT, "problems", "tunnel_f_identify.json")
    assert untimed(sting.identify(fit, starts=2)) == untimed(cli(["identify", fit, "--starts", "2"])[1])


def test_options_are_the_flags_in_snake_case():
    steel = os.path.join(ROOT, "problems", "hirt_steel.json")
    composite = os.path.join(ROOT, "problems", "hirt_composite.json")
    assert sting.modes(steel, count=3, theory="euler-bernoulli", tolerance=1e-7) == \
        cli(["modes", steel, "--count", "3", "--theory", "euler-bernoulli", "--tolerance", "1e-7"])[1]
    assert sting.static(steel, cases=["condition 7"], stations=[10, "20 in"]) == \
        cli(["static", steel, "--case", "condition 7", "--stations", "10,20 in"])[1]
    assert sting.trim(composite, target_alpha=6, q="15 psi") == \
        cli(["trim", composite, "--target-alpha", "6", "--q", "15 psi"])[1]
    assert sting.divergence(composite, full=True, alpha_p=0.6) == \
        cli(["divergence", composite, "--full", "--alpha-p", "0.6"])[1]
    assert sting.run("static", steel) == sting.static(steel)


def test_unknown_options_raise_type_error_naming_them():
    steel = os.path.join(ROOT, "problems", "hirt_steel.json")
    with pytest.raises(TypeError, match="countt, thoery"):
        sting.modes(steel, countt=3, thoery="rayleigh")
    with pytest.raises(TypeError, match="json"):
        sting.static(steel, json="out.json")
    with pytest.raises(ValueError, match="unknown command"):
        sting.run("statics", steel)


def test_a_dict_problem_equals_its_file():
    for name in ("hirt_steel.json", "tunnel_f.json"):  # tunnel_f reads a CSV beside it
        path = os.path.join(ROOT, "problems", name)
        with open(path, encoding="utf-8") as f:
            problem = json.load(f)
        from_file = sting.modes(path)
        from_dict = sting.modes(problem, base_dir=os.path.join(ROOT, "problems"))
        # The hash is of the bytes read: the file's, or the dict's JSON text.
        assert from_dict["program"].pop("problem_sha256") != from_file["program"].pop("problem_sha256")
        assert from_dict == from_file


def test_errors_are_exceptions_with_the_program_s_message():
    steel = os.path.join(ROOT, "problems", "hirt_steel.json")
    with open(steel, encoding="utf-8") as f:
        problem = json.load(f)
    problem["sting"]["sections"][0]["r_hole"] = 5.0
    with pytest.raises(sting.InputError) as e:
        sting.static(problem, base_dir=ROOT)
    assert e.value.pointer == "/sting/sections/0/r_hole"
    assert e.value.file == os.path.join(ROOT, "<dict>")
    assert "is not smaller than r_start" in str(e.value)
    assert isinstance(e.value, sting.Error)
    with pytest.raises(sting.InputError) as missing:
        sting.check(os.path.join(ROOT, "problems", "no_such.json"))
    assert missing.value.file.endswith("no_such.json")
    # A failed check: the result is still there, as the program writes it.
    composite = os.path.join(ROOT, "problems", "hirt_composite.json")
    with pytest.raises(sting.CheckFailed) as failed:
        sting.trim(composite, target_alpha=8.2)
    assert "the stress exceeds the allowable" in str(failed.value)
    assert failed.value.result == cli(["trim", composite, "--target-alpha", "8.2"])[1]
    # A numerical failure (the step limit of the transient).
    with open(os.path.join(ROOT, "problems", "hirt_composite_n1.json"), encoding="utf-8") as f:
        stiff = json.load(f)
    stiff["simulation"]["damping"] = {"rayleigh": {"stiffness": 1e12}}
    stiff["simulation"]["max_steps"] = 3000
    with pytest.raises(sting.NumericalError, match="3000 steps"):
        sting.simulate(stiff, base_dir=os.path.join(ROOT, "problems"))
    with pytest.raises(sting.InputError, match="count"):
        sting.modes(steel, count="many")


def test_two_threads_give_what_one_gives():
    problems = [os.path.join(ROOT, "problems", n) for n in ("hirt_composite.json", "tunnel_f.json")]
    alone = [sting.simulate(p, t_end=0.3) for p in problems]
    together = [None, None]

    def work(i):
        together[i] = sting.simulate(problems[i], t_end=0.3)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert together == alone


def test_ctrl_c_raises_keyboard_interrupt_and_keeps_the_fit_so_far():
    fit = os.path.join(ROOT, "problems", "tunnel_f_identify.json")
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        sting.identify(fit, starts=8)
    timer.cancel()
    assert isinstance(e.value, sting.Interrupted)
    assert time.monotonic() - start < 10
    assert e.value.result["fit"]["interrupted"] is True
    # The next call runs in full.
    assert sting.check(fit)["program"]["name"] == "sting"


def test_ctrl_c_stops_an_optimisation_with_its_best_design():
    sizing = os.path.join(ROOT, "problems", "hirt_sizing_runtime.json")
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(sting.Interrupted) as e:
        sting.optimize(sizing, starts=51)
    timer.cancel()
    assert e.value.result["interrupted"] is True


def test_ctrl_c_stops_a_long_transient_at_once():
    composite = os.path.join(ROOT, "problems", "hirt_composite.json")
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(sting.Interrupted):
        sting.simulate(composite, t_end=5)  # about 8 s in full
    timer.cancel()
    assert time.monotonic() - start < 3.5


def test_simulate_history_is_the_csv():
    composite = os.path.join(ROOT, "problems", "hirt_composite.json")
    r = sting.simulate(composite, t_end=0.2, history=True)
    out = subprocess.run([STING, "simulate", composite, "--t-end", "0.2", "--csv", "-"], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    rows = list(csv.reader(out.splitlines()))
    header = rows[0]
    assert list(r["history"]) == header
    assert len(set(header)) == len(header)
    for i, name in enumerate(header):
        assert r["history"][name] == [float(row[i]) for row in rows[1:]]
    del r["history"]
    assert r == cli(["simulate", composite, "--t-end", "0.2"])[1]


def test_study_rows_are_the_results_table(tmp_path):
    study = os.path.join(ROOT, "examples", "fig4_materials.study.json")
    rows = sting.study(study, jobs=2)
    subprocess.run([STING, "study", study, "--out", str(tmp_path / "s"), "--quiet"], check=True)
    with open(tmp_path / "s" / "results.csv", newline="", encoding="utf-8") as f:
        table = list(csv.DictReader(f))
    assert len(rows) == len(table) == 40
    for row, line in zip(rows, table):
        assert str(row["case"]) == line["case"]
        assert row["/sting/sections/0/material"] == line["/sting/sections/0/material"]
        assert repr(row["modes.reference.frequencies_hz[0]"]) == line["modes.reference.frequencies_hz[0]"]
        assert str(row["feasible"]).lower() == line["feasible"]


def test_frame_is_a_dataframe_of_records():
    pd = pytest.importorskip("pandas")
    r = sting.static(os.path.join(ROOT, "problems", "hirt_steel.json"))
    f = sting.frame(r, "load_cases/0/stations")
    assert isinstance(f, pd.DataFrame)
    assert list(f["x"]) == [s["x"] for s in r["load_cases"][0]["stations"]]


def test_version_is_the_program_s():
    out = subprocess.run([STING, "--version"], capture_output=True, text=True, check=True).stdout.strip()
    assert out == f"sting {sting.__version__} ({sting.__commit__})"


def test_option_values_of_the_wrong_kind_are_type_errors():
    composite = os.path.join(ROOT, "problems", "hirt_composite.json")
    with pytest.raises(TypeError, match="flag"):
        sting.divergence(composite, full=0)
    with pytest.raises(TypeError, match="not a boolean"):
        sting.simulate(composite, plot=False)
    with pytest.raises(TypeError, match="base_dir"):
        sting.static(composite, base_dir=ROOT)
    assert sting.divergence(composite, full=False) == sting.divergence(composite)


def test_a_path_that_starts_with_a_dash_is_a_path(tmp_path):
    dashed = tmp_path / "-steel.json"
    with open(os.path.join(ROOT, "problems", "uniform_steel.json"), encoding="utf-8") as f:
        dashed.write_text(f.read(), encoding="utf-8")
    os.chdir(tmp_path)
    try:
        assert sting.static("-steel.json")["load_cases"] == sting.static(str(dashed))["load_cases"]
    finally:
        os.chdir(ROOT)


def test_input_that_is_not_utf8_is_still_an_input_error(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_bytes(b'{"units": "\xe9US", "sting": {"sections": []}}')
    with pytest.raises(sting.InputError) as e:
        sting.check(bad)
    assert e.value.file == str(bad)
    assert str(bad) in str(e.value)


def test_interrupt_stops_a_call_in_another_thread():
    fit = os.path.join(ROOT, "problems", "tunnel_f_identify.json")
    caught = []

    def work():
        try:
            sting.identify(fit, starts=8)
        except sting.Interrupted as e:
            caught.append(e.result)

    thread = threading.Thread(target=work)
    start = time.monotonic()
    thread.start()
    time.sleep(1.0)
    sting.interrupt()
    thread.join()
    assert time.monotonic() - start < 10
    assert caught and caught[0]["fit"]["interrupted"] is True


def test_an_interrupted_study_returns_its_finished_rows(tmp_path):
    study = os.path.join(ROOT, "examples", "q_rise.study.json")
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(sting.Interrupted) as e:
        sting.study(study, out=tmp_path / "q", jobs=1)
    timer.cancel()
    rows = e.value.result
    assert 0 < len(rows) < 13
    assert rows == sorted(rows, key=lambda r: r["case"])
    assert set(rows[0]) >= {"case", "/aerodynamics/flow/q/t_end", "simulate.theta_1.peak", "feasible", "status"}
    # --resume runs the rest.
    assert len(sting.study(study, out=tmp_path / "q", jobs=1, resume=True)) == 13



def test_an_exception_from_a_signal_handler_stops_the_call_and_is_raised():
    fit = os.path.join(ROOT, "problems", "tunnel_f_identify.json")

    def alarm(signum, frame):
        raise TimeoutError("the notebook's time limit")

    previous = signal.signal(signal.SIGALRM, alarm)
    try:
        signal.setitimer(signal.ITIMER_REAL, 1.0)
        start = time.monotonic()
        with pytest.raises(TimeoutError, match="time limit"):
            sting.identify(fit, starts=8)
        assert time.monotonic() - start < 10
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
