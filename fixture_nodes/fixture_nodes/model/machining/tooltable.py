"""The tool table of an NC program: which end mill each T number is (YAML, SI units).

File form (the tool keys are those of the fixture config's ``operation.tool``)::

    tools:
      1: {id: em-25.4mm-4fl-30deg, diameter: 0.0254, flute_length: 0.0508,
          corner_radius: 0.0, flutes: 4, helix_angle: 0.5235988}

``diameter`` [m] and ``flutes`` are required; ``id`` (default ``T<n>``), ``flute_length``
[m] (default 2 x diameter), ``corner_radius`` [m] (0 flat .. diameter/2 ball) and
``helix_angle`` [rad] (default 0) are optional. A bad file is refused with one line naming
the file, the key and the reason, as the fixture config is.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
from typing import Any

import yaml

from fixture_nodes.model.config import ConfigError, Tool
from fixture_nodes.model.config.load import _Loader, _Reader


class ToolTableError(ValueError):
    """A tool table that cannot be used; the message names the file, key and reason."""


@dataclasses.dataclass(frozen=True)
class ToolTable:
    """Tools by T number; ``source`` is the file they came from (for messages)."""

    tools: dict[int, Tool]
    source: str = '<tool table>'

    def __contains__(self, number: object) -> bool:
        return number in self.tools

    def __getitem__(self, number: int) -> Tool:
        return self.tools[number]

    def describe(self) -> str:
        """'T1, T3' (the numbers it has), or 'no tools'."""
        return ', '.join(f'T{n}' for n in sorted(self.tools)) or 'no tools'


def load_tool_table(path: str | pathlib.Path) -> ToolTable:
    """Read and check a tool table file (YAML)."""
    path = pathlib.Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ToolTableError(f'{path}: cannot read: {exc.strerror}') from None
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except ConfigError as exc:
        raise ToolTableError(f'{path}: {exc}') from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        where = f'line {mark.line + 1}: ' if mark is not None else ''
        raise ToolTableError(f'{path}: {where}invalid YAML: '
                             f'{getattr(exc, "problem", None) or exc}') from None
    return parse_tool_table(data, str(path))


def parse_tool_table(data: Any, source: str = '<tool table>') -> ToolTable:
    """Check an already parsed tool table document (see :func:`load_tool_table`)."""
    r = _Reader(source)
    try:
        top = r.mapping(data, '', required=('tools',))
        table = r.table(top['tools'], 'tools')
        tools = {}
        for key, node in table.items():
            number = r.integer(key, f'tools.{key}', low=0)
            p = f'tools.{number}'
            t = r.mapping(node, p, required=('diameter', 'flutes'), optional=(
                'id', 'flute_length', 'corner_radius', 'helix_angle'))
            diameter = r.positive(t['diameter'], f'{p}.diameter')
            tools[number] = Tool(
                id=str(t.get('id') or f'T{number}'), diameter=diameter,
                flute_length=(r.positive(t['flute_length'], f'{p}.flute_length')
                              if t.get('flute_length') is not None else 2.0 * diameter),
                corner_radius=r.number(t.get('corner_radius', 0.0), f'{p}.corner_radius',
                                       0.0, diameter / 2.0),
                flutes=r.integer(t['flutes'], f'{p}.flutes', low=1),
                helix_angle=r.number(t.get('helix_angle', 0.0), f'{p}.helix_angle',
                                     0.0, math.pi / 2.0))
    except ConfigError as exc:
        raise ToolTableError(str(exc)) from None
    return ToolTable(tools, source)
