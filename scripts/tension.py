# SPDX-License-Identifier: GPL-2.0-or-later
"""The tension test (formulation §8) with the Table-1 parameters.
Every parameter (declared in vgcm.parameters): docs/parameters.md, or vgcm.config.defaults("tension").

    yade -n -x scripts/tension.py [model=flexible] [law=brittle] [seed=1] [OUT=out] [key=value ...]
    yade-batch scripts/tables/table1.txt scripts/tension.py

Writes OUT/tension.json (macro-properties and every input), OUT/tension.csv (the curves),
PNG plots and VTK files of the final state."""

from vgcm import lab

lab.main("tension")
