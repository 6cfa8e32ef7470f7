"""Where the reference LAMMPS Python module and the dmp binary are, for the tests here."""
import glob
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
HERE = pathlib.Path(__file__).resolve().parent


def lammps_env(tmp_path):
    """Environment in which `import lammps` gets the pinned wheel's module (.lammps/), whose
    liblammps needs the wheel's libmpi on LD_LIBRARY_PATH. The venv is the one DMP_LMP's
    lmp lives in, else the repository's .lammps/."""
    root = REPO / ".lammps"
    if os.environ.get("DMP_LMP"):  # <venv>/bin/lmp, as scripts/test sets it
        root = pathlib.Path(os.environ["DMP_LMP"]).resolve().parents[1]
    pkgs = glob.glob(str(root / "lib" / "python3*" / "site-packages" / "lammps"))
    if not pkgs:
        pytest.fail(f"no lammps module under {root} (run scripts/install-lammps)")
    # only the lammps package on the path, not the rest of that venv's site-packages
    shim = tmp_path / "lammps-path"
    shim.mkdir(exist_ok=True)
    link = shim / "lammps"
    if not link.exists():
        link.symlink_to(pkgs[0], target_is_directory=True)
    env = dict(os.environ)
    env["PYTHONPATH"] = str(shim)
    env["LD_LIBRARY_PATH"] = os.pathsep.join(
        [str(root / "lib")] + [p for p in env.get("LD_LIBRARY_PATH", "").split(os.pathsep) if p])
    env["OMP_NUM_THREADS"] = "1"
    return env


def run_py(args, env=None, cwd=None, timeout=300):
    r = subprocess.run([sys.executable, *args], env=env, cwd=cwd, capture_output=True,
                       text=True, timeout=timeout)
    if r.returncode != 0:
        raise AssertionError(f"{args} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
    return r.stdout


def dmp_env():
    env = dict(os.environ)
    env["RAYON_NUM_THREADS"] = "1"
    return env


@pytest.fixture
def lmp_env(tmp_path):
    return lammps_env(tmp_path)
