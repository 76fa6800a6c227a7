# SPDX-License-Identifier: GPL-2.0-or-later
"""Studies made from finished batches of lab runs: the pages of docs/studies/ and docs/validation.md.  Not part of
the installed package: the scripts in studies/scripts/ put the repository root on sys.path and import the library as
`vgcm` (the installed one under yade, else py/).  The modules import neither YADE nor numpy, except `validation` and
`envelope_study` (numpy and scipy, through vgcm.macro), so the tables and the check run under a plain python3; a page
that quotes a Table-1 value (the trade-off pages) is written under YADE, where vgcm.TABLE1 reads the plugin.

    tradeoffs        the speed/accuracy knobs, their yade-batch tables and the analysis of a batch
    tradeoffs_page   the trade-off page of an analysis (docs/studies/tradeoffs-*.md; prose in templates/)
    tradeoffs_check  the recommended settings run as combined settings (docs/studies/tradeoffs-check.md)
    tables           the rate-convergence table of a quasi-static check (markdown)
    sweeps           the micro-parameter sweeps: E and nu against K_n, eta, nu_fe (PNG with matplotlib)
    envelope_study   the shape of a strength envelope from biaxial runs (docs/studies/envelope-convexity.md)
    validation       the model's results at the Table-1 parameters against the source's findings (docs/validation.md);
                     validation_data: the runs it reads and what is measured on them

The scripts (studies/scripts/, one per page or table): tradeoffs.py, tradeoffs_check.py, rate_table.py,
sweep_plots.py, envelope_study.py, validation.py."""
