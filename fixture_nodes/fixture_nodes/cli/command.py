"""What one ``fixture-cell`` command is: its name, its line in ``--help``, its options and
its body. Each command module lists its commands in ``COMMANDS``."""

from __future__ import annotations

import argparse
from collections.abc import Callable
import dataclasses


@dataclasses.dataclass(frozen=True)
class Command:
    """A subcommand: ``add_arguments(parser)`` declares its options on its own subparser,
    ``run(args)`` does the work and returns the exit code (0 ok, 1 invalid input or no
    solution, 2 unusable command-line values)."""

    name: str
    help: str                       # one line in ``fixture-cell --help``
    description: str                # the head of ``fixture-cell NAME --help``
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]
