"""Start the node suite: in one process (one executor) or as separate processes.

``fixture-cell run CONFIG`` is what ``ros2 launch fixture_nodes cell.launch.py`` does on a
ROS install: geometry_node, dynamics_node, stability_node and accel_monitor_node with the
parameters of ``config/cell_params.yaml`` and ``fixture_config`` set to CONFIG.
"""

from __future__ import annotations

import argparse
import pathlib
import signal
import subprocess
import sys
import threading

import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter

from fixture_nodes.resources import default_params

NODES = {
    'geometry': ('fixture_nodes.nodes.geometry_node', 'GeometryNode'),
    'dynamics': ('fixture_nodes.nodes.dynamics_node', 'DynamicsNode'),
    'stability': ('fixture_nodes.nodes.stability_node', 'StabilityNode'),
    'accel_monitor': ('fixture_nodes.nodes.accel_monitor_node', 'AccelMonitorNode'),
    'clamp_planner': ('fixture_nodes.nodes.clamp_planner_node', 'ClampPlannerNode'),
}
# The monitoring pipeline that a replay runs (the planner answers service calls).
MONITORING = ('geometry', 'dynamics', 'stability', 'accel_monitor')


class Cell:
    """The chosen nodes on one private context and a multi-threaded executor."""

    def __init__(self, config: str, nodes=MONITORING, use_sim_time: bool = False,
                 params_file: str | None = None, context: Context | None = None,
                 overrides: dict | None = None):
        import importlib
        self.own_context = context is None
        self.context = context or Context()
        if self.own_context:
            rclpy.init(args=['--ros-args', '--params-file',
                             str(params_file or default_params())], context=self.context)
        base = [Parameter('fixture_config', value=str(config)),
                Parameter('use_sim_time', value=use_sim_time)]
        self.nodes = []
        for key in nodes:
            module, cls = NODES[key]
            extra = [Parameter(k, value=v) for k, v in (overrides or {}).get(key, {}).items()]
            node_cls = getattr(importlib.import_module(module), cls)
            self.nodes.append(node_cls(context=self.context, parameter_overrides=base + extra))
        # One thread: rclpy's multi-threaded executor costs tens of ms per callback under
        # load (GIL, wait-set rebuilds), and the experimental EventsExecutor of this rclpy
        # build crashes; the slow work (static re-solve, geometry schedule) already runs in
        # the nodes' own worker threads.
        self.executor = SingleThreadedExecutor(context=self.context)
        for node in self.nodes:
            self.executor.add_node(node)
        self.thread = None

    def node(self, name: str):
        return next(n for n in self.nodes if n.get_name() == name)

    def start(self) -> Cell:
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()
        return self

    def _spin(self) -> None:
        try:
            self.executor.spin()
        except ExternalShutdownException:
            pass

    def stop(self) -> None:
        self.executor.shutdown()
        if self.thread is not None:
            self.thread.join(timeout=5)
        for node in self.nodes:
            node.destroy_node()
        if self.own_context:
            rclpy.try_shutdown(context=self.context)


def run_main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='fixture-cell run', description=__doc__.splitlines()[0])
    parser.add_argument('config', metavar='CONFIG', help='fixture configuration YAML')
    parser.add_argument('--nodes', default=','.join(NODES),
                        help=f'comma-separated subset of {",".join(NODES)}')
    parser.add_argument('--separate-processes', action='store_true',
                        help='one process per node, as on a cell with several computers')
    parser.add_argument('--use-sim-time', action='store_true', help='follow /clock (replay)')
    parser.add_argument('--params-file', help='ROS 2 params YAML (default: cell_params.yaml)')
    args = parser.parse_args(argv)
    nodes = [n.strip() for n in args.nodes.split(',') if n.strip()]
    unknown = [n for n in nodes if n not in NODES]
    if unknown:
        print(f'fixture-cell run: error: unknown nodes {unknown} (known: {", ".join(NODES)})',
              file=sys.stderr)
        return 2
    if not pathlib.Path(args.config).is_file():
        print(f'fixture-cell run: error: {args.config}: no such file', file=sys.stderr)
        return 1
    params = str(args.params_file or default_params())
    if args.separate_processes:
        procs = [subprocess.Popen([sys.executable, '-m', NODES[n][0], '--ros-args',
                                   '--params-file', params,
                                   '-p', f'fixture_config:={pathlib.Path(args.config).resolve()}',
                                   '-p', f'use_sim_time:={str(args.use_sim_time).lower()}'])
                 for n in nodes]
        print(f'started {", ".join(nodes)} as processes {[p.pid for p in procs]}; Ctrl-C stops')
        try:
            for p in procs:
                p.wait()
        except KeyboardInterrupt:
            for p in procs:
                p.send_signal(signal.SIGINT)
            for p in procs:
                p.wait(timeout=10)
        return 0
    cell = Cell(args.config, nodes, args.use_sim_time, params)
    print(f'running {", ".join(n.get_name() for n in cell.nodes)} in one process; Ctrl-C stops')
    try:
        cell.executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        cell.stop()
    return 0

