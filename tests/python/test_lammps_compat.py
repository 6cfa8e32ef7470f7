"""The same driver script run with LAMMPS's `lammps` module and with `dmp` extracts the same
numbers (<= 1e-10 relative); a session equals one deck; errors and Ctrl-C leave it usable."""
import inspect
import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import HERE, REPO, dmp_env, run_py

import dmp
from dmp import lammps

DECK = str(HERE / "bonded.in")
RTOL = 1e-10


def close(a, b, path="$"):
    """Assert two JSON records agree: same keys and types, floats to RTOL relative."""
    if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None:
        assert a == b, f"{path}: {a!r} != {b!r}"
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        assert type(a) is type(b), f"{path}: {type(a)} vs {type(b)}"
        assert math.isclose(a, b, rel_tol=RTOL, abs_tol=1e-13), f"{path}: {a!r} vs {b!r}"
    elif isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), f"{path}: keys {list(a)} vs {b}"
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths differ"
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    else:
        raise AssertionError(f"{path}: unexpected {type(a)}")


def test_driver_extracts_the_same_as_lammps(lmp_env, tmp_path):
    ref = json.loads(run_py([str(HERE / "driver.py"), "lammps", DECK], env=lmp_env, cwd=tmp_path))
    got = json.loads(run_py([str(HERE / "driver.py"), "dmp", DECK], env=dmp_env(), cwd=tmp_path))
    assert len(ref["loop"]) == 10 and ref["loop"][-1]["step"] == 200
    # the variable changed between runs did change the dynamics
    assert ref["loop"][-1]["fx"] == pytest.approx(0.18)
    assert ref["error"] is True
    close(ref, got)


def test_constants_and_signatures_match_lammps(lmp_env, tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text(
        "import inspect, json, lammps, lammps.constants as c\n"
        "names = [n for n in dir(c) if n.startswith(('LMP_', 'LAMMPS_'))]\n"
        "sig = {n: str(inspect.signature(getattr(lammps.lammps, n))) for n in dir(lammps.lammps)\n"
        "       if not n.startswith('_') and callable(getattr(lammps.lammps, n))}\n"
        "print(json.dumps({'const': {n: getattr(c, n) for n in names}, 'sig': sig}))\n")
    ref = json.loads(run_py([str(probe)], env=lmp_env))
    for name, value in ref["const"].items():
        assert getattr(dmp, name) == value, name
    needed = ["command", "commands_list", "commands_string", "file", "close", "finalize",
              "version", "get_natoms", "get_thermo", "last_thermo", "extract_setting",
              "extract_global", "extract_box", "reset_box", "extract_variable",
              "set_variable", "set_string_variable", "set_internal_variable", "eval",
              "extract_compute", "extract_fix", "extract_atom", "extract_atom_datatype",
              "extract_atom_size", "extract_global_datatype", "gather_atoms",
              "gather_atoms_subset", "scatter_atoms", "scatter_atoms_subset", "has_style",
              "available_styles", "has_id", "available_ids", "expand", "map_atom"]
    for name in needed:
        assert str(inspect.signature(getattr(lammps, name))) == ref["sig"][name], name
    assert str(inspect.signature(lammps.__init__)) == "(self, name='', cmdargs=None, ptr=None, comm=None)"


def thermo_lines(log):
    """The thermo blocks of a log: header through the last line before 'Loop time'."""
    out, on = [], False
    for line in open(log):
        if line.split()[:1] == ["Step"]:
            on = True
        elif line.startswith("Loop time"):
            on = False
        if on:
            out.append(line)
    return out


def test_session_equals_one_deck_byte_for_byte(tmp_path):
    runs = []
    for k in range(10):
        runs += [f"variable fx equal {0.02 * k}", "run 20"]
    os.chdir(tmp_path)
    with lammps(cmdargs=["-log", "py.log", "-screen", "none"]) as lmp:
        lmp.command("clear")
        lmp.file(DECK)
        for c in runs:
            lmp.command(c)
    deck = tmp_path / "one.in"
    deck.write_text(open(DECK).read() + "\n".join(runs) + "\n")
    dmp_bin = os.environ.get("DMP_BIN", str(REPO / "target" / "release" / "dmp"))
    subprocess.run([dmp_bin, "-in", str(deck), "-log", "deck.log", "-screen", "none"],
                   check=True, env=dmp_env(), cwd=tmp_path, timeout=300)
    a, b = thermo_lines(tmp_path / "py.log"), thermo_lines(tmp_path / "deck.log")
    assert len(a) == 10 * 4 and a == b


def test_errors_raise_with_location_and_the_session_goes_on(tmp_path):
    bad = tmp_path / "bad.in"
    bad.write_text("units lj\n\nfoo_command 1 2\n")
    with lammps(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        with pytest.raises(Exception) as e:
            lmp.file(str(bad))
        assert "foo_command" in str(e.value) and "bad.in:3" in str(e.value)
        assert isinstance(e.value, dmp.DmpError)
        with pytest.raises(Exception, match="nosuchstyle"):
            lmp.file(DECK)
            lmp.command("fix x all nosuchstyle")
        lmp.command("run 5")
        assert lmp.extract_global("ntimestep") == 5
        lmp.close()
        with pytest.raises(Exception, match="closed"):
            lmp.command("run 1")


def test_ctrl_c_interrupts_a_run_and_the_session_goes_on(tmp_path):
    script = tmp_path / "long.py"
    script.write_text(
        "import sys\nfrom dmp import lammps\n"
        "lmp = lammps(cmdargs=['-log', 'none', '-screen', 'none'])\n"
        f"lmp.file({DECK!r})\n"
        "print('ready', flush=True)\n"
        "try:\n    lmp.command('run 100000000')\n    print('finished')\n"
        "except KeyboardInterrupt as e:\n"
        "    step = lmp.extract_global('ntimestep')\n"
        "    lmp.command('run 3')\n"
        "    print('interrupted', step, lmp.extract_global('ntimestep') - step)\n")
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                         env=dmp_env(), cwd=tmp_path)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    words = out.split()
    assert words[0] == "interrupted" and int(words[1]) > 0 and words[2] == "3", out
