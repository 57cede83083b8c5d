"""``bag_player`` (``ros2 run fixture_nodes bag_player``): ``fixture-cell play`` as a ROS 2
executable. ROS arguments (``--ros-args ... [--]``) go to rclpy, the rest to argparse."""

from __future__ import annotations

import argparse
import sys

from fixture_nodes.cli.bags import PLAY

PROG = 'bag_player'


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``bag_player``; returns the exit code (2: unusable arguments)."""
    from rclpy.utilities import remove_ros_args
    command_line = [PROG, *(sys.argv[1:] if argv is None else argv)]
    parser = argparse.ArgumentParser(
        prog=PROG, description=PLAY.description,
        epilog='ROS arguments (--ros-args ... [--], e.g. -r __ns:=/cell or -p use_sim_time:='
               'true) are handed to rclpy.')
    PLAY.add_arguments(parser)
    try:
        rest = remove_ros_args(command_line)[1:]
    except Exception as exc:   # noqa: BLE001 - rcl's parse error, on one line
        print(f'{PROG}: error: ROS arguments: {" ".join(str(exc).split())}', file=sys.stderr)
        return 2
    try:
        args = parser.parse_args(rest)
    except SystemExit as exc:       # --help (0) or unusable arguments (2)
        return int(exc.code or 0)
    args.ros_argv = command_line
    return PLAY.run(args)


if __name__ == '__main__':
    sys.exit(main())
