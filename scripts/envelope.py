# SPDX-License-Identifier: GPL-2.0-or-later
"""The envelope test (formulation §8) with the Table-1 parameters.
Every parameter (declared in vgcm.parameters): docs/parameters.md, or vgcm.config.defaults("envelope").

    yade -n -x scripts/envelope.py [model=flexible] [law=brittle] [seed=1] [OUT=out] [key=value ...]
    yade-batch scripts/tables/table1.txt scripts/envelope.py

Writes OUT/envelope.json (the fits, the peaks and every input), OUT/envelope.png, the unconfined
run as OUT/uniaxial.* (as scripts/uniaxial.py writes it) and OUT/envelope_p<p>MPa.csv and
_curve.png for each confined run."""

from vgcm import lab

lab.main("envelope")
