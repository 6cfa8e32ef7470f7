"""dmp driven from Python the way the ``lammps`` module drives LAMMPS.

Changing ``from lammps import lammps`` to ``from dmp import lammps`` is the only edit a
driver script needs::

    from dmp import lammps
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
    lmp.file("in.deck")
    lmp.command("run 100")
    print(lmp.get_thermo("pe"))
"""

from .constants import *  # noqa: F401,F403  (the lammps module exports them the same way)
from .core import lammps, DmpError, MPIAbortException  # noqa: F401

__version__ = 20250722
