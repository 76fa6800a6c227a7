# SPDX-License-Identifier: GPL-2.0-or-later
"""The envelope test (formulation §8) with the Table-1 parameters; see vgcm.cli for every parameter.

    yade -n -x scripts/envelope.py [model=flexible] [law=brittle] [seed=1] [OUT=out] [key=value ...]
    yade-batch scripts/tables/table1.txt scripts/envelope.py

Writes OUT/envelope.json (macro-properties and every input), OUT/envelope.csv (the curves),
PNG plots and VTK files of the final state."""
from vgcm import lab

lab.main("envelope")
