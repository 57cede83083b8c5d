"""``fixture-cell``: the command line of the fixture cell suite.

One argparse tree: every command is a subparser with its own options, listed in
``fixture-cell --help`` by group (:data:`GROUPS`). A command module names its commands in
``COMMANDS`` (:class:`~fixture_nodes.cli.command.Command`: name, help, ``add_arguments``,
``run``); shared options and value checks are :mod:`~fixture_nodes.cli.options`, the text
tables :mod:`~fixture_nodes.cli.tables`, the figures :mod:`fixture_nodes.plotting`. The model
and study commands need no ROS graph (but ``mre --bag``); the cell and bag commands start
their own ROS context.

Exit codes: 0 ok, 1 invalid config, no static solution or a failed check, 2 unusable
command-line values.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import textwrap

from fixture_nodes import __version__
from fixture_nodes.cli import bags, cell, clamps, compliance, fixture, machining, studies
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import ResultError, UsageError
from fixture_nodes.model.config import ConfigError
from fixture_nodes.model.mechanics.statics import StaticModelError

__all__ = ['build_parser', 'GROUPS', 'main', 'UsageError']

PROG = 'fixture-cell'
DESCRIPTION = ('Fixture-workpiece dynamic stability (Deng 2006) for instrumented machining '
               'fixtures: configs, analysis, bags and the ROS 2 node suite.')
EPILOG = (f'{PROG} COMMAND --help shows the options of a command. Exit status: 0 ok, 1 invalid '
          'config or input, no static solution or a failed check, 2 unusable command-line '
          'values.')
# (title, what the group is for, its commands), in the order of fixture-cell --help.
GROUPS: tuple[tuple[str, str, tuple[Command, ...]], ...] = (
    ('cell', 'the node suite on recorded or live data', cell.COMMANDS),
    ('bags', 'rosbag2 bags of the cell topics', bags.COMMANDS),
    ('model', 'the fixture model and the machining, thesis Ch. 3, 5, 7',
     fixture.COMMANDS + machining.COMMANDS + compliance.COMMANDS + clamps.COMMANDS),
    ('studies', 'parameter studies, thesis Ch. 6', studies.COMMANDS),
)


def _command_list(width: int) -> str:
    """The grouped command list of ``fixture-cell --help`` (argparse has no subcommand
    groups; like pip, the list is part of the description, built from :data:`GROUPS`)."""
    names = max(len(c.name) for _, _, commands in GROUPS for c in commands)
    indent = ' ' * (2 + names + 2)
    parts = [textwrap.fill(DESCRIPTION, width)]
    for title, what, commands in GROUPS:
        lines = [f'{title} ({what}):']
        for c in commands:
            lines.append(textwrap.fill(c.help, width, initial_indent=f'  {c.name:<{names}}  ',
                                       subsequent_indent=indent))
        parts.append('\n'.join(lines))
    return '\n\n'.join(parts)


def build_parser() -> argparse.ArgumentParser:
    """The ``fixture-cell`` parser: one subparser per command, grouped in ``--help``."""
    width = max(shutil.get_terminal_size().columns - 2, 40)     # as argparse wraps
    parser = argparse.ArgumentParser(
        prog=PROG, description=_command_list(width), epilog=textwrap.fill(EPILOG, width),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--version', action='version', version=f'%(prog)s {__version__}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True,
                                help='one of the commands above')
    for _, _, commands in GROUPS:
        for c in commands:
            # No help=: argparse would list the commands again, ungrouped.
            p = sub.add_parser(c.name, description=c.description)
            c.add_arguments(p)
            p.set_defaults(run=c.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``fixture-cell`` with ``argv`` (default: sys.argv[1:]); returns the exit code."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:       # --help, --version (0) or unusable arguments (2)
        return int(exc.code or 0)
    try:
        return args.run(args)
    except (ConfigError, StaticModelError, ResultError) as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        return 1
    except UsageError as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        return 2
    except BrokenPipeError:         # output piped into head & co.
        sys.stderr.close()
        return 0
