"""toolpath_publisher: the tool path of the NC program the machine runs, for a live cell.

Reads the G-code file of parameter ``program`` with its tool table (``tools``) on the
fixture of ``fixture_config`` (:func:`fixture_nodes.model.machining.gcode.read_program`:
the blank for the cutting test, ``operation.work_offset`` unless ``work_offset`` [m] is
set) and publishes the ToolPath on ``/cell/tool/path`` (fixture_msgs/ToolPath, transient
local: the geometry, dynamics and clamp planner nodes get it whenever they start), stamped
at the node's clock when it was read, and ``/diagnostics``.

Setting ``program`` (or ``tools``, ``work_offset``, ``chord_tolerance``) reads the new
program before the parameter is accepted: a refused program (its file, line, text and the
reason) refuses the set, and the path published before stays. A program refused at start
publishes nothing and the node says why (ERROR).
"""

from __future__ import annotations

from rcl_interfaces.msg import SetParametersResult
from rclpy.parameter import Parameter

from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.ros import (
    CellNode,
    ERROR,
    LATCHED,
    OK,
    ParameterSchema,
    toolpath_to_msg,
    WARN,
)

PROGRAM_PARAMETERS = ('program', 'tools', 'work_offset', 'chord_tolerance')


class ToolPathPublisher(CellNode):

    def __init__(self, **kwargs):
        super().__init__('toolpath_publisher', 'NC program', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.config = self.load_fixture_config()
        self.values = {name: getattr(self, name) for name in PROGRAM_PARAMETERS}
        self.pub = self.create_publisher(ToolPathMsg, 'cell/tool/path', LATCHED)
        self.published: object = None   # the Program published (self.program: the parameter)
        self._pending = None           # read by the on-set check, published after the set
        self.add_on_set_parameters_callback(self._check)
        self.add_post_set_parameters_callback(self._apply)
        if self.config is None:
            return
        if not self.values['program']:
            self.diagnostics.set(WARN, 'no program: set the parameter program (and tools)')
            return
        try:
            program = self.read(self.values)
        except ValueError as exc:
            self.diagnostics.set(ERROR, f'program refused, nothing published: {exc}')
            return
        self.publish(program)

    def read(self, values: dict):
        """The Program of ``values`` (ValueError, GCodeError or ToolTableError naming the
        problem)."""
        import numpy as np

        from fixture_nodes.model.machining.gcode import read_program
        from fixture_nodes.model.machining.tooltable import load_tool_table
        if self.config is None:
            raise ValueError('no fixture config (parameter fixture_config)')
        tools = load_tool_table(values['tools']) if values['tools'] else None
        offset = values['work_offset'] or None     # unset or []: from the config
        if offset is not None and len(offset) != 3:
            raise ValueError(f'work_offset: expected 3 numbers [m], got {len(offset)}')
        return read_program(values['program'], tools, self.config,
                            None if offset is None else np.asarray(offset, dtype=float),
                            values['chord_tolerance'])

    def publish(self, program) -> None:
        msg = toolpath_to_msg(program.toolpath)
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub.publish(msg)
        self.published = program
        path = program.toolpath
        o = program.work_offset
        values = dict(program=self.values['program'], operation=path.operation_id,
                      waypoints=len(path.x), passes=program.passes,
                      work_offset=f'[{o[0]:g}, {o[1]:g}, {o[2]:g}] m '
                                  f'({program.work_offset_source})',
                      warnings='; '.join(program.warnings) or 'none')
        text = (f'published {path.operation_id}: {len(path.x)} waypoints, {program.passes} '
                f'passes, {path.time_from_start[-1]:.1f} s')
        self.diagnostics.set(WARN if program.warnings else OK,
                             text + (f'; warning: {program.warnings[0]}' if program.warnings
                                     else ''), **values)

    # --- parameters --------------------------------------------------------------------

    def _check(self, params: list[Parameter]) -> SetParametersResult:
        """Read the program the new values name; refuse the set when it is refused."""
        changed = {p.name: p.value for p in params if p.name in PROGRAM_PARAMETERS}
        if not changed:
            return SetParametersResult(successful=True)
        values = {**self.values, **changed}
        if not values['program']:
            self._pending = None
            return SetParametersResult(successful=True)
        try:
            self._pending = self.read(values)
        except ValueError as exc:
            self._pending = None
            previous = (f'; still publishing {self.published.toolpath.operation_id}'
                        if self.published is not None else '')
            self.diagnostics.set(WARN, f'program refused: {exc}{previous}')
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply(self, params: list[Parameter]) -> None:
        changed = {p.name: p.value for p in params if p.name in PROGRAM_PARAMETERS}
        if not changed:
            return
        self.values.update(changed)
        pending, self._pending = self._pending, None
        if pending is not None:
            self.publish(pending)


main = ToolPathPublisher.main


if __name__ == '__main__':
    main()
