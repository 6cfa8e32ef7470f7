"""`dump vtk` read back with meshio (pinned in scripts/test-python): the .pvd collection's
times, and in every snapshot file the point count, the arrays (named by keyword or
dump_modify colname) and their values, against a `dump custom` of the same run."""
import base64
import os
import pathlib
import struct
import subprocess
import xml.etree.ElementTree as ET

import meshio
import numpy as np

from conftest import REPO, HERE, dmp_env

DECK = HERE / "vtk.in"
DT = 1.0e-4


def run(tmp_path, file):
    dmp_bin = os.environ.get("DMP_BIN", str(REPO / "target" / "release" / "dmp"))
    subprocess.run([dmp_bin, "-in", str(DECK), "-var", "file", file, "-log", "none",
                    "-screen", "none"], check=True, env=dmp_env(), cwd=tmp_path, timeout=300)


def text_dump(path):
    """{step: {id: row}} and the column names of a dump custom file."""
    snaps, lines = {}, open(path).read().split("\n")
    k = 0
    while k < len(lines):
        if lines[k] == "ITEM: TIMESTEP":
            step, n = int(lines[k + 1]), int(lines[k + 3])
            cols = lines[k + 8].split()[2:]
            rows = [list(map(float, l.split())) for l in lines[k + 9:k + 9 + n]]
            snaps[step] = {int(r[0]): dict(zip(cols, r)) for r in rows}
            k += 9 + n
        else:
            k += 1
    return snaps


def test_vtu_series_with_pvd(tmp_path):
    run(tmp_path, "flow.pvd")
    ref = text_dump(tmp_path / "text.dump")
    sets = ET.parse(tmp_path / "flow.pvd").getroot().find("Collection").findall("DataSet")
    assert [d.get("file") for d in sets] == [f"flow_{s}.vtu" for s in (0, 10, 20, 30)]
    times = [float(d.get("timestep")) for d in sets]
    assert np.allclose(times, [0.0, 10 * DT, 20 * DT, 30 * DT], rtol=1e-12, atol=0)
    for d, t in zip(sets, times):
        step = int(d.get("file")[5:-4])
        m = meshio.read(tmp_path / d.get("file"))
        assert m.points.shape == (30, 3)
        assert sorted(m.point_data) == ["density", "id", "type", "vx", "vy"]
        assert [c.type for c in m.cells] == ["vertex"] and len(m.cells[0].data) == 30
        assert m.field_data["TIME"][0] == t and m.field_data["CYCLE"][0] == step
        ids = m.point_data["id"].ravel().astype(int)
        assert sorted(ids) == list(range(1, 31))
        r = ref[step]
        for k, i in enumerate(ids):
            assert np.allclose(m.points[k], [r[i]["x"], r[i]["y"], r[i]["z"]], rtol=1e-15, atol=0)
            assert m.point_data["type"].ravel()[k] == r[i]["type"]
            for a, col in (("vx", "vx"), ("vy", "vy"), ("density", "c_rho")):
                assert np.isclose(m.point_data[a].ravel()[k], r[i][col], rtol=1e-15, atol=0)
    # the run moved the atoms: the snapshots differ
    assert not np.array_equal(meshio.read(tmp_path / "flow_0.vtu").points,
                              meshio.read(tmp_path / "flow_30.vtu").points)


def decode(arr, fmt):
    raw = base64.b64decode(arr.text.strip())
    (n,) = struct.unpack("<Q", raw[:8])
    return struct.unpack("<" + fmt * (n // struct.calcsize(fmt)), raw[8:8 + n])


def test_vtp_series_with_star(tmp_path):
    run(tmp_path, "out_*.vtp")
    sets = ET.parse(tmp_path / "out.pvd").getroot().find("Collection").findall("DataSet")
    assert [d.get("file") for d in sets] == [f"out_{s}.vtp" for s in (0, 10, 20, 30)]
    ref = text_dump(tmp_path / "text.dump")
    root = ET.parse(tmp_path / "out_20.vtp").getroot()
    assert root.get("type") == "PolyData"
    piece = root.find("PolyData/Piece")
    assert piece.get("NumberOfPoints") == "30" and piece.get("NumberOfVerts") == "30"
    names = {a.get("Name"): a for a in piece.find("PointData")}
    assert sorted(names) == ["density", "id", "type", "vx", "vy"]
    ids = decode(names["id"], "q")
    pts = decode(piece.find("Points/DataArray"), "d")
    for k, i in enumerate(ids):
        assert pts[3 * k:3 * k + 3] == (ref[20][i]["x"], ref[20][i]["y"], ref[20][i]["z"])
    assert decode(piece.find("Verts/DataArray[@Name='offsets']"), "q") == tuple(range(1, 31))


def test_study_writes_a_paraview_series(tmp_path):
    """`dmp study` writes paraview/ovito.pvd: the snapshots of ovito.dump as .vtu files
    (points, id, type, the velocity vector, the concentration), each at its time."""
    dmp_bin = os.environ.get("DMP_BIN", str(REPO / "target" / "release" / "dmp"))
    job = tmp_path / "job"
    subprocess.run([dmp_bin, "study", "miniusp2", "--quick", "--no-progress", "--out", str(job)],
                   check=True, env=dmp_env(), cwd=tmp_path, timeout=600,
                   stdout=subprocess.DEVNULL)
    ref = text_dump(job / "ovito.dump")
    assert len(ref) >= 2
    sets = ET.parse(job / "paraview" / "ovito.pvd").getroot().find("Collection").findall("DataSet")
    assert [d.get("file") for d in sets] == [f"ovito_{s}.vtu" for s in sorted(ref)]
    dt = 6.0e-5 * 4  # --quick: scale 4
    for d in sets:
        step = int(d.get("file")[6:-4])
        t = float(d.get("timestep"))
        assert np.isclose(t, step * dt, rtol=1e-12, atol=0)
        m = meshio.read(job / "paraview" / d.get("file"))
        r = ref[step]
        assert m.points.shape == (len(r), 3)
        assert sorted(m.point_data) == ["concentration", "id", "type", "velocity"]
        assert m.point_data["velocity"].shape == (len(r), 3)
        assert m.field_data["TIME"][0] == t and m.field_data["CYCLE"][0] == step
        ids = m.point_data["id"].ravel().astype(int)
        assert sorted(ids) == sorted(r)
        for k, i in enumerate(ids):
            a = r[i]
            assert list(m.points[k]) == [a["x"], a["y"], a["z"]]
            assert m.point_data["type"].ravel()[k] == a["type"]
            assert list(m.point_data["velocity"][k]) == [a["vx"], a["vy"], a["vz"]]
            assert m.point_data["concentration"].ravel()[k] == a["c_pa"]
