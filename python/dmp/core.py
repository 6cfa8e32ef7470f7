"""The ``lammps`` class of the ``lammps`` Python module (LAMMPS 22 Jul 2025), over dmp.

Same method names, signatures, defaults and return types as ``lammps.core.lammps``; each
method is one call into the Rust extension ``dmp._core``. Where LAMMPS hands back a ctypes
pointer into its own memory, so does this class for per-atom properties (``extract_atom``):
the pointer addresses dmp's arrays. Compute and fix data are computed on demand by dmp (no
stored buffer exists to point at), so ``extract_compute``/``extract_fix`` return ctypes
arrays holding a copy, indexable the same way (``v[i]``, ``a[i][j]``).
"""

import ctypes
from array import array
from ctypes import POINTER, c_double, c_int, c_int32, c_int64, c_size_t, cast

from . import _core
from .constants import (
    LAMMPS_AUTODETECT, LAMMPS_DOUBLE, LAMMPS_DOUBLE_2D, LAMMPS_INT, LAMMPS_INT_2D,
    LAMMPS_INT64, LAMMPS_INT64_2D, LAMMPS_STRING, LMP_SIZE_COLS, LMP_SIZE_ROWS,
    LMP_SIZE_VECTOR, LMP_STYLE_ATOM, LMP_STYLE_GLOBAL, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY,
    LMP_TYPE_SCALAR, LMP_TYPE_VECTOR, LMP_VAR_ATOM, LMP_VAR_EQUAL, LMP_VAR_STRING,
    LMP_VAR_VECTOR,
)

DmpError = _core.DmpError


class MPIAbortException(Exception):
    """Raised by LAMMPS for an error on one MPI rank; dmp runs one process, never raises it."""

    def __init__(self, message):
        super().__init__(message)
        self.message = message

    def __str__(self):
        return repr(self.message)


_CTYPE = {LAMMPS_INT: c_int32, LAMMPS_INT_2D: c_int32, LAMMPS_DOUBLE: c_double,
          LAMMPS_DOUBLE_2D: c_double, LAMMPS_INT64: c_int64, LAMMPS_INT64_2D: c_int64}


def _doubles(buf):
    """A ctypes double array holding a copy of native f64 bytes."""
    n = len(buf) // 8
    return (c_double * n).from_buffer_copy(buf) if n else (c_double * 0)()


def _rows(addr, nrows, ncols, ctype, keep=None):
    """A POINTER(POINTER(ctype)) over ``nrows`` rows of ``ncols`` contiguous elements from
    ``addr``, as LAMMPS's ``double **`` arrays are indexed (``a[i][j]``). The row-pointer
    table, and ``keep`` (the buffer when the data is a copy), live as long as the result."""
    stride = ncols * ctypes.sizeof(ctype)
    table = (c_size_t * max(nrows, 1))(*range(addr, addr + nrows * stride, stride))
    ptr = cast(table, POINTER(POINTER(ctype)))
    ptr._dmp_keep = (table, keep)
    return ptr


def _f64_bytes(data):
    """Native f64 bytes of a ctypes array, numpy array, or any sequence of numbers."""
    if isinstance(data, ctypes.Array) and data._type_ is c_double:
        return bytes(data)
    try:
        import numpy as np
        if isinstance(data, np.ndarray):
            return np.ascontiguousarray(data, dtype=np.float64).tobytes()
    except ImportError:
        pass
    return array("d", [float(x) for x in data]).tobytes()


class command_wrapper:
    """``lmp.cmd.fix("1 all nve")``: any attribute is a LAMMPS command; positional arguments
    are joined with spaces, keyword arguments become ``key value`` (booleans yes/no)."""

    def __init__(self, lmp):
        self.lmp = lmp

    def _word(self, x):
        if isinstance(x, bool):
            return "yes" if x else "no"
        return str(x)

    def __getattr__(self, name):
        def handler(*args, **kwargs):
            words = [name] + [self._word(a) for a in args]
            for k, v in kwargs.items():
                words += [k, self._word(v)]
            self.lmp.command(" ".join(words))
        return handler


class lammps:
    """One dmp instance, driven as ``lammps.lammps`` drives LAMMPS.

    :param name: the LAMMPS shared-library suffix; ignored (dmp is one library)
    :param cmdargs: command-line arguments (``-log``, ``-screen``, ``-var``, ``-echo``,
        ``-nocite``, ``-skiprun``), without the executable name
    :param ptr: a LAMMPS handle to wrap; dmp has none to wrap, so it must be None
    :param comm: an MPI communicator; dmp runs on one process, so it is ignored
    """

    def __init__(self, name='', cmdargs=None, ptr=None, comm=None):
        self.comm = comm
        self.opened = 0
        self._numpy = None
        self._cmd = None
        self._ipython = None
        self._s = None
        if ptr is not None:
            raise DmpError("dmp cannot wrap an existing LAMMPS instance (ptr must be None)")
        args = [str(a) for a in (cmdargs or [])]
        self._s = _core.Session(args)
        self.lmp = self._s
        self.opened = 1

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, ex_type, ex_value, ex_traceback):
        self.close()

    def _h(self):
        if self._s is None:
            raise DmpError("ERROR: the dmp instance was closed")
        return self._s

    @property
    def numpy(self):
        """numpy versions of the extract calls (see :class:`dmp.numpy_wrapper.numpy_wrapper`)."""
        if not self._numpy:
            from .numpy_wrapper import numpy_wrapper
            self._numpy = numpy_wrapper(self)
        return self._numpy

    @property
    def cmd(self):
        """Commands as methods: ``lmp.cmd.run(100)``."""
        if not self._cmd:
            self._cmd = command_wrapper(self)
        return self._cmd

    def close(self):
        """End the instance: flush dumps and the log, print the total wall time."""
        if self._s is not None:
            self._s.close()
        self._s = None
        self.lmp = None
        self.opened = 0

    def finalize(self):
        """As close(); dmp has no MPI or Kokkos environment to shut down."""
        self.close()

    def error(self, error_type, error_text):
        """Raise an error with ``error_text``, as ``lammps_error`` does."""
        raise DmpError("ERROR: " + (error_text or "(unknown error)"))

    def version(self):
        """The LAMMPS version dmp reproduces, as an integer (20250722)."""
        return _core.LAMMPS_VERSION

    def get_os_info(self):
        import platform
        return "dmp (LAMMPS 22 Jul 2025 semantics) on " + platform.platform()

    def get_mpi_comm(self):
        return None

    # ---------------------------------------------------------------- input

    def expand(self, line):
        """Substitute variables in ``line`` as the input reader would."""
        if not line:
            return None
        return self._h().expand(line)

    def file(self, path):
        """Run the commands of a file."""
        if not path:
            return
        self._h().file(path)

    def command(self, cmd):
        """Run one input command."""
        if not cmd:
            return
        self._h().command(cmd)

    def commands_list(self, cmdlist):
        """Run a list of commands (joined into one text, so ``&`` continues lines)."""
        cmds = [x for x in cmdlist if isinstance(x, str)]
        if cmds:
            self._h().commands_string("\n".join(cmds))

    def commands_string(self, multicmd):
        """Run a block of commands separated by newlines."""
        if isinstance(multicmd, bytes):
            multicmd = multicmd.decode()
        self._h().commands_string(multicmd)

    # ---------------------------------------------------------------- global state

    def get_natoms(self):
        return int(self._h().natoms())

    def extract_box(self):
        """(boxlo, boxhi, xy, yz, xz, periodicity, box_change)."""
        lo, hi, per = self._h().extract_box()
        return list(lo), list(hi), 0.0, 0.0, 0.0, list(per), 0

    def reset_box(self, boxlo, boxhi, xy, yz, xz):
        self._h().reset_box([float(x) for x in boxlo], [float(x) for x in boxhi],
                            [float(xy), float(yz), float(xz)])

    def get_thermo(self, name):
        """The current value of a thermo keyword (0.0 for a name that is none)."""
        if not name:
            return None
        return self._h().get_thermo(name)

    @property
    def last_thermo_step(self):
        """The step of the last thermo output, negative before any."""
        return self._h().last_thermo_step()

    def last_thermo(self):
        """{column: value} of the last thermo output, None before any."""
        t = self._h().last_thermo()
        if t is None:
            return None
        return {k: (int(v) if is_int else v) for k, v, is_int in t}

    def extract_setting(self, name):
        if not name:
            return None
        return int(self._h().extract_setting(name))

    def extract_global_datatype(self, name):
        if not name:
            return None
        return self._h().extract_global_datatype(name)

    def extract_global(self, name, dtype=LAMMPS_AUTODETECT):
        """A global property: number, list (boxlo, periodicity, …) or string; None if unknown."""
        if not name:
            return None
        if dtype == LAMMPS_AUTODETECT:
            dtype = self.extract_global_datatype(name)
        v = self._h().extract_global(name)
        if v is None or dtype not in (LAMMPS_INT, LAMMPS_INT64, LAMMPS_DOUBLE, LAMMPS_STRING):
            return None
        conv = {LAMMPS_INT: int, LAMMPS_INT64: int, LAMMPS_DOUBLE: float, LAMMPS_STRING: str}[dtype]
        if isinstance(v, list):
            return [conv(x) for x in v]
        return conv(v)

    def extract_pair_dimension(self, name):
        return None

    def extract_pair(self, name):
        return None

    # ---------------------------------------------------------------- per-atom data

    def map_atom(self, atomid):
        """The local index of the atom with ID ``atomid``, -1 if none."""
        view = self._h().atom_view("id")
        if view is None:
            return -1
        addr, _, _, _ = view
        nlocal = self.extract_setting("nlocal")
        ids = (c_int64 * nlocal).from_address(addr) if nlocal else []
        for i, t in enumerate(ids):
            if t == atomid:
                return i
        return -1

    def extract_atom_datatype(self, name):
        if not name:
            return None
        view = self._h().atom_view(name)
        return -1 if view is None else view[1]

    def extract_atom_size(self, name, dtype):
        """Rows (LMP_SIZE_ROWS) or columns (LMP_SIZE_COLS) of a per-atom property."""
        if not name:
            return None
        view = self._h().atom_view(name)
        if view is None:
            return -1
        _, kind, rows, cols = view
        if dtype == LMP_SIZE_COLS and kind in (LAMMPS_INT_2D, LAMMPS_DOUBLE_2D, LAMMPS_INT64_2D):
            return cols
        return rows

    def extract_atom(self, name, dtype=LAMMPS_AUTODETECT):
        """A ctypes pointer to dmp's own storage of a per-atom property (a view: writes go to
        dmp). Per-atom integers that LAMMPS keeps as 32-bit (``type``, ``id``) are 64-bit in
        dmp, and the pointer type says so. Valid until the atoms are re-sorted, added to,
        or removed (a run may do that), as in LAMMPS."""
        if not name:
            return None
        view = self._h().atom_view(name)
        if view is None:
            return None
        addr, kind, rows, cols = view
        ctype = _CTYPE[kind]
        if kind in (LAMMPS_INT_2D, LAMMPS_DOUBLE_2D, LAMMPS_INT64_2D):
            return _rows(addr, rows, cols, ctype)
        return cast(ctypes.c_void_p(addr), POINTER(ctype))

    # ---------------------------------------------------------------- computes, fixes

    def extract_compute(self, cid, cstyle, ctype):
        """Compute data: a float (scalar), an int (sizes), or a ctypes array holding a copy
        (vectors ``v[i]``, per-atom arrays ``a[i][j]``); None for unknown IDs or
        combinations the compute does not provide."""
        if not cid:
            return None
        s = self._h()
        if cid not in s.available_ids("compute"):
            return None
        has_scalar, nvec, cols = s.compute_shape(cid)
        if cstyle == LMP_STYLE_GLOBAL:
            if ctype == LMP_TYPE_SCALAR:
                return s.compute_scalar(cid) if has_scalar else None
            if ctype == LMP_TYPE_VECTOR:
                return _doubles(s.compute_vector(cid)) if nvec else None
            if ctype == LMP_SIZE_VECTOR:
                return nvec
            if ctype in (LMP_SIZE_ROWS, LMP_SIZE_COLS):
                return 0
            return None
        if cstyle == LMP_STYLE_ATOM:
            if cols is None:
                return None if ctype in (LMP_TYPE_VECTOR, LMP_TYPE_ARRAY) else 0
            if ctype == LMP_TYPE_VECTOR and cols == 0:
                return _doubles(s.compute_peratom(cid)[0])
            if ctype == LMP_TYPE_ARRAY and cols > 0:
                buf = _doubles(s.compute_peratom(cid)[0])
                nlocal = len(buf) // cols
                return _rows(ctypes.addressof(buf), nlocal, cols, c_double, keep=buf)
            if ctype == LMP_SIZE_COLS:
                return cols
            return None
        if cstyle == LMP_STYLE_LOCAL:
            return 0 if ctype in (LMP_TYPE_SCALAR, LMP_SIZE_VECTOR, LMP_SIZE_ROWS,
                                  LMP_SIZE_COLS) else None
        return None

    def extract_fix(self, fid, fstyle, ftype, nrow=0, ncol=0):
        """Fix data: global values one at a time (``nrow`` picks a vector element), per-atom
        vectors as a ctypes array holding a copy."""
        if not fid:
            return None
        s = self._h()
        if fid not in s.available_ids("fix"):
            return None
        if fstyle == LMP_STYLE_GLOBAL:
            if ftype == LMP_TYPE_SCALAR:
                return s.fix_global(fid, None)
            if ftype == LMP_TYPE_VECTOR:
                return s.fix_global(fid, int(nrow))
            if ftype == LMP_SIZE_VECTOR:
                return s.fix_vector_len(fid)
            if ftype in (LMP_SIZE_ROWS, LMP_SIZE_COLS):
                return 0
            return None
        if fstyle == LMP_STYLE_ATOM:
            if ftype == LMP_TYPE_VECTOR:
                b = s.fix_peratom(fid)
                return None if b is None else _doubles(b)
            if ftype == LMP_SIZE_COLS:
                return 0
            return None
        if fstyle == LMP_STYLE_LOCAL:
            return 0 if ftype in (LMP_TYPE_SCALAR, LMP_SIZE_VECTOR, LMP_SIZE_ROWS,
                                  LMP_SIZE_COLS) else None
        return None

    # ---------------------------------------------------------------- variables

    def extract_variable(self, name, group=None, vartype=None):
        """A variable's value: float (equal-style), ctypes double array (atom-style, one per
        owned atom, 0 outside ``group``; vector-style), or str (string-like styles). The
        group is used by atom-style variables only, as in LAMMPS."""
        if not name:
            return None
        s = self._h()
        if vartype is None:
            vartype = s.variable_datatype(name)
        if vartype not in (LMP_VAR_EQUAL, LMP_VAR_ATOM, LMP_VAR_VECTOR, LMP_VAR_STRING):
            return None
        v = s.extract_variable(name, group or None, vartype)
        if vartype in (LMP_VAR_ATOM, LMP_VAR_VECTOR) and v is not None:
            return (c_double * len(v))(*v)
        return v

    def clearstep_compute(self):
        return None

    def addstep_compute(self, nextstep):
        return None

    def addstep_compute_all(self, nextstep):
        return None

    def flush_buffers(self):
        """dmp flushes screen and log after every call."""
        return None

    def set_variable(self, name, value):
        """Set a string-style variable (deprecated in LAMMPS for set_string_variable); 0 on
        success, -1 when there is no such string-style variable."""
        return self.set_string_variable(name, value)

    def set_string_variable(self, name, value):
        if not name or not value:
            return -1
        return self._h().set_string_variable(name, str(value))

    def set_internal_variable(self, name, value):
        if not name:
            return -1
        return self._h().set_internal_variable(name, float(value))

    def eval(self, expr):
        """The value of an immediate-variable formula."""
        if not expr:
            return None
        return self._h().eval(expr)

    # ---------------------------------------------------------------- gather / scatter

    def gather_atoms(self, name, dtype, count):
        """``count`` values per atom ordered by atom ID, as a ctypes array of c_int (dtype 0)
        or c_double (dtype 1)."""
        if dtype not in (0, 1):
            return None
        buf = self._h().gather(name, int(count))
        if dtype == 1:
            return _doubles(buf)
        vals = array("d", buf)
        return (c_int * len(vals))(*[int(x) for x in vals])

    def gather_atoms_concat(self, name, dtype, count):
        """As gather_atoms (one process: the concatenation is the ID order)."""
        return self.gather_atoms(name, dtype, count)

    def gather_atoms_subset(self, name, dtype, count, ndata, ids):
        full = self.gather_atoms(name, dtype, count)
        if full is None:
            return None
        out = ((c_int if dtype == 0 else c_double) * (count * ndata))()
        for k in range(ndata):
            i = int(ids[k]) - 1
            for j in range(count):
                out[k * count + j] = full[i * count + j]
        return out

    def scatter_atoms(self, name, dtype, count, data):
        """Set ``count`` values per atom, in atom-ID order (as gather_atoms returns them)."""
        self._h().scatter(name, int(count), _f64_bytes(data))

    def scatter_atoms_subset(self, name, dtype, count, ndata, ids, data):
        full = array("d", self._h().gather(name, int(count)))
        vals = array("d", _f64_bytes(data))
        for k in range(ndata):
            i = int(ids[k]) - 1
            for j in range(count):
                full[i * count + j] = vals[k * count + j]
        self._h().scatter(name, int(count), full.tobytes())

    def gather(self, name, dtype, count):
        return self.gather_atoms(name, dtype, count)

    def gather_concat(self, name, dtype, count):
        return self.gather_atoms(name, dtype, count)

    def gather_subset(self, name, dtype, count, ndata, ids):
        return self.gather_atoms_subset(name, dtype, count, ndata, ids)

    def scatter(self, name, dtype, count, data):
        return self.scatter_atoms(name, dtype, count, data)

    def scatter_subset(self, name, dtype, count, ndata, ids, data):
        return self.scatter_atoms_subset(name, dtype, count, ndata, ids, data)

    def encode_image_flags(self, ix, iy, iz):
        return ((iz + 512) & 1023) << 20 | ((iy + 512) & 1023) << 10 | ((ix + 512) & 1023)

    def decode_image_flags(self, image):
        return [(image & 1023) - 512, ((image >> 10) & 1023) - 512, ((image >> 20) & 1023) - 512]

    # ---------------------------------------------------------------- features

    @property
    def has_mpi_support(self):
        return False

    @property
    def is_running(self):
        return False

    def set_show_error(self, flag):
        return None

    def force_timeout(self):
        return None

    @property
    def has_exceptions(self):
        return True

    @property
    def has_gzip_support(self):
        return True

    @property
    def has_png_support(self):
        return False

    @property
    def has_jpeg_support(self):
        return False

    @property
    def has_ffmpeg_support(self):
        return False

    @property
    def has_curl_support(self):
        return False

    @property
    def installed_packages(self):
        """The LAMMPS packages whose styles dmp implements (a subset of each)."""
        return ["MOLECULE", "SPH"]

    def has_package(self, name):
        return name in self.installed_packages

    @property
    def accelerator_config(self):
        return {}

    @property
    def has_gpu_device(self):
        return False

    def get_gpu_device_info(self):
        return ""

    def has_style(self, category, name):
        """Whether dmp has style ``name`` in ``category`` (pair, bond, fix, compute, atom,
        region, dump, command, integrate)."""
        return name in self.available_styles(category)

    def available_styles(self, category):
        return self._h().available_styles(category)

    def has_id(self, category, name):
        return name in self.available_ids(category)

    def available_ids(self, category):
        return self._h().available_ids(category)

    def available_plugins(self, category=None):
        return []
