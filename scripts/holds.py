# SPDX-License-Identifier: GPL-2.0-or-later
"""Hold tests of the uniaxial compression: the uniaxial test with control='bracket' (vgcm.brackets).  A
constant-rate base run, then holds at each strain of `levels` (or, with levels=(), levels chosen by
bisection): each is stable, failed or unclassified, and the quasi-static strength lies between the
relaxed load of the highest stable level and the lower of the lowest failed level's load and the base
peak.  Every uniaxial parameter applies (vgcm.config); `hold` is the older name of `hold_max`.

    yade -n -x scripts/holds.py levels=5.3e-3,5.4e-3 [hold_max=20000] [model=flexible] [OUT=out] [key=value ...]
    yade -n -x scripts/holds.py                                   # bisection to a 0.5 % bracket

Writes OUT/holds.json (the uniaxial figures of the base run, and `control`: the holds and the bracket),
OUT/holds.csv and the plots."""

from vgcm import lab

lab.main("holds")
