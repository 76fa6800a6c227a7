# SPDX-License-Identifier: GPL-2.0-or-later
"""The prose of the study pages: markdown files with $name fields (string.Template), filled by the page writers."""

import string
from pathlib import Path


def fill(name, fields):
    """The template file `name` of this folder with its $fields substituted (a missing field raises KeyError)."""
    return string.Template((Path(__file__).parent / name).read_text(encoding="utf-8")).substitute(fields)
