# SPDX-License-Identifier: GPL-2.0-or-later
# Installed as yade/vgcm.py: `from yade import vgcm` is the same module as `import vgcm`.
import sys

import vgcm as _vgcm

sys.modules[__name__] = _vgcm
