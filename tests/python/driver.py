"""One driver script, run once with LAMMPS's `lammps` module and once with `dmp`: the only
difference is the import. Prints a JSON record of everything it extracts.

    python driver.py lammps|dmp DECK [LOG]
"""
import json
import sys

which, deck = sys.argv[1], sys.argv[2]
log = sys.argv[3] if len(sys.argv) > 3 else "none"
if which == "lammps":
    from lammps import lammps, LMP_STYLE_GLOBAL, LMP_STYLE_ATOM, LMP_TYPE_SCALAR, \
        LMP_TYPE_VECTOR, LMP_SIZE_VECTOR, LMP_VAR_EQUAL, LMP_VAR_ATOM
else:
    from dmp import lammps, LMP_STYLE_GLOBAL, LMP_STYLE_ATOM, LMP_TYPE_SCALAR, \
        LMP_TYPE_VECTOR, LMP_SIZE_VECTOR, LMP_VAR_EQUAL, LMP_VAR_ATOM
import numpy as np

rec = {}


def by_id(lmp, arr):
    """Owned atoms' rows of a per-atom numpy array, in atom-ID order."""
    n = lmp.extract_setting("nlocal")
    ids = lmp.numpy.extract_atom("id")[:n]
    return np.asarray(arr)[:n][np.argsort(ids)].tolist()


with lammps(cmdargs=["-log", log, "-screen", "none", "-var", "amp", "0.3"]) as lmp:
    lmp.file(deck)
    rec["natoms"] = lmp.get_natoms()
    rec["version"] = lmp.version()
    rec["box"] = list(lmp.extract_box())
    rec["dimension"] = lmp.extract_setting("dimension")
    rec["amp"] = lmp.extract_variable("amp")
    loop = []
    for k in range(10):
        lmp.command(f"variable fx equal {0.02 * k}")
        lmp.command("run 20")
        com = lmp.extract_compute("com", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)
        loop.append({
            "step": lmp.extract_global("ntimestep"),
            "pe": lmp.get_thermo("pe"),
            "ke": lmp.get_thermo("ke"),
            "thermo": lmp.last_thermo(),
            "com": [com[0], com[1], com[2]],
            "ncom": lmp.extract_compute("com", LMP_STYLE_GLOBAL, LMP_SIZE_VECTOR),
            "esph": lmp.extract_compute("esph", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR),
            "vmax": list(lmp.numpy.extract_compute("vmax", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)),
            # equal-style: LAMMPS ignores the group argument
            "xc": lmp.extract_variable("xc", "all", LMP_VAR_EQUAL),
            "xc_auto": lmp.extract_variable("xc"),
            "fx": lmp.extract_variable("fx"),
        })
    rec["loop"] = loop
    # per-atom data: atom-style variable over a group, numpy views, per-atom computes
    n = lmp.extract_setting("nlocal")
    xrel = lmp.numpy.extract_variable("xrel", "block", LMP_VAR_ATOM)
    rec["xrel"] = by_id(lmp, xrel)
    rec["x"] = by_id(lmp, lmp.numpy.extract_atom("x"))
    rec["v"] = by_id(lmp, lmp.numpy.extract_atom("v"))
    rec["rho"] = by_id(lmp, lmp.numpy.extract_atom("rho"))
    rec["type"] = by_id(lmp, lmp.numpy.extract_atom("type"))
    rec["c_rho"] = by_id(lmp, lmp.numpy.extract_compute("rho", LMP_STYLE_ATOM, LMP_TYPE_VECTOR))
    p = lmp.extract_atom("x")
    rec["x_ptr"] = [p[0][0], p[0][1], p[n - 1][2]]
    # gather / scatter round trip: nudge atom 1, push it back
    x = lmp.gather_atoms("x", 1, 3)
    rec["gather_x"] = list(x)
    rec["gather_type"] = list(lmp.gather_atoms("type", 0, 1))
    x[0] += 0.01
    lmp.scatter_atoms("x", 1, 3, x)
    rec["after_scatter"] = list(lmp.gather_atoms("x", 1, 3))[:3]
    # writes through the numpy view reach the atoms: halve every velocity, then run on
    v = lmp.numpy.extract_atom("v")
    v[:n] *= 0.5
    lmp.command("run 20")
    rec["after_view_write"] = lmp.last_thermo()
    # a failing command raises and the session goes on
    try:
        lmp.command("fix bad all nosuchstyle")
        rec["error"] = None
    except Exception as e:  # both modules raise Exception (or a subclass)
        rec["error"] = "nosuchstyle" in str(e)
    lmp.command("run 10")
    rec["after_error"] = lmp.last_thermo()
    rec["has_sph"] = lmp.has_style("pair", "sph/taitwater/morris")
print(json.dumps(rec))
