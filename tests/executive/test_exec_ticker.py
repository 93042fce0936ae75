"""TreeTicker: the O(visited) change detection must match a full-tree comparison."""

from __future__ import annotations

import json
import random
from pathlib import Path

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import ParallelPolicy, Status

from executive.idioms import fallback_with_recovery, retry, selector, sequence
from executive.runner import Outcome, RunConfig, Runner, TreeTicker
from executive.skill import ExecutionResult
from executive.task import TaskContext
from executive.trace import TRACE_FILE
from executive.trace_reader import load_trace
from tests.executive.fakes import FakeRobot, FakeSession, Idle, SucceedAfter, bound_ctx, task


class Coin(Idle):
    """Each run lasts 0-3 ticks and then succeeds or fails at random."""

    def __init__(self, ctx: TaskContext, name: str, rng: random.Random) -> None:
        super().__init__(ctx, name)
        self.rng = rng
        self._left = 0
        self._ok = True

    def start(self) -> None:
        super().start()
        self._left = self.rng.choice([0, 0, 1, 3])
        self._ok = self.rng.random() < 0.6

    def step(self) -> ExecutionResult | None:
        if self._left > 0:
            self._left -= 1
            return None
        return ExecutionResult.success() if self._ok else ExecutionResult.failure("heads")


class Switch(py_trees.behaviour.Behaviour):
    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.on = False

    def update(self) -> Status:
        return Status.SUCCESS if self.on else Status.FAILURE


def build(ctx: TaskContext, rng: random.Random) -> tuple[Behaviour, list[Switch]]:
    def coin(name: str) -> Coin:
        return Coin(ctx, name, rng)

    guard1, guard2 = Switch("Guard 1"), Switch("Guard 2")
    main = sequence(
        "Main",
        coin("A"),
        retry(sequence("Pair", coin("B"), coin("C")), 3),
        py_trees.composites.Parallel(
            "Together", policy=ParallelPolicy.SuccessOnAll(), children=[coin("D"), coin("E")]
        ),
        fallback_with_recovery(coin("F"), coin("G")),
        selector("Options", coin("H"), coin("I"), memory=True),
        sequence("Checks", coin("J"), coin("K"), memory=False),
        selector(
            "Fallbacks",
            sequence("Try", coin("L"), coin("M"), memory=False),
            py_trees.decorators.Inverter("Not N", coin("N")),
            py_trees.composites.Parallel(
                "Race", policy=ParallelPolicy.SuccessOnOne(), children=[coin("O"), coin("P")]
            ),
            memory=False,
        ),
    )
    root = py_trees.composites.Selector(
        "Root",
        memory=False,
        children=[
            sequence("Emergency", guard1, coin("X"), memory=False),
            selector("Other", sequence("Urgent", guard2, coin("Y")), memory=False),
            py_trees.decorators.Repeat("Forever", main, num_success=-1),
        ],
    )
    return root, [guard1, guard2]


def full_statuses(root: Behaviour) -> dict[Behaviour, Status]:
    return {n: n.status for n in root.iterate()}


def test_changes_match_a_full_comparison() -> None:
    for seed in range(12):
        rng = random.Random(seed)
        robot = FakeRobot()
        root, guards = build(bound_ctx(robot), rng)
        tree = py_trees.trees.BehaviourTree(root)
        tree.setup()
        ticker = TreeTicker(tree)
        before = full_statuses(root)
        total = 0
        for _ in range(400):
            for g in guards:
                if rng.random() < 0.05:
                    g.on = not g.on
            changed = ticker.tick()
            after = full_statuses(root)
            expected = {n for n in after if after[n] is not before[n]}
            assert len(changed) == len(set(changed)), "a node is reported twice"
            assert set(changed) == expected, f"seed {seed}"
            total += len(changed)
            before = after
            robot.clock.advance(0.1)
        assert total > 400  # the tree really did change a lot
        assert not ticker.structure_changed


def test_ids_are_depth_first_and_stable_when_the_tree_grows() -> None:
    ctx = bound_ctx(FakeRobot())
    a, b = Idle(ctx, "a"), Idle(ctx, "b")
    inner = sequence("inner", b)
    root = py_trees.composites.Parallel(
        "root", policy=ParallelPolicy.SuccessOnAll(), children=[a, inner]
    )
    tree = py_trees.trees.BehaviourTree(root)
    ticker = TreeTicker(tree)
    first = ticker.snapshot()
    assert [(n.id, n.name, n.parent) for n in first] == [
        (0, "root", None), (1, "a", 0), (2, "inner", 0), (3, "b", 2),
    ]  # fmt: skip
    assert {(n.type) for n in first} == {"Parallel", "Idle", "Sequence"}
    ticker.tick()
    assert not ticker.structure_changed
    c = Idle(ctx, "c")
    root.insert_child(c, 1)  # the parallel ticks it next time
    root.remove_child(a)
    changed = ticker.tick()
    assert ticker.structure_changed and c in changed
    second = ticker.snapshot()
    assert [(n.id, n.name, n.parent) for n in second] == [
        (0, "root", None), (4, "c", 0), (2, "inner", 0), (3, "b", 2),
    ]  # fmt: skip
    assert (4, "R") in ticker.changes(changed)
    assert all(nid != 1 for nid, *_ in ticker.changes(changed + [a]))  # removed: not reported


def test_runner_writes_a_new_tree_record_when_the_structure_changes(tmp_path: Path) -> None:
    class Grow(Idle):
        """Adds a sibling to its parent after 0.3 s, then succeeds."""

        def step(self) -> ExecutionResult | None:
            if self.elapsed_s >= 0.3:
                assert self.parent is not None
                self.parent.add_child(SucceedAfter(self.ctx, 0.2, "Added"))
                return ExecutionResult.success("grew")
            return None

    robot = FakeRobot()
    session = FakeSession(robot)
    t = task(lambda ctx: sequence("Root", Grow(ctx, "Grow")))
    result = Runner(
        t, session, rules="2026", seed=0, scenario="s", config=RunConfig(record_dir=tmp_path)
    ).run()
    assert result.outcome is Outcome.SUCCESS
    recs = [json.loads(x) for x in (tmp_path / TRACE_FILE).read_text().splitlines()]
    trees = [r for r in recs if r["k"] == "tree"]
    assert len(trees) == 2 and trees[1]["tick"] == 4
    assert trees[1]["nodes"][-1] == {"id": 2, "name": "Added", "type": "SucceedAfter", "parent": 0}
    tree_at = recs.index(trees[1])
    assert recs[tree_at + 1]["k"] == "status" and [2, "R"] in recs[tree_at + 1]["c"]
    # the report's reader accepts the trace (ids in status records are in the current tree)
    trace = load_trace(tmp_path)
    assert trace.complete and trace.end is not None and trace.end["outcome"] == "SUCCESS"
    assert trace.node_names() == {0: "Root", 1: "Grow", 2: "Added"}


def test_ticker_keeps_behaviour_tree_tick_semantics() -> None:
    """Handlers, visitors and ``count`` work as with ``BehaviourTree.tick()``."""

    class Seen(py_trees.visitors.VisitorBase):
        def __init__(self, full: bool) -> None:
            super().__init__(full=full)
            self.names: list[str] = []
            self.rounds = 0

        def initialise(self) -> None:
            self.names = []

        def run(self, behaviour: Behaviour) -> None:
            self.names.append(behaviour.name)

        def finalise(self) -> None:
            self.rounds += 1

    def make() -> tuple[py_trees.trees.BehaviourTree, Seen, Seen, list[str]]:
        ctx = bound_ctx(FakeRobot())
        root = sequence("Root", SucceedAfter(ctx, 0.0, "A"), Idle(ctx, "B"), Idle(ctx, "C"))
        tree = py_trees.trees.BehaviourTree(root)
        partial, full, calls = Seen(False), Seen(True), []
        tree.add_visitor(partial)
        tree.add_visitor(full)
        tree.add_pre_tick_handler(lambda t: calls.append(f"pre {t.count}"))
        tree.add_post_tick_handler(lambda t: calls.append(f"post {t.count}"))
        return tree, partial, full, calls

    ref_tree, ref_partial, ref_full, ref_calls = make()
    tree, partial, full, calls = make()
    ticker = TreeTicker(tree)
    for expected in (["A", "B", "Root"], ["B", "Root"], ["B", "Root"]):
        ref_tree.tick()
        ticker.tick()
        assert partial.names == ref_partial.names == expected
        assert full.names == ref_full.names and len(full.names) == 4
    assert calls == ref_calls == ["pre 0", "post 0", "pre 1", "post 1", "pre 2", "post 2"]
    assert tree.count == ref_tree.count == 3
    assert partial.rounds == full.rounds == 3
