"""Tool paths from NC programs: the RS-274 subset that milling programs use, read into the
:class:`~fixture_nodes.model.machining.toolpath.ToolPath` of the suite.

A small interpreter over a tokenizer of its own (docs/gcode.md says why no parser library
of the registry was used). It keeps the modal state across lines (motion G0/G1/G2/G3,
plane G17/G18/G19, units G20/G21, distance G90/G91, arc centres G90.1/G91.1, feed G94 with
F, spindle S with M3/M4/M5, tool T with M6) and executes each line in the RS-274/NGC order
(F, S, T, M6, M3/M4/M5, dwell, plane, units, ..., distance modes, motion, stop), so that a
G20 or G91 on a line applies to that line's coordinates.

What comes out (fixture frame, SI units): every move's end is a waypoint (the tool tip);
arcs (I/J/K or R, full circles, helices) are split into chords whose sagitta is at most
``chord_tolerance`` [m], vertices on the arc; program coordinates plus the G54 work offset
(the program zero's position in the fixture frame, the axes parallel) are fixture
coordinates. A rapid (G0) is never cutting; a feed move is ``cutting`` when the tool's
sweep meets the blank workpiece (manifold3d, the geometry model's tool). Planned times:
feed moves at their F, rapids at ``rapid_rate``, a G4 dwell added to the next move. The
ToolPath's one ``feed_rate`` and ``spindle_speed`` are those that cut the longest distance;
:class:`Program` keeps every move's. Passes: see :func:`assign_passes`.

Refusals: anything the interpreter does not run exactly as a controller would (an
unsupported word or code, a feed move without F, an arc whose end point is not on its
circle, an unknown tool, a cut with the spindle stopped, ...) raises :class:`GCodeError`
naming the file, the line number, the line's text and the reason; nothing is returned for
a refused program.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
import re

import numpy as np

from fixture_nodes.model.config import FixtureConfig, Tool
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.machining.solids import (
    _bounds,
    EMPTY_VOLUME,
    initial_solid,
    tool_points,
    tool_sweep,
)
from fixture_nodes.model.machining.toolpath import RAPID_RATE, ToolPath
from fixture_nodes.model.machining.tooltable import ToolTable

CHORD_TOLERANCE = 1.0e-5        # [m] largest sagitta of an arc's chords
# [m] an I/J/K arc's end point may lie this much off the circle through its start (as
# LinuxCNC's 0.0005 in); the chords then spiral from the start radius to the end radius.
ARC_RADIUS_TOLERANCE = 1.0e-5
FACET_TOLERANCE = 5.0e-5        # [m] of the tool polygons in the cutting test (geometry's)
PROGRAM_SUFFIXES = ('.nc', '.ngc', '.gcode', '.tap', '.cnc')   # read as NC programs
MM, INCH = 1.0e-3, 0.0254       # [m] per program unit (G21, G20)
RPM = 2.0 * math.pi / 60.0      # [rad/s] per rev/min
_SAME_POINT = 1.0e-9            # [m] an arc whose end is this close to its start is a circle

# Codes that are run (G as written, with the decimal), by modal group.
_G_GROUPS: dict[str, tuple[str, ...]] = {
    'motion': ('0', '1', '2', '3', '80'), 'plane': ('17', '18', '19'),
    'distance': ('90', '91'), 'arc distance': ('90.1', '91.1'), 'feed mode': ('94',),
    'units': ('20', '21'), 'cutter compensation': ('40',), 'tool length': ('43', '49'),
    'coordinate system': ('54',), 'path control': ('61', '61.1', '64'), 'non-modal': ('4',),
}
_G_GROUP = {code: group for group, codes in _G_GROUPS.items() for code in codes}
_M_GROUPS: dict[str, tuple[str, ...]] = {
    'stop': ('0', '1', '2', '30'), 'tool change': ('6',), 'spindle': ('3', '4', '5'),
    'coolant': ('7', '8', '9'),
}
_M_GROUP = {code: group for group, codes in _M_GROUPS.items() for code in codes}
# Why the codes that programs often hold are not run.
_G_REFUSED = {
    '5': 'splines are not supported', '5.1': 'splines are not supported',
    '10': 'setting offsets from the program (G10) is not supported: give the G54 offset '
          'in the config (operation.work_offset) or on the command line',
    '28': 'G28 returns to the machine home, whose position is not known here',
    '30': 'G30 returns to a machine position that is not known here',
    '33': 'threading is not supported', '38.2': 'probing is not supported',
    '41': 'cutter radius compensation is not supported: program the tool centre (G40)',
    '42': 'cutter radius compensation is not supported: program the tool centre (G40)',
    '53': 'machine coordinates (G53) are not known here: program in G54',
    '92': 'G92 coordinate offsets are not supported: use the G54 work offset',
    '93': 'inverse time feed is not supported: use G94 (units per minute)',
    '95': 'feed per revolution is not supported: use G94 (units per minute)',
    '98': 'canned cycle return modes are not supported (no canned cycles)',
    '99': 'canned cycle return modes are not supported (no canned cycles)',
}
for _refused in ('55', '56', '57', '58', '59', '59.1', '59.2', '59.3'):
    _G_REFUSED[_refused] = ('only the G54 work offset is known (operation.work_offset or the '
                         'command line)')
for _refused in ('73', '74', '76', '81', '82', '83', '84', '85', '86', '87', '88', '89'):
    _G_REFUSED[_refused] = 'canned cycles are not supported: program the moves'
_M_REFUSED = {'98': 'subprogram calls are not supported', '99': 'subprogram returns are '
              'not supported', '19': 'spindle orientation is not supported'}
_AXES = 'XYZ'
_OFFSETS = 'IJK'
_PLANES = {'17': (0, 1, 2), '18': (2, 0, 1), '19': (1, 2, 0)}   # (a, b, normal) axes
_LETTERS_REFUSED = {
    'A': 'rotary axis A is not supported (X, Y, Z only)',
    'B': 'rotary axis B is not supported (X, Y, Z only)',
    'C': 'rotary axis C is not supported (X, Y, Z only)',
    'U': 'axis U is not supported (X, Y, Z only)', 'V': 'axis V is not supported (X, Y, Z '
    'only)', 'W': 'axis W is not supported (X, Y, Z only)',
    'D': 'D (cutter compensation register) is not supported',
    'L': 'L words (G10 or cycle repeats) are not supported',
    'Q': 'Q words (peck cycles) are not supported', 'E': 'E words are not supported',
}
_WORD = re.compile(r'([A-Z])([+-]?(?:\d+\.?\d*|\.\d+))')
_PASS_MARKER = re.compile(r'^\s*PASS\b', re.IGNORECASE)


class GCodeError(ValueError):
    """A refused program: ``source`` (file), ``line`` (1-based), the line's ``text`` and
    the ``reason``."""

    def __init__(self, source: str, line: int, text: str, reason: str):
        self.source, self.line, self.text, self.reason = source, line, text.strip(), reason
        shown = self.text if len(self.text) <= 80 else self.text[:77] + '...'
        super().__init__(f'{source}, line {line} "{shown}": {reason}')


@dataclasses.dataclass(frozen=True)
class _Block:
    """One line, tokenized: G and M codes as written ('90.1'), the other words by letter
    (values in program units), comments."""

    line: int
    text: str
    g: tuple[str, ...]
    m: tuple[str, ...]
    words: dict[str, float]
    comments: tuple[str, ...]


def _code(value: str) -> str:
    """'01' -> '1', '90.10' -> '90.1', '4.0' -> '4' (how codes compare)."""
    number = float(value)
    return f'{number:g}' if number == round(number, 4) else value


def _tokenize(line: int, text: str, source: str) -> _Block | None:
    """The words of one line; None for a blank line or a tape mark (%)."""
    def fail(reason: str) -> GCodeError:
        return GCodeError(source, line, text, reason)

    comments = []
    code = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == '(':
            end = text.find(')', i + 1)
            if end < 0:
                raise fail('comment "(" is not closed on this line')
            comments.append(text[i + 1:end])
            i = end + 1
        elif ch == ';':
            comments.append(text[i + 1:])
            break
        else:
            code.append(ch)
            i += 1
    body = ''.join(code).replace(' ', '').replace('\t', '').upper()
    if not body and not comments:
        return None
    if body.startswith('%'):
        return None
    if body.startswith('/'):
        raise fail('block delete "/" is not supported (the switch position is not known '
                   'here): remove the "/" or the line')
    for ch, what in (('#', 'parameters (#)'), ('[', 'expressions ([...])'),
                     ('=', 'assignments (=)')):
        if ch in body:
            raise fail(f'{what} are not supported: write the numbers')
    if body.startswith('O'):
        if re.fullmatch(r'O\d+', body):
            return _Block(line, text, (), (), {}, tuple(comments))     # program number
        raise fail('O-word subroutines and control flow (sub, call, if, while) are not '
                   'supported')
    g: list[str] = []
    m: list[str] = []
    words: dict[str, float] = {}
    pos = 0
    while pos < len(body):
        match = _WORD.match(body, pos)
        if match is None:
            raise fail(f'cannot read "{body[pos:pos + 10]}": expected a letter and a number')
        letter, value = match.group(1), match.group(2)
        if letter == 'N':
            if pos != 0:
                raise fail('a line number N must be the first word of the line')
        elif letter == 'G':
            g.append(_code(value))
        elif letter == 'M':
            m.append(_code(value))
        elif letter in _LETTERS_REFUSED:
            raise fail(f'unsupported word {letter}{value}: {_LETTERS_REFUSED[letter]}')
        elif letter in words:
            raise fail(f'two {letter} words on one line')
        elif letter in 'XYZIJKRFSTPH':
            words[letter] = float(value)
        else:
            raise fail(f'unsupported word {letter}{value}')
        pos = match.end()
    return _Block(line, text, tuple(g), tuple(m), words, tuple(comments))


@dataclasses.dataclass(frozen=True)
class PassCut:
    """A cutting move of a pass: the waypoint it ends at, its feed rate [m/s], the spindle
    speed [rad/s] and the feed direction (unit vector, fixture frame)."""

    move: int
    feed_rate: float
    spindle_speed: float
    direction: np.ndarray


@dataclasses.dataclass
class Program:
    """An NC program read into a tool path, with what the ToolPath message cannot carry:
    per waypoint the feed rate [m/s] (rapids: the rapid rate) and spindle speed [rad/s] of
    the move to it and the program line it comes from."""

    source: str
    toolpath: ToolPath
    feed_rate: np.ndarray
    spindle_speed: np.ndarray
    line: np.ndarray
    work_offset: np.ndarray          # [m] G54 program zero in the fixture frame
    work_offset_source: str          # where the offset came from
    chord_tolerance: float           # [m]
    warnings: list[str] = dataclasses.field(default_factory=list)

    @property
    def passes(self) -> int:
        return int(self.toolpath.pass_index.max())

    def pass_cut(self, pass_index: int, first: bool = False) -> PassCut:
        """The longest cutting move of ``pass_index`` (or its first, ``first``);
        ValueError when the pass has none."""
        path = self.toolpath
        moves = np.flatnonzero(path.cutting & (path.pass_index == pass_index))
        if moves.size == 0:
            last = self.passes
            raise ValueError(f'{self.source}: pass {pass_index} has no cutting move (the '
                             f'program has passes 1..{last})')
        pts = path.points
        lengths = np.linalg.norm(pts[moves] - pts[moves - 1], axis=1)
        move = int(moves[0] if first else moves[int(np.argmax(lengths))])
        step = pts[move] - pts[move - 1]
        return PassCut(move, float(self.feed_rate[move]), float(self.spindle_speed[move]),
                       step / np.linalg.norm(step))

    def condition(self, base: MillingCondition, pass_index: int,
                  first: bool = False) -> MillingCondition:
        """``base`` (engagement, mode, coefficients) with the program's tool and the pass's
        spindle speed, feed per tooth f_t = v 2 pi / (z Omega) and feed direction, from
        its longest (or first) cutting move."""
        cut = self.pass_cut(pass_index, first)
        tool = self.toolpath.tool
        return dataclasses.replace(
            base, tool=tool, spindle_speed=cut.spindle_speed,
            feed_per_tooth=cut.feed_rate * 2.0 * math.pi / (tool.flutes * cut.spindle_speed),
            feed_direction=cut.direction,
            radial_depth=min(base.radial_depth, tool.diameter))


def resolve_work_offset(config: FixtureConfig | None,
                        given: np.ndarray | None = None) -> tuple[np.ndarray, str]:
    """The G54 offset [m] and where it came from: ``given`` (the command line or a
    parameter), else the config's ``operation.work_offset``, else zero (said so)."""
    if given is not None:
        offset = np.asarray(given, dtype=float)
        if offset.shape != (3,) or not np.all(np.isfinite(offset)):
            raise ValueError(f'work offset: expected 3 finite numbers [m], got {given!r}')
        return offset, 'given'
    op = config.operation if config is not None else None
    if op is not None and op.work_offset is not None:
        return np.asarray(op.work_offset, dtype=float), 'config operation.work_offset'
    return np.zeros(3), 'zero (none given: program zero = fixture origin)'


def read_program(path: str | pathlib.Path, tools: ToolTable | None, config: FixtureConfig,
                 work_offset: np.ndarray | None = None,
                 chord_tolerance: float = CHORD_TOLERANCE, rapid_rate: float = RAPID_RATE,
                 operation_id: str | None = None) -> Program:
    """Read the NC program file ``path`` (see the module docstring). ``tools``: the tool
    table of its T words; ``config``: the fixture (the blank for the cutting test, the
    work offset unless ``work_offset`` [m] is given). GCodeError for a refused program."""
    path = pathlib.Path(path)
    try:
        text = path.read_text(errors='replace')
    except OSError as exc:
        raise GCodeError(str(path), 0, '', f'cannot read: {exc.strerror}') from None
    return parse_program(text, tools, config, work_offset, chord_tolerance, rapid_rate,
                         operation_id or path.stem, source=path.name)


def parse_program(text: str, tools: ToolTable | None, config: FixtureConfig,
                  work_offset: np.ndarray | None = None,
                  chord_tolerance: float = CHORD_TOLERANCE, rapid_rate: float = RAPID_RATE,
                  operation_id: str = 'program', source: str = '<program>') -> Program:
    """The program in ``text`` (see :func:`read_program`)."""
    if not chord_tolerance > 0:
        raise ValueError(f'chord tolerance must be > 0 m, got {chord_tolerance!r}')
    if not rapid_rate > 0:
        raise ValueError(f'rapid rate must be > 0 m/s, got {rapid_rate!r}')
    offset, offset_source = resolve_work_offset(config, work_offset)
    interpreter = _Interpreter(source, tools, config, offset, chord_tolerance, rapid_rate)
    interpreter.run(text.splitlines())
    return interpreter.result(operation_id, offset_source)


class _Interpreter:
    """The modal state and the waypoints so far (positions in work coordinates [m])."""

    def __init__(self, source: str, tools: ToolTable | None, config: FixtureConfig,
                 offset: np.ndarray, chord_tolerance: float, rapid_rate: float):
        self.source, self.tools, self.offset = source, tools, offset
        self.chord_tolerance, self.rapid_rate = chord_tolerance, rapid_rate
        self.blank = initial_solid(config)
        self.blank_box = _bounds(self.blank)
        self._tool_points: dict[str, np.ndarray] = {}
        # Modal state (RS-274/NGC defaults, mm unless the program says).
        self.units: float | None = None
        self.absolute, self.arc_absolute = True, False
        self.plane = '17'
        self.motion: str | None = None
        self.feed: float | None = None             # [m/s]
        self.speed = 0.0                           # [rad/s] S
        self.spindle = 'off'                       # 'cw', 'ccw', 'off'
        self.selected: int | None = None
        self.tool_number: int | None = None
        self.position = np.full(3, np.nan)         # work coordinates [m]; NaN: not known
        self.dwell = 0.0                           # [s] to add to the next move
        self.ended = False
        # Waypoints (fixture frame) and what belongs to each.
        self.points: list[np.ndarray] = []
        self.times: list[float] = []
        self.cutting: list[bool] = []
        self.feeds: list[float] = []
        self.speeds: list[float] = []
        self.lines: list[int] = []
        self.markers: list[bool] = []
        self.marker_pending = False
        self.marker_mode = False
        self.first_cut_tool: int | None = None
        self.first_cut: tuple[float, float] | None = None     # (feed, speed)
        self.speed_change: str | None = None
        self.warnings: list[str] = []
        self.block: _Block | None = None

    # --- driving ---------------------------------------------------------------------

    def fail(self, reason: str) -> GCodeError:
        b = self.block
        return GCodeError(self.source, b.line if b else 0, b.text if b else '', reason)

    def run(self, lines: list[str]) -> None:
        self.marker_mode = any(_PASS_MARKER.match(c) for c in _comments(lines))
        for number, text in enumerate(lines, start=1):
            block = _tokenize(number, text, self.source)
            if block is None:
                continue
            self.block = block
            self.execute(block)
            if self.ended:
                break

    def execute(self, b: _Block) -> None:
        if self.marker_mode and any(_PASS_MARKER.match(c) for c in b.comments):
            self.marker_pending = True
        groups: dict[str, str] = {}
        for code in b.g:
            if code in _G_REFUSED:
                raise self.fail(f'unsupported G{code}: {_G_REFUSED[code]}')
            group = _G_GROUP.get(code)
            if group is None:
                raise self.fail(f'unsupported G-code G{code}')
            if group in groups:
                raise self.fail(f'G{groups[group]} and G{code} on one line (both '
                                f'{group})')
            groups[group] = code
        mgroups: dict[str, str] = {}
        for code in b.m:
            if code in _M_REFUSED:
                raise self.fail(f'unsupported M{code}: {_M_REFUSED[code]}')
            group = _M_GROUP.get(code)
            if group is None:
                raise self.fail(f'unsupported M-code M{code}')
            if group in mgroups and not {mgroups[group], code} <= {'7', '8'}:
                raise self.fail(f'M{mgroups[group]} and M{code} on one line (both {group})')
            mgroups[group] = code
        w = b.words
        # Units first: the line's numbers are read in the units it selects.
        if 'units' in groups:
            self.units = MM if groups['units'] == '21' else INCH
        if 'F' in w:
            if w['F'] < 0:
                raise self.fail(f'negative feed F{w["F"]:g}')
            self.feed = w['F'] * self._unit() / 60.0
        if 'S' in w:
            if w['S'] < 0:
                raise self.fail(f'negative spindle speed S{w["S"]:g}')
            self.speed = w['S'] * RPM
        if 'T' in w:
            self._select_tool(w['T'])
        if mgroups.get('tool change') == '6':
            if self.selected is None:
                raise self.fail('M6 without a tool: give T<n> (on this line or before)')
            self._change_tool(self.selected)
        spindle = mgroups.get('spindle')
        if spindle is not None:
            self.spindle = {'3': 'cw', '4': 'ccw', '5': 'off'}[spindle]
            if spindle == '4' and not any('M4' in x for x in self.warnings):
                self.warnings.append(f'line {b.line}: M4 (counterclockwise spindle): the '
                                     'force model takes up or down milling from the '
                                     "config's operation.milling_mode")
        if groups.get('non-modal') == '4':
            if 'P' not in w or w['P'] < 0:
                raise self.fail('G4 dwell needs P, the time in seconds (P >= 0)')
            self.dwell += w['P']
        elif 'P' in w and groups.get('path control') != '64':
            raise self.fail(f'P{w["P"]:g} here has no meaning (P goes with G4 dwell or G64)')
        if 'plane' in groups:
            self.plane = groups['plane']
        length = groups.get('tool length')
        if 'H' in w and length != '43':
            raise self.fail('H (tool length offset) goes with G43')
        if length == '43' and 'H' in w and int(w['H']) != self.tool_number:
            raise self.fail(f'G43 H{w["H"]:g} is not the loaded tool T{self.tool_number} '
                            '(positions are the tool tip: H must be the loaded tool)')
        if 'distance' in groups:
            self.absolute = groups['distance'] == '90'
        if 'arc distance' in groups:
            self.arc_absolute = groups['arc distance'] == '90.1'
        if 'motion' in groups:
            self.motion = None if groups['motion'] == '80' else groups['motion']
        axes = [a for a in _AXES if a in w]
        offsets = [o for o in _OFFSETS + 'R' if o in w]
        if axes or offsets:
            if self.motion is None:
                raise self.fail(f'{", ".join(axes + offsets)} without a motion mode: give G0, '
                                'G1, G2 or G3')
            if offsets and self.motion not in ('2', '3'):
                raise self.fail(f'{", ".join(offsets)} only go with arcs (G2, G3)')
            self.move(axes, w)
        if mgroups.get('stop') in ('2', '30'):
            self.ended = True

    # --- state -------------------------------------------------------------------------

    def _unit(self) -> float:
        if self.units is None:
            self.units = MM
            self.warnings.append(f'line {self.block.line if self.block else 0}: no G20/G21 '
                                 'before the first number with a unit: millimetres (G21) '
                                 'assumed')
        return self.units

    def _select_tool(self, value: float) -> None:
        if value != int(value) or value < 0:
            raise self.fail(f'T{value:g} is not a tool number')
        number = int(value)
        if self.tools is None:
            raise self.fail(f'T{number}: no tool table given (--tools TOOLS.yaml)')
        if number not in self.tools:
            raise self.fail(f'unknown tool T{number}: {self.tools.source} has '
                            f'{self.tools.describe()}')
        self.selected = number

    def _change_tool(self, number: int) -> None:
        if (self.first_cut_tool is not None and number != self.first_cut_tool):
            raise self.fail(f'a second tool (T{number} after T{self.first_cut_tool} cut): a '
                            'ToolPath has one tool; split the program at the tool change')
        self.tool_number = number

    @property
    def tool(self) -> Tool | None:
        if self.tool_number is None or self.tools is None:
            return None
        return self.tools[self.tool_number]

    def _points_of(self, tool: Tool) -> np.ndarray:
        key = repr((tool.diameter, tool.flute_length, tool.corner_radius))
        if key not in self._tool_points:
            self._tool_points[key] = tool_points(tool, FACET_TOLERANCE)
        return self._tool_points[key]

    # --- motion ------------------------------------------------------------------------

    def move(self, axes: list[str], w: dict[str, float]) -> None:
        unit = self._unit()
        start = self.position.copy()
        end = start.copy()
        for a in axes:
            i = _AXES.index(a)
            if self.absolute:
                end[i] = w[a] * unit
            elif math.isnan(start[i]):
                raise self.fail(f'incremental {a} (G91) with the {a} position not known: '
                                'position the tool absolutely (G90 G0) first')
            else:
                end[i] = start[i] + w[a] * unit
        rapid = self.motion == '0'
        if np.any(np.isnan(start)):
            if not rapid:
                raise self.fail('the start of this feed move is not known: position the tool '
                                'with G0 X.. Y.. Z.. first')
            self.position = end
            if not np.any(np.isnan(end)):
                self._waypoint(end, False, 0.0, 0.0)       # the path starts here
            return
        if rapid:
            self.position = end
            self._waypoint(end, False, self.rapid_rate, float(np.linalg.norm(end - start)))
            return
        pieces = (self._arc(start, end, w, unit) if self.motion in ('2', '3')
                  else [(end, float(np.linalg.norm(end - start)))])
        if not any(length > 0 for _, length in pieces):
            self.position = end
            return
        if self.feed is None or not self.feed > 0:
            raise self.fail('feed move without a feed rate: give F (units per minute, G94) '
                            'on this line or before')
        tool = self.tool
        if tool is None:
            raise self.fail('feed move with no tool loaded: T<n> M6 first')
        previous = start
        for point, length in pieces:
            cuts = self._cuts(tool, previous, point)
            if cuts and (self.spindle == 'off' or not self.speed > 0):
                raise self.fail('feed move into the workpiece with the spindle stopped: M3 '
                                '(or M4) with S > 0 first')
            if cuts:
                self._first_cut()
            self._waypoint(point, cuts, self.feed, length)
            previous = point
        self.position = end

    def _first_cut(self) -> None:
        assert self.feed is not None
        if self.first_cut is None:
            self.first_cut_tool = self.tool_number
            self.first_cut = (self.feed, self.speed)
        elif self.speed != self.first_cut[1] and self.speed_change is None:
            self.speed_change = (f'line {self.block.line if self.block else 0}: the spindle '
                                 f'speed changes to {self.speed / RPM:g} rpm after '
                                 f'{self.first_cut[1] / RPM:g} rpm: the ToolPath carries the '
                                 "one that cuts longest; clamps and synth use each pass's own")
            self.warnings.append(self.speed_change)

    def _cuts(self, tool: Tool, a: np.ndarray, b: np.ndarray) -> bool:
        """Does the tool's sweep from ``a`` to ``b`` (work coordinates) meet the blank?"""
        pts = self._points_of(tool)
        fa, fb = a + self.offset, b + self.offset
        lo, hi = self.blank_box
        if (np.any(np.minimum(fa, fb) + pts.min(axis=0) > hi)
                or np.any(np.maximum(fa, fb) + pts.max(axis=0) < lo)):
            return False
        chip = self.blank ^ tool_sweep(pts, fa, fb)
        return not chip.is_empty() and chip.volume() > EMPTY_VOLUME

    def _waypoint(self, point: np.ndarray, cutting: bool, rate: float, length: float) -> None:
        if self.points:
            if length <= 0.0:
                return
            t = self.times[-1] + self.dwell + length / rate
        else:
            t = 0.0
        self.dwell = 0.0
        self.points.append(point + self.offset)
        self.times.append(t)
        self.cutting.append(cutting)
        self.feeds.append(rate)
        self.speeds.append(self.speed if self.spindle != 'off' else 0.0)
        self.lines.append(self.block.line if self.block else 0)
        self.markers.append(self.marker_pending)
        self.marker_pending = False

    def _arc(self, start: np.ndarray, end: np.ndarray, w: dict[str, float],
             unit: float) -> list[tuple[np.ndarray, float]]:
        """The chords of a G2/G3 arc from ``start`` to ``end``: (end point, arc length)."""
        a, b, n = _PLANES[self.plane]
        names = ''.join(_OFFSETS[i] for i in sorted((a, b)))
        wrong = [o for o in _OFFSETS if o in w and _OFFSETS.index(o) == n]
        if wrong:
            raise self.fail(f'{wrong[0]} is not in the G{self.plane} plane (its arcs take '
                            f'{names[0]} and {names[1]})')
        ccw = self.motion == '3'
        s = np.array([start[a], start[b]])
        e = np.array([end[a], end[b]])
        chord = e - s
        distance = float(np.linalg.norm(chord))
        given = [o for o in (_OFFSETS[a], _OFFSETS[b]) if o in w]
        if 'R' in w:
            if given:
                raise self.fail('an arc takes R or I/J/K, not both')
            radius = abs(w['R']) * unit
            if distance < _SAME_POINT:
                raise self.fail('an R arc cannot be a full circle (its end is its start): '
                                'give the centre with I/J/K')
            half = distance / 2.0
            if radius < half - ARC_RADIUS_TOLERANCE:
                raise self.fail(f'arc radius R{abs(w["R"]):g} ({radius * 1e3:.4g} mm) does '
                                f'not reach the end point: half the distance to it is '
                                f'{half * 1e3:.4g} mm')
            h = math.sqrt(max(radius * radius - half * half, 0.0))
            left = np.array([-chord[1], chord[0]]) / distance
            side = 1.0 if (ccw == (w['R'] > 0)) else -1.0
            center = s + chord / 2.0 + side * h * left
            r0 = r1 = radius
        else:
            if not given:
                raise self.fail(f'arc without a centre or radius: give {names[0]}/{names[1]} '
                                '(centre) or R')
            if self.arc_absolute:
                if len(given) < 2:
                    raise self.fail(f'G90.1 (absolute arc centre) needs both {names[0]} and '
                                    f'{names[1]}')
                center = np.array([w[_OFFSETS[a]], w[_OFFSETS[b]]]) * unit
            else:
                center = s + np.array([w.get(_OFFSETS[a], 0.0),
                                       w.get(_OFFSETS[b], 0.0)]) * unit
            r0 = float(np.linalg.norm(s - center))
            r1 = float(np.linalg.norm(e - center))
            if r0 <= 0.0:
                raise self.fail('arc centre at its start point (zero radius)')
            if abs(r1 - r0) > ARC_RADIUS_TOLERANCE:
                raise self.fail(f'the end point is not on the arc: radius {r0 * 1e3:.4f} mm at '
                                f'the start, {r1 * 1e3:.4f} mm at the end (they may differ by '
                                f'{ARC_RADIUS_TOLERANCE * 1e3:g} mm)')
        a0 = math.atan2(s[1] - center[1], s[0] - center[0])
        a1 = math.atan2(e[1] - center[1], e[0] - center[0])
        if distance < _SAME_POINT:
            sweep = 2.0 * math.pi
        elif ccw:
            sweep = (a1 - a0) % (2.0 * math.pi)
        else:
            sweep = (a0 - a1) % (2.0 * math.pi)
        sweep = sweep if ccw else -sweep
        rmax = max(r0, r1)
        half_angle = math.acos(max(-1.0, 1.0 - self.chord_tolerance / rmax))
        count = max(int(math.ceil(abs(sweep) / (2.0 * half_angle) - 1e-9)),
                    int(math.ceil(abs(sweep) / (math.pi / 2.0) - 1e-9)), 1)
        rise = end[n] - start[n]
        pieces = []
        for k in range(1, count + 1):
            f = k / count
            if k == count:
                point = end.copy()
            else:
                angle = a0 + sweep * f
                radius = r0 + (r1 - r0) * f
                point = start.copy()
                point[a] = center[0] + radius * math.cos(angle)
                point[b] = center[1] + radius * math.sin(angle)
                point[n] = start[n] + rise * f
            mean = r0 + (r1 - r0) * (f - 0.5 / count)
            pieces.append((point, math.hypot(mean * abs(sweep) / count, rise / count)))
        return pieces

    # --- result ------------------------------------------------------------------------

    def result(self, operation_id: str, offset_source: str) -> Program:
        if len(self.points) < 2:
            raise GCodeError(self.source, self.block.line if self.block else 0,
                             self.block.text if self.block else '',
                             'the program moves the tool through fewer than two known '
                             'positions: nothing to cut')
        pts = np.array(self.points)
        cutting = np.array(self.cutting)
        passes = assign_passes(pts, cutting, np.array(self.markers) if self.marker_mode
                               else None)
        number = self.tool_number if self.first_cut_tool is None else self.first_cut_tool
        tool = self.tools[number] if number is not None and self.tools is not None else None
        if tool is None:
            raise GCodeError(self.source, self.block.line if self.block else 0,
                             self.block.text if self.block else '',
                             'no tool was loaded (T<n> M6): the tool path needs its tool')
        feed, speed = _nominal(pts, cutting, np.array(self.feeds), np.array(self.speeds),
                               (self.feed or 0.0, self.speed))
        if self.first_cut is None:
            self.warnings.append('no feed move enters the workpiece: the program removes '
                                 'nothing')
        path = ToolPath(operation_id, tool, float(speed), float(feed), pts[:, 0].copy(),
                        pts[:, 1].copy(), pts[:, 2].copy(), np.array(self.times),
                        passes.astype(np.uint32), cutting)
        path.validate()
        return Program(self.source, path, np.array(self.feeds), np.array(self.speeds),
                       np.array(self.lines), self.offset.copy(), offset_source,
                       self.chord_tolerance, self.warnings)


def _nominal(points: np.ndarray, cutting: np.ndarray, feeds: np.ndarray, speeds: np.ndarray,
             default: tuple[float, float]) -> tuple[float, float]:
    """The ToolPath's nominal feed rate [m/s] and spindle speed [rad/s]: each the value
    that cuts the longest distance (``default`` when nothing cuts)."""
    moves = np.flatnonzero(cutting)
    if moves.size == 0:
        return default
    lengths = np.linalg.norm(points[moves] - points[moves - 1], axis=1)

    def longest(values: np.ndarray) -> float:
        totals: dict[float, float] = {}
        for v, length in zip(values[moves], lengths, strict=True):
            totals[float(v)] = totals.get(float(v), 0.0) + float(length)
        return max(totals, key=lambda v: totals[v])
    return longest(feeds), longest(speeds)


def _comments(lines: list[str]) -> list[str]:
    """Every comment text in the program, for the pass-marker check (no refusals)."""
    out = []
    for text in lines:
        out += re.findall(r'\(([^)]*)\)', text)
        if ';' in text:
            out.append(text.split(';', 1)[1])
    return out


def assign_passes(points: np.ndarray, cutting: np.ndarray,
                  markers: np.ndarray | None = None) -> np.ndarray:
    """The pass of every waypoint (0: the start; 1-based after).

    Without markers, a pass is a run of cutting moves with the air moves that lead to it;
    the air moves straight after a cut that only lift the tool (+Z) stay in the pass they
    leave (the retract). With ``markers`` (a ``(PASS ...)`` comment before the waypoint's
    line), a marker starts a new pass at the next move, unless the pass so far has no
    cutting move (no empty passes). Either way, air moves after the last cut belong to the
    last pass."""
    n = len(points)
    passes = np.zeros(n, dtype=np.int64)
    p, has_cut, lifting = 1, False, False
    for i in range(1, n):
        c = bool(cutting[i])
        if markers is not None:
            if markers[i] and has_cut:
                p, has_cut = p + 1, False
        elif not c and has_cut:
            step = points[i] - points[i - 1]
            up = step[2] > 0 and abs(step[0]) < 1e-12 and abs(step[1]) < 1e-12
            if not (lifting and up):
                p, has_cut, lifting = p + 1, False, False
        passes[i] = p
        if c:
            has_cut, lifting = True, True
    if n > 1 and not has_cut and p > 1:
        passes[passes == p] = p - 1          # trailing air moves: the last pass's
    return passes
