"""The symbolic constants of the ``lammps`` module (data types, styles, types, variable
kinds), with the same names and values, so ``from dmp import LMP_STYLE_GLOBAL`` works as
``from lammps import LMP_STYLE_GLOBAL`` does."""

LAMMPS_AUTODETECT = None
LAMMPS_NONE = -1
LAMMPS_INT = 0
LAMMPS_INT_2D = 1
LAMMPS_DOUBLE = 2
LAMMPS_DOUBLE_2D = 3
LAMMPS_INT64 = 4
LAMMPS_INT64_2D = 5
LAMMPS_STRING = 6

LMP_STYLE_GLOBAL = 0
LMP_STYLE_ATOM = 1
LMP_STYLE_LOCAL = 2

LMP_TYPE_SCALAR = 0
LMP_TYPE_VECTOR = 1
LMP_TYPE_ARRAY = 2
LMP_SIZE_VECTOR = 3
LMP_SIZE_ROWS = 4
LMP_SIZE_COLS = 5

LMP_ERROR_WARNING = 0
LMP_ERROR_ONE = 1
LMP_ERROR_ALL = 2
LMP_ERROR_WORLD = 4
LMP_ERROR_UNIVERSE = 8

LMP_VAR_EQUAL = 0
LMP_VAR_ATOM = 1
LMP_VAR_VECTOR = 2
LMP_VAR_STRING = 3

LMP_BUFSIZE = 1024
LMP_MAX_GROUP = 32


def get_ctypes_int(size):
    """The ctypes integer type of a LAMMPS integer of ``size`` bytes."""
    from ctypes import c_int, c_int32, c_int64

    return {4: c_int32, 8: c_int64}.get(size, c_int)
