"""Ticking a py_trees tree and finding what changed: :class:`TreeTicker` (per-tick work
O(visited nodes)) and :func:`failure_reason`. Used by :mod:`executive.runner` (and
re-exported there).
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from executive.trace import StatusChange, TraceNode

_RUNNING = Status.RUNNING
_SUCCESS = Status.SUCCESS
_FAILURE = Status.FAILURE
_INVALID = Status.INVALID
_CODE = {_RUNNING: "R", _SUCCESS: "S", _FAILURE: "F", _INVALID: "I"}
_UNKNOWN = object()


def _walk(
    node: Behaviour, parent: Behaviour | None
) -> Iterator[tuple[Behaviour, Behaviour | None]]:
    yield node, parent
    for child in node.children:
        yield from _walk(child, node)


class TreeTicker:
    """Ticks a ``BehaviourTree`` and finds the nodes whose status changed.

    A node changes status either when it is ticked (py_trees' visitors see it) or when a
    composite stops it. :meth:`tick` compares the statuses of the nodes visited in this tick
    and the previous one with the last known ones. A node stopped without being visited is
    below a composite that was just (re-)entered or stopped, or a sibling of a node that
    changed (a selector switching priority); only then are that subtree or those siblings
    re-checked. Per-tick cost is O(visited) plus O(siblings) per change.

    Nodes get small int ids in depth-first order, stable once given. A node never seen
    before sets :attr:`structure_changed`; :meth:`snapshot` then gives the new structure.
    """

    def __init__(self, tree: py_trees.trees.BehaviourTree) -> None:
        self.tree = tree
        self.root = tree.root
        self.ids: dict[Behaviour, int] = {}
        self._last: dict[Behaviour, Status] = {}
        self._next_id = 0
        self._cur: list[Behaviour] = []
        self._prev: list[Behaviour] = []
        self.structure_changed = False
        self.snapshot()

    def snapshot(self) -> list[TraceNode]:
        """The tree's nodes, ids assigned to new ones; forgets nodes no longer in the tree."""
        ids, last = self.ids, self._last
        nodes: list[TraceNode] = []
        present: set[Behaviour] = set()
        for node, parent in _walk(self.root, None):
            present.add(node)
            nid = ids.get(node)
            if nid is None:
                nid = ids[node] = self._next_id
                self._next_id += 1
                last.setdefault(node, _INVALID)
            pid = None if parent is None else ids[parent]
            nodes.append(TraceNode(nid, node.name, type(node).__name__, pid))
        if len(present) != len(ids):
            for gone in [n for n in ids if n not in present]:
                del ids[gone]
                last.pop(gone, None)
        self.structure_changed = False
        return nodes

    def tick(self) -> list[Behaviour]:
        """Tick the tree once; return the nodes whose status changed (each once)."""
        cur, prev = self._prev, self._cur
        cur.clear()
        self._cur, self._prev = cur, prev
        self._tick_tree(cur)
        last = self._last
        changed: list[Behaviour] = []
        for node in cur:
            st = node.status
            old = last.get(node, _UNKNOWN)
            if old is not st:
                if old is _UNKNOWN:
                    self.structure_changed = True
                last[node] = st
                changed.append(node)
                if node.children and (old is not _RUNNING or st is _INVALID):
                    self._sweep(node, changed)
            elif old is not _RUNNING and node.children:  # entered and finished in one tick
                self._sweep(node, changed)
        for node in prev:
            st = node.status
            old = last.get(node, _UNKNOWN)
            if old is not st and old is not _UNKNOWN:
                last[node] = st
                changed.append(node)
                if st is _INVALID and node.children:
                    self._sweep(node, changed)
        if changed:
            self._check_siblings(changed)
        return changed

    def _check_siblings(self, changed: list[Behaviour]) -> None:
        """A composite that switches children may stop siblings it did not tick (a selector
        dropping a lower priority that finished earlier): look at the siblings of every
        changed node, once per parent."""
        checked: set[Behaviour] = set()
        i = 0
        while i < len(changed):
            parent = changed[i].parent
            i += 1
            if parent is None or parent in checked:
                continue
            checked.add(parent)
            for node in parent.children:
                if self._note(node, changed) and node.status is _INVALID and node.children:
                    self._sweep(node, changed)

    def _tick_tree(self, visited: list[Behaviour]) -> None:
        """What ``BehaviourTree.tick()`` does (tick handlers, visitors, ``count``), collecting
        the ticked nodes in ``visited``.

        ``BehaviourTree.tick()`` also walks the whole tree after every tick for "full"
        visitors, even when there are none; skipping that walk keeps a tick O(visited).
        """
        tree = self.tree
        root = tree.root
        if root is not self.root:  # the tree's root was replaced
            self.root = root
            self.structure_changed = True
        for handler in tree.pre_tick_handlers:
            handler(tree)
        visitors = tree.visitors
        if not visitors:
            visited.extend(root.tick())
        else:
            for visitor in visitors:
                visitor.initialise()
            partial = [v for v in visitors if not v.full]
            full = [v for v in visitors if v.full]
            for node in root.tick():
                visited.append(node)
                for visitor in partial:
                    node.visit(visitor)
            if full:
                for node in root.iterate():
                    for visitor in full:
                        node.visit(visitor)
            for visitor in visitors:
                visitor.finalise()
        for handler in tree.post_tick_handlers:
            handler(tree)
        tree.count += 1

    def _note(self, node: Behaviour, changed: list[Behaviour]) -> bool:
        """Record ``node``'s status in ``changed`` if it differs from the last known one
        (a node never seen sets :attr:`structure_changed`); True if it did.

        :meth:`tick`'s loop over the visited nodes does the same inline (it runs per node).
        """
        st = node.status
        old = self._last.get(node, _UNKNOWN)
        if old is st:
            return False
        if old is _UNKNOWN:
            self.structure_changed = True
        self._last[node] = st
        changed.append(node)
        return True

    def _sweep(self, top: Behaviour, changed: list[Behaviour]) -> None:
        """Record every status change in ``top``'s subtree (``top`` included)."""
        for node in top.iterate():
            self._note(node, changed)

    def stop(self) -> list[Behaviour]:
        """Stop the tree (``root.stop(INVALID)``); return the nodes that were running.

        Finished nodes keep their last recorded status, so the trace ends with the tree as
        the trial left it plus what the runner stopped.
        """
        running = [n for n, st in self._last.items() if st is _RUNNING]
        try:
            self.root.stop(_INVALID)
        finally:
            self.tree.interrupt()
            stopped = [n for n in running if n.status is not _RUNNING]
            for n in stopped:
                self._last[n] = n.status
        return stopped

    def changes(self, nodes: list[Behaviour]) -> list[StatusChange]:
        """Trace form of ``nodes``' statuses: ``(id, code)`` or ``(id, "F", reason)``."""
        ids = self.ids
        out: list[StatusChange] = []
        for n in nodes:
            nid = ids.get(n)
            if nid is None:  # removed from the tree
                continue
            st = n.status
            out.append((nid, "F", n.feedback_message) if st is _FAILURE else (nid, _CODE[st]))
        return out


def failure_reason(root: Behaviour) -> str:
    """The message of the deepest failed node under ``root`` (nearest non-empty one above
    it if it has none), else "<name> failed"."""
    node = root
    reason = root.feedback_message
    while True:
        nxt = None
        current = getattr(node, "current_child", None)
        if current is not None and current.status is _FAILURE:
            nxt = current
        else:
            nxt = next((c for c in node.children if c.status is _FAILURE), None)
        if nxt is None:
            break
        node = nxt
        if node.feedback_message:
            reason = node.feedback_message
    return reason or f"{node.name} failed"
