#!/usr/bin/env python3
"""Writes the per-style reference configurations: data files (data/*.data, seeded random-ish
positions, densities, energies, velocities) and one deck per configuration (<style>/<config>.in).
Run once from this folder (`python3 gen.py`); the outputs are committed, and
scripts/make-style-reference runs the decks on the real lmp into reference/styles/.
Every deck reads a data file from the current directory and writes `style.dump` (every step,
id type x y z vx vy vz fx fy fz rho drho esph desph, %.17g, sorted by id)."""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
H = 0.3  # kernel / cutoff length used everywhere


def sph_data(name, dim, n, ntypes, seed, bonds=False):
    rnd = random.Random(seed)
    zlo, zhi = ("0 1" if dim == 3 else "-0.01 0.01").split()
    atoms, vels = [], []
    for i in range(n):
        t = 1 + (i % ntypes)
        x = [rnd.uniform(0.1, 0.9), rnd.uniform(0.1, 0.9), rnd.uniform(0.1, 0.9) if dim == 3 else 0.0]
        rho = rnd.uniform(950, 1050)
        e = rnd.uniform(0.5, 2.0)
        v = [rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1) if dim == 3 else 0.0]
        atoms.append((i + 1, t, x, rho, e))
        vels.append((i + 1, v))
    blist = []
    if bonds:
        # each atom bonds to its nearest not-yet-bonded neighbour within 0.28 (at most 2 bonds each)
        deg = [0] * n
        for i in range(n):
            best = None
            for j in range(i + 1, n):
                d = math.dist(atoms[i][2], atoms[j][2])
                if d < 0.28 and deg[j] < 2 and (best is None or d < best[0]):
                    best = (d, j)
            if best and deg[i] < 2:
                j = best[1]
                deg[i] += 1
                deg[j] += 1
                blist.append((i + 1, j + 1))
    with open(os.path.join(HERE, "data", name), "w") as f:
        f.write("dmp per-style reference configuration %s (tests/decks/styles/gen.py)\n\n" % name)
        f.write("%d atoms\n%d atom types\n" % (n, ntypes))
        if bonds:
            f.write("%d bonds\n1 bond types\n" % len(blist))
        f.write("\n0 1 xlo xhi\n0 1 ylo yhi\n%s %s zlo zhi\n\nMasses\n\n" % (zlo, zhi))
        for t in range(1, ntypes + 1):
            f.write("%d %s\n" % (t, ["2.0", "1.5", "1.0"][t - 1]))
        if bonds:
            f.write("\nAtoms # hybrid\n\n")
            for (i, t, x, rho, e) in atoms:
                f.write("%d %d %.17g %.17g %.17g %.17g %.17g 1.0 1\n" % (i, t, x[0], x[1], x[2], rho, e))
        else:
            f.write("\nAtoms # sph\n\n")
            for (i, t, x, rho, e) in atoms:
                f.write("%d %d %.17g %.17g 1.0 %.17g %.17g %.17g\n" % (i, t, rho, e, x[0], x[1], x[2]))
        f.write("\nVelocities\n\n")
        for (i, v) in vels:
            f.write("%d %.17g %.17g %.17g\n" % (i, v[0], v[1], v[2]))
        if bonds:
            f.write("\nBonds\n\n")
            for k, (i, j) in enumerate(blist):
                f.write("%d 1 %d %d\n" % (k + 1, i, j))


FOOT = """compute         p all property/atom rho drho esph desph
dump            d all custom 1 style.dump id type x y z vx vy vz fx fy fz c_p[1] c_p[2] c_p[3] c_p[4]
dump_modify     d format float %.17g sort id
timestep        {dt}
run             {steps}
"""


def deck(style, config, what, dim, boundary, data, body, steps=10, dt=5e-4, atom_style="sph"):
    os.makedirs(os.path.join(HERE, style), exist_ok=True)
    text = "# per-style reference: %s, %s (tests/decks/styles/gen.py)\n" % (style, what)
    text += "units           si\ndimension       %d\natom_style      %s\nboundary        %s\n" % (
        dim, atom_style, boundary)
    text += "read_data       %s\n" % data
    text += body.strip() + "\n"
    if dim == 2:
        text += "fix             e2d all enforce2d\n"
    text += FOOT.format(dt=dt, steps=steps)
    with open(os.path.join(HERE, style, config + ".in"), "w") as f:
        f.write(text)


def main():
    os.makedirs(os.path.join(HERE, "data"), exist_ok=True)
    sph_data("sph2d.data", 2, 24, 2, 11)
    sph_data("sph3d.data", 3, 40, 2, 12)
    sph_data("sph2d_1type.data", 2, 20, 1, 13)
    sph_data("sph3d_1type.data", 3, 32, 1, 14)
    sph_data("lsm2d.data", 2, 24, 2, 15, bonds=True)
    sph_data("lsm3d.data", 3, 36, 2, 16, bonds=True)
    d2 = (2, "f f p", "sph2d.data")
    d3 = (3, "p p p", "sph3d.data")
    tait_types = """
pair_style      sph/taitwater
pair_coeff      1 1 1000.0 10.0 0.7 0.3
pair_coeff      2 2 990.0 12.0 0.5 0.3
pair_coeff      1 2 1000.0 11.0 0.6 0.3
"""
    # pair styles
    deck("sph_taitwater", "2d_types", "2D, two types with their own rho0/c0/alpha", *d2,
         tait_types + "fix             1 all sph")
    deck("sph_taitwater", "3d", "3D periodic, two types, one coefficient set", *d3, """
pair_style      sph/taitwater
pair_coeff      * * 1000.0 10.0 0.7 0.3
fix             1 all sph""")
    deck("sph_taitwater_morris", "2d_types", "2D, two types", *d2, """
pair_style      sph/taitwater/morris
pair_coeff      1 1 1000.0 10.0 0.7 0.3
pair_coeff      2 2 990.0 12.0 0.5 0.3
pair_coeff      1 2 1000.0 11.0 0.6 0.3
fix             1 all sph""")
    deck("sph_taitwater_morris", "3d", "3D periodic, two types", *d3, """
pair_style      sph/taitwater/morris
pair_coeff      * * 1000.0 10.0 0.7 0.3
fix             1 all sph""")
    deck("sph_rhosum", "2d_types", "2D, density summation every 2 steps alone", *d2, """
pair_style      sph/rhosum 2
pair_coeff      * * 0.3
fix             1 all sph""")
    deck("sph_rhosum", "3d_overlay_tait", "3D periodic, hybrid/overlay sph/rhosum 1 + sph/taitwater", *d3, """
pair_style      hybrid/overlay sph/rhosum 1 sph/taitwater
pair_coeff      * * sph/rhosum 0.3
pair_coeff      * * sph/taitwater 1000.0 10.0 0.7 0.3
fix             1 all sph""")
    deck("sph_rhosum", "3d_overlay_tait_fixed", "3D non-periodic, hybrid/overlay sph/rhosum 1 + sph/taitwater",
         3, "f f f", "sph3d.data", """
pair_style      hybrid/overlay sph/rhosum 1 sph/taitwater
pair_coeff      * * sph/rhosum 0.3
pair_coeff      * * sph/taitwater 1000.0 10.0 0.7 0.3
fix             1 all sph""")
    deck("sph_heatconduction", "2d_types", "2D, two types with their own diffusivity", *d2, """
pair_style      sph/heatconduction
pair_coeff      1 1 0.05 0.3
pair_coeff      2 2 0.1 0.3
pair_coeff      1 2 0.07 0.3
fix             1 all sph""")
    deck("sph_heatconduction", "3d", "3D periodic", *d3, """
pair_style      sph/heatconduction
pair_coeff      * * 0.05 0.3
fix             1 all sph""")
    deck("sph_idealgas", "2d", "2D, single type", 2, "f f p", "sph2d_1type.data", """
pair_style      sph/idealgas
pair_coeff      * * 0.7 0.3
fix             1 all sph""")
    deck("sph_idealgas", "3d", "3D periodic, single type", 3, "p p p", "sph3d_1type.data", """
pair_style      sph/idealgas
pair_coeff      * * 0.7 0.3
fix             1 all sph""")
    deck("soft", "2d_types", "2D, two types, per-pair A and cutoff, fix nve", *d2, """
pair_style      soft 0.3
pair_coeff      1 1 10.0
pair_coeff      2 2 20.0
pair_coeff      1 2 15.0 0.25
fix             1 all nve""")
    deck("soft", "3d", "3D periodic, fix nve", *d3, """
pair_style      soft 0.3
pair_coeff      * * 10.0
fix             1 all nve""")
    deck("hybrid_overlay", "2d_types", "2D, sph/taitwater everywhere + soft between types 1-2", *d2, """
pair_style      hybrid/overlay sph/taitwater soft 0.3
pair_coeff      * * sph/taitwater 1000.0 10.0 0.7 0.3
pair_coeff      1 2 soft 50.0
fix             1 all sph""")
    deck("hybrid_overlay", "3d", "3D periodic, sph/taitwater/morris + soft everywhere", *d3, """
pair_style      hybrid/overlay sph/taitwater/morris soft 0.3
pair_coeff      * * sph/taitwater/morris 1000.0 10.0 0.7 0.3
pair_coeff      * * soft 5.0
fix             1 all sph""")
    # bond style
    deck("bond_harmonic", "2d_lsm", "2D hybrid sph bond, harmonic bonds + sph/taitwater/morris, fix sph",
         2, "f f p", "lsm2d.data", """
bond_style      harmonic
bond_coeff      1 500.0 0.2
pair_style      sph/taitwater/morris
pair_coeff      * * 1000.0 10.0 0.7 0.3
fix             1 all sph""", atom_style="hybrid sph bond")
    deck("bond_harmonic", "3d_nve", "3D periodic hybrid sph bond, harmonic bonds only (pair zero), fix nve",
         3, "p p p", "lsm3d.data", """
bond_style      harmonic
bond_coeff      1 800.0 0.15
pair_style      zero 0.3
pair_coeff      * *
fix             1 all nve""", atom_style="hybrid sph bond")
    # integrating fixes (fix sph runs in every deck above; these mix it with the others)
    morris = """
pair_style      sph/taitwater/morris
pair_coeff      * * 1000.0 10.0 0.7 0.3
group           one type 1
group           two type 2
"""
    deck("fix_sph", "2d_monaghan", "2D, fix sph on all, sph/taitwater, 10 steps of dt 1e-3", *d2,
         tait_types + "fix             1 all sph", dt=1e-3)
    deck("fix_sph_stationary", "2d", "2D, type 2 stationary (vest stays 0), type 1 fix sph", *d2,
         morris + "fix             1 one sph\nfix             2 two sph/stationary")
    deck("fix_sph_stationary", "3d", "3D, type 2 stationary, type 1 fix sph", *d3,
         morris + "fix             1 one sph\nfix             2 two sph/stationary")
    deck("fix_nve", "2d", "2D, type 2 fix nve (moves, vest 0), type 1 fix sph", *d2,
         morris + "fix             1 one sph\nfix             2 two nve")
    deck("fix_move", "2d_linear", "2D, type 2 fix move linear (y free: NVE), type 1 fix sph", *d2,
         morris + "fix             1 one sph\nfix             2 two move linear 0.5 NULL 0.0 units box")
    deck("fix_move", "2d_wiggle", "2D, type 2 fix move wiggle", *d2,
         morris + "fix             1 one sph\nfix             2 two move wiggle 0.01 0.02 0.0 0.004 units box")
    deck("fix_move", "3d_rotate", "3D, type 2 fix move rotate about an axis through the box centre", *d3,
         morris + "fix             1 one sph\nfix             2 two move rotate 0.5 0.5 0.5 0.3 0.4 1.0 0.02 units box")
    deck("fix_rigid", "2d_single", "2D, type 2 one rigid body (z torque only), type 1 fix sph", *d2,
         morris + "fix             1 one sph\nfix             2 two rigid single force * on on off torque * off off on")
    deck("fix_rigid", "3d_single", "3D, type 2 one rigid body, type 1 fix sph", *d3,
         morris + "fix             1 one sph\nfix             2 two rigid single")


if __name__ == "__main__":
    main()
