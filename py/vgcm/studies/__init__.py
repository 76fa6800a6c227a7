# SPDX-License-Identifier: GPL-2.0-or-later
"""Studies made from finished batches of lab runs, without YADE, so the scripts that write their pages run under a
plain python3: standard library only, except `validation` (numpy and scipy, through vgcm.macro).

    tradeoffs        the speed/accuracy knobs, their yade-batch tables and the analysis of a batch
    tradeoffs_page   the trade-off page of an analysis (docs/studies/tradeoffs-*.md; prose in templates/)
    tradeoffs_check  the recommended settings run as combined settings (docs/studies/tradeoffs-check.md)
    tables           summary and rate-convergence tables of any batch (markdown)
    sweeps           the micro-parameter sweeps: E and nu against K_n, eta, nu_fe (PNG with matplotlib)
    validation       the model's results at the Table-1 parameters against the source's findings (docs/validation.md)"""
