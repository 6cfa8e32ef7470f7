"""``lmp.numpy``: the extract calls returning numpy arrays, as ``lammps.numpy_wrapper``.

Per-atom properties (``extract_atom``) are views of dmp's memory, exactly as LAMMPS's are
views of its own: writing to them changes the atoms. Compute and fix results are arrays
holding a copy (writable, but writes do not reach dmp): dmp evaluates computes on demand and
keeps no buffer for them, where LAMMPS returns its compute's internal storage.
"""

import ctypes

import numpy as np

from .constants import (
    LAMMPS_AUTODETECT, LAMMPS_DOUBLE_2D, LAMMPS_INT_2D, LAMMPS_INT64_2D, LMP_SIZE_COLS,
    LMP_SIZE_ROWS, LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR,
    LMP_VAR_ATOM, LMP_VAR_EQUAL, LMP_VAR_VECTOR,
)

_NP = {0: np.int32, 1: np.int32, 2: np.float64, 3: np.float64, 4: np.int64, 5: np.int64}


def _copy(buf, rows=None, cols=0):
    a = np.frombuffer(bytearray(buf), dtype=np.float64)
    if cols:
        return a.reshape(rows if rows is not None else len(a) // cols, cols)
    return a


class numpy_wrapper:
    """numpy forms of a :class:`dmp.lammps` instance's extract calls."""

    def __init__(self, lmp):
        self.lmp = lmp

    def extract_atom(self, name, dtype=LAMMPS_AUTODETECT, nelem=LAMMPS_AUTODETECT,
                     dim=LAMMPS_AUTODETECT):
        """A per-atom property as a numpy view of dmp's storage: rows as
        ``extract_atom_size`` gives them (owned + ghost atoms for positions, owned for
        velocities), columns 3 for vectors; ``nelem``/``dim`` override the shape."""
        view = self.lmp._h().atom_view(name)
        if view is None:
            return None
        addr, kind, rows, cols = view
        if nelem != LAMMPS_AUTODETECT:
            rows = int(nelem)
        two_d = kind in (LAMMPS_INT_2D, LAMMPS_DOUBLE_2D, LAMMPS_INT64_2D)
        if dim != LAMMPS_AUTODETECT:
            cols = int(dim)
            two_d = cols > 1
        npt = _NP[kind]
        n = rows * (cols if two_d else 1)
        if n == 0:
            return np.empty((rows, cols) if two_d else rows, dtype=npt)
        raw = (ctypes.c_char * (n * np.dtype(npt).itemsize)).from_address(addr)
        a = np.frombuffer(raw, dtype=npt)
        return a.reshape(rows, cols) if two_d else a

    def extract_compute(self, cid, cstyle, ctype):
        """Compute data as numpy arrays (copies, see the module's note); scalars and sizes
        as numbers."""
        s = self.lmp._h()
        if cid not in s.available_ids("compute"):
            return None
        if cstyle == LMP_STYLE_GLOBAL and ctype == LMP_TYPE_VECTOR:
            if s.compute_shape(cid)[1] == 0:
                return None
            return _copy(s.compute_vector(cid))
        if cstyle == LMP_STYLE_ATOM and ctype in (LMP_TYPE_VECTOR, LMP_TYPE_ARRAY):
            cols = s.compute_shape(cid)[2]
            if cols is None or (cols == 0) != (ctype == LMP_TYPE_VECTOR):
                return None
            buf, cols = s.compute_peratom(cid)
            return _copy(buf, cols=cols)
        return self.lmp.extract_compute(cid, cstyle, ctype)

    def extract_fix(self, fid, fstyle, ftype, nrow=0, ncol=0):
        """Fix data: per-atom vectors as numpy arrays (copies), global values as numbers."""
        if fstyle == LMP_STYLE_ATOM and ftype == LMP_TYPE_VECTOR:
            s = self.lmp._h()
            if fid not in s.available_ids("fix"):
                return None
            b = s.fix_peratom(fid)
            return None if b is None else _copy(b)
        return self.lmp.extract_fix(fid, fstyle, ftype, nrow, ncol)

    def extract_variable(self, name, group=None, vartype=LMP_VAR_EQUAL):
        """A variable's value; atom- and vector-style ones as numpy arrays."""
        value = self.lmp.extract_variable(name, group, vartype)
        if vartype in (LMP_VAR_ATOM, LMP_VAR_VECTOR) and value is not None:
            return np.ctypeslib.as_array(value)
        return value

    def gather_atoms(self, name, dtype, count):
        """gather_atoms as a numpy array (ID order; shape (natoms, count) when count > 1)."""
        a = np.ctypeslib.as_array(self.lmp.gather_atoms(name, dtype, count))
        return a.reshape(-1, count) if count > 1 else a
