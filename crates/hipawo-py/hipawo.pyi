"""HiPAWO from Python: worlds, plans, validation, repair, room segmentation."""

from typing import Any, Optional, Union

import numpy

DOMAINS: list[str]
"""The shipped domains' names."""

class InputError(ValueError):
    """A file or request that cannot be used."""

    file: Optional[str]
    line: Optional[int]
    column: Optional[int]

class Plan:
    """A plan, or the answer that there is none."""

    @property
    def status(self) -> str:
        """`found`, `no_plan` (proved) or `budget_exhausted`."""
    @property
    def primitives(self) -> list[tuple[str, list[Union[str, int]]]]:
        """The executable primitives in order: (action, args)."""
    @property
    def tree(self) -> Optional[dict[str, Any]]:
        """The plan tree: {"action", "level", "children", "subproblem"?}."""
    @property
    def stats(self) -> dict[str, Any]:
        """expansions, subproblems, facts, backtracks, wall_ms."""
    @property
    def reason(self) -> Optional[str]:
        """Why there is no plan, when there is none."""
    def to_json(self) -> str:
        """The plan file's JSON, as `hipawo plan --format json` writes it."""
    @staticmethod
    def from_json(text: str) -> Plan:
        """A plan read from a plan file's JSON text."""

class World:
    """A world: nodes, spaces, rooms, objects, the robot's start."""

    @property
    def node_count(self) -> int: ...
    @property
    def rooms(self) -> list[str]: ...
    def plan(
        self,
        goal: str,
        domain: str = "fetch-report",
        planner: str = "hipawo",
        timeout_ms: int = 10000,
        levels: Optional[int] = None,
    ) -> Plan:
        """Plans `goal` from the world's start; the GIL is released while it plans."""
    def validate(self, plan: Plan, domain: Optional[str] = None) -> dict[str, Any]:
        """{"valid", "message", "primitives", "distance"}."""
    def repair(
        self,
        plan: Plan,
        done: int,
        changes: Union[str, dict[str, Any]],
        domain: Optional[str] = None,
        timeout_ms: int = 10000,
    ) -> Plan:
        """The plan repaired after its first `done` primitives when `changes` became true."""
    def view(
        self,
        plan: Optional[Plan] = None,
        map_yaml: Optional[str] = None,
        out: Optional[str] = None,
    ) -> str:
        """The viewer's page of this world (and of `plan`, over the map if given): one
        self-contained HTML file, as `hipawo view` writes it; written to `out` if given."""
    def to_dict(self) -> dict[str, Any]: ...
    def save(self, path: str) -> None: ...

def load_world(path: str) -> World:
    """Reads a world file (.ron, .json or .hwb)."""

def build_world(map_yaml: str, semantics: Optional[str] = None, robot_radius: float = 0.2) -> World:
    """Builds a world from a ROS map_server map."""

def segment_rooms(map_yaml: str, robot_radius: float = 0.2) -> tuple[numpy.ndarray, list[dict[str, Any]]]:
    """Each cell's room id (0 where not free), and the rooms."""
