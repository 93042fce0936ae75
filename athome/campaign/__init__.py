"""Scoring campaigns: many randomised trials of one task, run through an executor, summarised.

``athome eval`` (:mod:`athome.eval_cli`) is the command line; :func:`run_campaign` the API::

    from athome.campaign import CampaignConfig, run_campaign

    out = run_campaign(CampaignConfig(task="receptionist", rules="2025", trials=20, workers=2))
    out.summary["mean_share"]

Trial ``i`` of a campaign with ``--seed S`` is the trial of seed ``S + i``: ``athome run TASK
--scenario FILE --seed S+i`` reruns it alone (the simulator draws the trial from the seed, see
:mod:`sim_adapters.sim.randomise`).
"""

from athome.campaign.executors import BACKENDS, Executor, LocalExecutor, RayExecutor, executor
from athome.campaign.run import Campaign, CampaignConfig, run_campaign
from athome.campaign.summary import summarise
from athome.campaign.trial import TrialJob, run_job

__all__ = [
    "BACKENDS",
    "Campaign",
    "CampaignConfig",
    "Executor",
    "LocalExecutor",
    "RayExecutor",
    "TrialJob",
    "executor",
    "run_campaign",
    "run_job",
    "summarise",
]
