"""Finding tasks and adapters through entry points.

A team's own package adds a task by declaring, in its ``pyproject.toml``::

    [project.entry-points."athome.tasks"]
    my_task = "my_package.my_task:TASK"      # a TaskDefinition

and an adapter with ``[project.entry-points."athome.adapters"]`` pointing at a
factory ``(AdapterOptions) -> AdapterSession``. Nothing here imports a task or
an adapter until it is asked for by name.
"""

from __future__ import annotations

from importlib.metadata import EntryPoint, entry_points

from executive.adapter import AdapterFactory
from executive.task import TaskDefinition

TASK_GROUP = "athome.tasks"
ADAPTER_GROUP = "athome.adapters"


class RegistryError(LookupError):
    """An unknown name, or an entry point that does not load to the right kind of object."""

    def __str__(self) -> str:
        return str(self.args[0])


def _points(group: str) -> dict[str, EntryPoint]:
    """The installed entry points of ``group`` by name."""
    return {ep.name: ep for ep in entry_points(group=group)}


def task_names() -> list[str]:
    """Names of the installed tasks, sorted (nothing is imported)."""
    return sorted(_points(TASK_GROUP))


def _load(group: str, name: str, what: str) -> object:
    """Load entry point ``name`` of ``group``; RegistryError if unknown or broken."""
    points = _points(group)
    if name not in points:
        known = ", ".join(sorted(points)) or "none installed"
        raise RegistryError(f"unknown {what} {name!r} (known: {known})")
    try:
        return points[name].load()
    except Exception as exc:  # a broken plug-in must not crash the CLI with a traceback
        raise RegistryError(
            f"{what} {name!r} ({points[name].value}) failed to load: {exc!r}"
        ) from exc


def load_task(name: str) -> TaskDefinition:
    """The task registered as ``name``; RegistryError if unknown, broken or not a task."""
    obj = _load(TASK_GROUP, name, "task")
    if not isinstance(obj, TaskDefinition):
        raise RegistryError(f"task {name!r} is a {type(obj).__name__}, not a TaskDefinition")
    return obj


def load_adapter(name: str) -> AdapterFactory:
    """The adapter factory registered as ``name``; RegistryError if unknown, broken or not
    callable."""
    obj = _load(ADAPTER_GROUP, name, "adapter")
    if not callable(obj):
        raise RegistryError(f"adapter {name!r} is not a callable factory")
    return obj  # type: ignore[return-value]
