# SPDX-License-Identifier: GPL-2.0-or-later
"""Generate a specimen and write its picture, VTK and data file.

    yade -n -x scripts/specimen.py [shape=rectangle] [seed=1] [out=out/specimen] ...
    yade-batch table.txt scripts/specimen.py      # columns: any of the names below

Any `key=value` argument overrides a `vgcm.generate` parameter (the fields of
vgcm.GenerationParams; numbers are parsed); under yade-batch the same names come
from the parameter table.  Writes OUT.png, OUT.vtk and OUT.npz (out=OUT)."""

from vgcm import config, lab

try:
    params = config.specimen_parameters()
except ValueError as err:
    lab.refuse("specimen.py", err)
lab.write_specimen(params)
