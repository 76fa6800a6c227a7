# SPDX-License-Identifier: GPL-2.0-or-later
"""Write the reference page of the script parameters (docs/parameters.md) from vgcm.parameters.

    yade -n -x scripts/parameters_page.py [docs/parameters.md]

It runs under YADE: the defaults that are the plugin's attributes are read from it."""

import sys

from vgcm import parameters

path = sys.argv[1] if len(sys.argv) > 1 else "docs/parameters.md"
with open(path, "w") as f:
    f.write(parameters.page())
print(f"wrote {path}")
