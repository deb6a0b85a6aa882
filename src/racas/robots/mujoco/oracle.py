"""The oracle minimum number of actions: breadth-first search over the discrete actions."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from racas.robots.mujoco.checks import Checks, DistanceCheck
from racas.robots.mujoco.motion import Motion
from racas.robots.mujoco.scene import Scene
from racas.robots.mujoco.settings import OracleSearch


@dataclass
class Node:
    state: np.ndarray
    tracker: dict[str, float]


class Search:
    """BFS from the current state; revisits are pruned by a coarse pose key.

    For distance checks, a node is also dropped when even moving straight at the target by
    the largest single-action displacement seen so far (x1.5) cannot reach it in the steps
    left; the bound grows from the lower bound up to ``max_depth`` (iterative deepening).
    """

    def __init__(self, scene: Scene, motion: Motion, checks: Checks, spec: OracleSearch,
                 body: str | None):
        self.scene, self.motion, self.checks, self.spec = scene, motion, checks, spec
        name = spec.body or body
        self.body = scene.id("body", name, "oracle.body") if name else None
        self.actions = list(motion.settings.actions)

    def _key(self) -> tuple:
        parts: list[Any] = [round(v, 3) for v in self.motion.tracker.values()]
        if self.body is not None:
            pos = self.scene.data.xpos[self.body] / self.spec.position_step_m
            yaw = math.degrees(self.scene.yaw(self.body)) / self.spec.yaw_step_deg
            parts += [int(round(p)) for p in pos] + [int(round(yaw)) % round(360 / self.spec.yaw_step_deg)]
        return tuple(parts)

    def _node(self) -> Node:
        return Node(self.scene.save(), dict(self.motion.tracker))

    def _restore(self, node: Node) -> None:
        self.scene.restore(node.state)
        self.motion.tracker = dict(node.tracker)

    def min_steps(self, check: dict[str, Any], max_depth: int) -> int | None:
        start = self._node()
        try:
            if self.checks.holds(check):
                return 0
            spec, body, _ = self.checks.parse(check)
            if not isinstance(spec, DistanceCheck):
                return self._bfs(start, check, max_depth, None)
            reach = self._max_reach(start, body)
            if reach <= 0:
                return None
            bound = max(1, math.ceil((self.checks.distance(check) - spec.threshold) / reach))
            while bound <= max_depth:
                found = self._bfs(start, check, bound, (spec.threshold, reach))
                if found is not None:
                    return found
                bound += 2
            return None
        finally:
            self._restore(start)

    def _max_reach(self, start: Node, body: int) -> float:
        """Largest displacement of the checked body by one action (x1.5 for safety)."""
        best = 0.0
        for action in self.actions:
            self._restore(start)
            before = self.scene.data.xpos[body].copy()
            if self.motion.run(action).refused is None:
                best = max(best, float(np.linalg.norm(self.scene.data.xpos[body] - before)))
        return 1.5 * best

    def _bfs(self, start: Node, check: dict[str, Any], depth_limit: int,
             bound: tuple[float, float] | None) -> int | None:
        self._restore(start)
        seen = {self._key()}
        frontier = [start]
        for depth in range(1, depth_limit + 1):
            layer: list[Node] = []
            for node in frontier:
                for action in self.actions:
                    self._restore(node)
                    if self.motion.run(action).refused is not None:
                        continue
                    key = self._key()
                    if key in seen:
                        continue
                    seen.add(key)
                    if self.checks.holds(check):
                        return depth
                    if bound and self.checks.distance(check) - bound[0] > (depth_limit - depth) * bound[1]:
                        continue
                    layer.append(self._node())
            if not layer:
                return None
            frontier = layer
        return None
