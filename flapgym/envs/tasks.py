"""Task data for the environments: :class:`flapgym.model.task.TaskSpec`, the one home of the
shipped tasks (``flapgym/data/tasks/*.yaml``), which the optimizer reads too.

A spec names the insect, the reference gaits, the target displacement per wingbeat x_f,
the paper's J of the reference gait (the unit of the energy and torque costs) and the
episode length. The behaviour built on it (reset distribution, reward terms, termination)
is a task object of :mod:`flapgym.envs.task`. ``Task`` and ``load_task`` are the old names
of ``TaskSpec`` and ``load_task_spec``; ``TASKS`` maps the shipped names to their specs.
"""

from __future__ import annotations

from flapgym.model.task import TaskSpec, load_task_spec, task_names

__all__ = ["TaskSpec", "Task", "TASKS", "load_task"]

Task = TaskSpec
load_task = load_task_spec


TASKS: dict[str, TaskSpec] = {n: load_task_spec(n) for n in task_names()}
