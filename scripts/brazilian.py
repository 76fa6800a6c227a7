# SPDX-License-Identifier: GPL-2.0-or-later
"""The brazilian test (formulation §8) with the Table-1 parameters.
Every parameter (declared in vgcm.parameters): docs/parameters.md, or vgcm.config.defaults("brazilian").

    yade -n -x scripts/brazilian.py [model=flexible] [law=brittle] [seed=1] [OUT=out] [key=value ...]
    yade-batch scripts/tables/table1.txt scripts/brazilian.py

Writes OUT/brazilian.json (macro-properties and every input), OUT/brazilian.csv (the curves),
PNG plots and VTK files of the final state."""

from vgcm import lab

lab.main("brazilian")
