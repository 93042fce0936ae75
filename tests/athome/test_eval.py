"""``athome eval``: campaigns through both executors give the same trials, a campaign's trial
is the trial ``athome run --seed`` runs, crashes are counted, bad arguments exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from athome.campaign import CampaignConfig, LocalExecutor, TrialJob, run_campaign, summarise
from athome.testing import derive, first_divergence, load, run_trial, write_scenario
from executive.cli import main
from executive.registry import load_task
from executive.task import MAX_EXTRA_TIME_S

SHORT_LIMIT_S = 45.0  # the first guest (arriving at 15-25 s) is received; keeps trials short


@pytest.fixture(scope="module")
def short_apartment(tmp_path_factory) -> str:  # noqa: ANN001
    scenario = derive(load("apartment"), {"trial": {"time_limit_s": SHORT_LIMIT_S}})
    return str(write_scenario(scenario, tmp_path_factory.mktemp("eval") / "short.yaml"))


def load_trace_people(record_dir: Path) -> list[dict]:
    from executive.trace_reader import load_trace

    return load_trace(record_dir).arena["randomised"]["people"]


def _same(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in records]


@pytest.fixture(scope="module")
def local_campaign(short_apartment, tmp_path_factory):  # noqa: ANN001, ANN201
    out = tmp_path_factory.mktemp("eval_local")
    cfg = CampaignConfig(
        task="receptionist", rules="2025", scenario=short_apartment, trials=3, workers=2,
        seed=11, out=out, worst=1,
    )  # fmt: skip
    return run_campaign(cfg)


def test_local_and_ray_backends_give_identical_trials(local_campaign, short_apartment) -> None:  # noqa: ANN001
    ray_campaign = run_campaign(
        CampaignConfig(
            task="receptionist",
            rules="2025",
            scenario=short_apartment,
            trials=3,
            workers=1,
            seed=11,
            backend="ray",
        )  # fmt: skip
    )
    local = local_campaign
    assert [r["seed"] for r in local.records] == [11, 12, 13]
    assert _same(local.records) == _same(ray_campaign.records)
    assert local.summary["crashes"] == 0
    for key in ("mean_share", "p5_share", "min_share", "success_rate", "items"):
        assert local.summary[key] == ray_campaign.summary[key]
    # the scenario's limit holds (plus the one extra time the robot may ask for)
    assert all(r["sim_time_s"] <= SHORT_LIMIT_S + MAX_EXTRA_TIME_S + 1 for r in local.records)


def test_a_campaign_trial_is_what_athome_run_runs_with_its_seed(
    local_campaign,
    short_apartment,
    tmp_path,  # noqa: ANN001
) -> None:
    worst = local_campaign.summary["worst_seeds"][0]
    rerun_dir = local_campaign.config.out / "worst" / f"seed-{worst}"
    alone = run_trial(
        "receptionist", Path(short_apartment), seed=worst, rules="2025", record=tmp_path / "t"
    )
    record = next(r for r in local_campaign.records if r["seed"] == worst)
    assert alone.score == record["score"] and alone.items == record["items"]
    assert first_divergence(rerun_dir, alone.record_dir, header=False) is None
    assert local_campaign.summary["worst_reruns_identical"] is True
    drawn = alone.trace.arena["randomised"]["people"]
    assert drawn == load_trace_people(rerun_dir)  # the same draw, and it is not the file's
    assert [p["name"] for p in drawn[:3]] != ["Charlie", "Angel", "Robin"]


def test_report_files_and_json_figures(local_campaign) -> None:  # noqa: ANN001
    out = local_campaign.config.out
    for name in ("report.md", "report.html", "histogram.png", "items.png", "campaign.json"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0
    assert (
        out / "worst" / f"seed-{local_campaign.summary['worst_seeds'][0]}" / "topview.png"
    ).is_file()
    s = local_campaign.summary
    for key in ("task", "rules", "trials", "max_points", "attainable_points", "mean_share",
                "p5_share", "min_share", "success_rate", "crashes", "timeouts",
                "no_progress_stops", "items", "wall_s"):  # fmt: skip
        assert key in s
    assert s["attainable_points"] < s["max_points"]
    assert s["unattainable"]["open_door"] == "needs arm"  # no arm: the door bonus is out
    assert s["items"]["offer_seat"]["attempts"] == 3 * 2
    assert s["min_share"] <= s["p5_share"] <= s["mean_share"]


def test_a_trial_that_raises_is_a_counted_crash_and_the_others_go_on(short_apartment) -> None:  # noqa: ANN001
    good = TrialJob("receptionist", "2025", True, short_apartment, 3)
    bad = TrialJob("receptionist", "2025", True, short_apartment, 4, adapter="no_such_adapter")
    ex = LocalExecutor(2)
    try:
        records = dict(ex.run([good, bad]))
    finally:
        ex.close()
    assert records[1]["outcome"] == "CRASH" and "no_such_adapter" in records[1]["reason"]
    assert records[0]["outcome"] in ("SUCCESS", "FAILURE", "TIMEOUT")
    summary = summarise([records[0], records[1]], load_task("receptionist").score_sheet("2025"))
    assert summary["crashes"] == 1 and summary["trials"] == 2
    assert summary["min_share"] == 0.0


@pytest.mark.parametrize(
    "args, message",
    [
        (["--trials", "0"], "--trials must be between 1"),
        (["--trials", "two"], "invalid int value"),
        (["--trials", "2", "--workers", "0"], "--workers must be between 1"),
        (["--trials", "2", "--backend", "slurm"], "--backend must be one of local, ray"),
        (["--trials", "2", "--faults", "gremlins"], "unknown fault"),
        (["--trials", "2", "--rules", "1999"], "does not support rules '1999'"),
        (["--trials", "2", "--scenario", "/nonexistent/x.yaml"], "x.yaml"),
    ],
)
def test_bad_arguments_are_one_line_and_exit_2(args, message, capsys) -> None:  # noqa: ANN001
    try:
        code = main(["eval", "receptionist", *args])
    except SystemExit as exc:  # argparse's own checks (an int that is not one)
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_faults_reach_the_adapter_options_of_every_trial(monkeypatch) -> None:  # noqa: ANN001
    import executive.registry

    seen = []

    def factory(options):  # noqa: ANN001, ANN202
        seen.append(options)
        raise RuntimeError("stop here")

    monkeypatch.setattr(executive.registry, "load_adapter", lambda name: factory)
    from athome.campaign import run_job

    job = TrialJob("receptionist", "2025", True, None, 5, faults=("nav_failures", "laser_bursts"))
    record = run_job(job)
    assert record["outcome"] == "CRASH" and "stop here" in record["reason"]
    assert seen[0].faults == ("nav_failures", "laser_bursts") and seen[0].seed == 5
    assert seen[0].vocabulary is not None and not seen[0].as_written
