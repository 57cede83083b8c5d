"""clamp_planner_node: minimum clamp forces per pass (thesis Ch. 7) as a service.

Serves ``/cell/clamps/recommend`` (fixture_msgs/srv/RecommendClamps). The search
(:mod:`fixture_nodes.model.clamping`, ``method``: ray or pso) runs in the service's own
callback group on a multi-threaded executor, so the node's other callbacks go on while it
searches. Subscribes the latched ``/cell/tool/path`` (passes after the first need the
geometry schedule of the path) and ``/cell/workpiece/mass_properties`` (the pass being cut);
when the pass changes it plans the next one in a worker thread and publishes
``/cell/clamps/setpoints`` while the tool is still on the current pass (dynamic clamping).
"""

from __future__ import annotations

import threading

import numpy as np
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from fixture_msgs.msg import ClampSetpoints, MassProperties
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_msgs.srv import RecommendClamps
from fixture_nodes.model import geometry as geo
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.model.config import ConfigError, load_config
from fixture_nodes.model.milling import MillingCondition
from fixture_nodes.ros_util import (
    declare,
    Diagnostics,
    ERROR,
    LATCHED,
    OK,
    on_set,
    run_node,
    toolpath_from_msg,
    WARN,
)


class ClampPlannerNode(Node):

    def __init__(self, **kwargs):
        super().__init__('clamp_planner_node', **kwargs)
        self.config_path = declare(self, 'fixture_config', '', 'fixture configuration YAML',
                                   read_only=True)
        self.method = declare(self, 'method', 'ray', 'ray (fast) or pso (thesis reference)')
        self.liftoff_margin = declare(self, 'liftoff_margin', 0.0, 'safety margin [m]',
                                      low=0.0, high=1e-3)
        self.slip_margin = declare(self, 'slip_margin', 0.0, 'safety margin [N]', low=0.0,
                                   high=1e5)
        self.mu_factor = declare(self, 'mu_factor', 1.0, 'factor on mu_s (0.9: mu - 10 %)',
                                 low=0.1, high=2.0)
        self.damping_ratio = declare(self, 'damping_ratio', 0.04,
                                     'modal damping ratio of the evaluations; < 0: config',
                                     low=-1.0, high=1.0)
        on_set(self, {'method': lambda v: None if v in ('ray', 'pso') else 'ray or pso'})
        self.diagnostics = Diagnostics(self, 'clamp planning')
        self.config = None
        try:
            if not self.config_path:
                raise ConfigError('parameter fixture_config is not set')
            self.config = load_config(self.config_path)
            self.condition = MillingCondition.from_operation(self.config.operation)
        except (ConfigError, ValueError, AttributeError) as exc:
            self.diagnostics.set(ERROR, f'cannot plan: {exc}')
            return
        self.schedule = None
        self.current_pass = 0
        self._planned = set()
        self.setpoints_pub = self.create_publisher(ClampSetpoints, '/cell/clamps/setpoints',
                                                   LATCHED)
        self.create_subscription(ToolPathMsg, '/cell/tool/path', self.on_path, LATCHED)
        self.create_subscription(MassProperties, '/cell/workpiece/mass_properties',
                                 self.on_mass_properties, LATCHED)
        self.create_service(RecommendClamps, '/cell/clamps/recommend', self.on_request,
                            callback_group=MutuallyExclusiveCallbackGroup())
        self.diagnostics.set(OK, 'ready')

    def on_path(self, msg: ToolPathMsg) -> None:
        try:
            path = toolpath_from_msg(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'tool path refused: {exc}')
            return

        def build():
            try:
                self.schedule = geo.build_schedule(self.config, path, increment=1.0)
                self.diagnostics.set(OK, f'schedule of {int(self.schedule.pass_index.max())} '
                                     'passes ready')
            except geo.GeometryError as exc:
                self.diagnostics.set(ERROR, f'tool path refused: {exc}')
        threading.Thread(target=build, daemon=True).start()

    def on_mass_properties(self, msg: MassProperties) -> None:
        if msg.pass_index == self.current_pass:
            return
        self.current_pass = int(msg.pass_index)
        upcoming = self.current_pass + 1
        if self.schedule is None or upcoming in self._planned or \
                upcoming > int(self.schedule.pass_index.max()):
            return
        self._planned.add(upcoming)
        threading.Thread(target=self._publish_plan, args=(upcoming,), daemon=True).start()

    def _publish_plan(self, pass_index: int) -> None:
        try:
            sp = self.plan(pass_index, None, None)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'pass {pass_index} not planned: {exc}')
            return
        self.setpoints_pub.publish(sp)

    def plan(self, pass_index: int, lower, upper) -> ClampSetpoints:
        """ClampSetpoints of one pass (ValueError names an impossible request)."""
        clamps = self.config.clamps
        lower = np.array([e.force_range[0] for e in clamps]) if lower is None else lower
        upper = np.array([e.force_range[1] for e in clamps]) if upper is None else upper
        load = pass_load(self.config, self.condition, pass_index, self.schedule
                         if pass_index > 1 else None)
        problem = ClampProblem(self.config, load, lower, upper, self.liftoff_margin,
                               self.slip_margin, self.mu_factor,
                               damping_ratio=None if self.damping_ratio < 0
                               else self.damping_ratio)
        plan = optimize_clamps(problem, self.method)
        e = plan.evaluation
        sp = ClampSetpoints(pass_index=pass_index, clamp_name=[c.name for c in clamps],
                            force=plan.forces.tolist(), liftoff_margin=float(e.liftoff),
                            slip_margin=float(e.slip), feasible=bool(plan.feasible))
        sp.header.stamp = self.get_clock().now().to_msg()
        sp.header.frame_id = 'fixture'
        if not plan.feasible:
            raise ValueError(f'no stable forces for pass {pass_index} within the bounds '
                             f'({e.kind} at {e.limiting}; best {np.round(plan.forces, 1)} N)')
        return sp

    def on_request(self, request, response):
        n = len(self.config.clamps) if self.config else 0
        lower = np.asarray(request.lower_bound, dtype=float) if len(request.lower_bound) \
            else None
        upper = np.asarray(request.upper_bound, dtype=float) if len(request.upper_bound) \
            else None
        passes = [int(p) for p in request.pass_index] or [self.current_pass + 1]
        if self.config is None:
            response.success, response.message = False, 'no fixture config'
            return response
        for name, b in (('lower_bound', lower), ('upper_bound', upper)):
            if b is not None and b.size != n:
                response.success = False
                response.message = f'{name} has {b.size} values for {n} clamps'
                return response
        try:
            response.setpoints = [self.plan(p, lower, upper) for p in passes]
            response.success, response.message = True, ''
        except ValueError as exc:
            response.success, response.message = False, str(exc)
        return response


def main(args=None) -> None:
    run_node(ClampPlannerNode, args, threads=2)


if __name__ == '__main__':
    main()
