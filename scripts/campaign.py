# SPDX-License-Identifier: GPL-2.0-or-later
"""Run a yade-batch table's lines as jobs on an executor (docs/campaigns.md).

    yade -n -x scripts/campaign.py scripts/tables/table1.txt [executor=local|slurm|batch|serial] [workers=N]
        [timeout=S] [work=runs/campaigns/table1] [retry_failed=True]
        [slurm=slurm.cfg] [cores=N] [memory=8GB] [walltime=04:00:00] [queue=NAME] [account=NAME] [jobs=N]

One line per finished job and a campaign line (done/failed/running, ETA); the journal
work/journal.jsonl makes a rerun resume (finished jobs are not run again).  Each job writes
its OUT as the table says; the table keeps working with yade-batch as it is."""

import os
import sys

from vgcm import executors

sys.exit(executors.campaign(sys.argv[1:], os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))
