"""Viewer layouts of a cell: the Foxglove layout (3D view, margin plots per contact,
diagnostics, measured against predicted acceleration) for the contacts of a config, and
the RViz config. ``layouts/fixture_cell.foxglove.json`` is the layout of the demo's
config; ``fixture-cell demo`` writes the one of the config it replays beside its outputs.
Plain JSON/YAML text: no Foxglove or RViz library is needed to write them (Foxglove's own
layout API is for its cloud service)."""

from __future__ import annotations

import json

FIXED_FRAME = 'fixture'


def _plot(title: str, paths: list[tuple[str, str]], ylabel: str) -> dict:
    return {
        'title': title,
        'paths': [{'value': value, 'enabled': True, 'timestampMethod': 'headerStamp',
                   'label': label} for value, label in paths],
        'showXAxisLabels': True, 'showYAxisLabels': True, 'showLegend': True,
        'legendDisplay': 'floating', 'showPlotValuesInLegend': False, 'isSynced': True,
        'xAxisVal': 'timestamp', 'sidebarDimension': 240, 'foxglovePanelTitle': title,
        'yAxisLabel': ylabel,
    }


def foxglove_layout(contacts: list[str], namespace: str = '') -> dict:
    """The Foxglove layout (as exported by Foxglove: configById + a mosaic ``layout``) of
    a cell with these contacts (config order), its topics in ``namespace``."""
    ns = namespace.rstrip('/')
    margins = f'{ns}/cell/contacts/margins'
    comparison = f'{ns}/cell/accelerometer/comparison'
    three_d = {
        'cameraState': {'distance': 0.9, 'perspective': True, 'phi': 55.0,
                        'thetaOffset': 35.0, 'targetOffset': [0.0, 0.0, 0.0],
                        'target': [0.0, 0.0, 0.0], 'targetOrientation': [0.0, 0.0, 0.0, 1.0],
                        'fovy': 45.0, 'near': 0.01, 'far': 100.0},
        'followMode': 'follow-pose', 'followTf': FIXED_FRAME,
        'scene': {'transforms': {'showLabel': True, 'axisScale': 0.3}},
        'transforms': {'frame:workpiece': {'visible': True}},
        'topics': {f'{ns}/cell/markers': {'visible': True},
                   f'{ns}/cell/workpiece/mesh': {'visible': True, 'color': '#b3bfccaa'}},
        'layers': {'grid': {'visible': True, 'frameId': FIXED_FRAME, 'size': 1.0,
                            'divisions': 20, 'lineWidth': 1, 'color': '#248eff55',
                            'position': [0, 0, 0], 'rotation': [0, 0, 0],
                            'layerId': 'foxglove.Grid'}},
        'publish': {'type': 'point'}, 'imageMode': {},
    }
    config = {
        '3D!cell': three_d,
        'Plot!liftoff': _plot('lift-off value per contact [m] (eq. 3.1; > 0: lift-off)',
                              [(f'{margins}.liftoff[{i}]', name)
                               for i, name in enumerate(contacts)], 'm'),
        'Plot!slip': _plot('macro-slip value per contact [N] (eq. 3.1; > 0: slip)',
                           [(f'{margins}.slip[{i}]', name) for i, name in enumerate(contacts)],
                           'N'),
        'Plot!accel': _plot('accelerometer RMS [m/s^2]: measured against predicted',
                            [(f'{comparison}.rms_{kind}[{j}]', f'{kind} {axis}')
                             for kind in ('measured', 'predicted')
                             for j, axis in enumerate('xyz')], 'm/s^2'),
        'DiagnosticSummary!cell': {'minLevel': 0, 'pinnedIds': [], 'hardwareIdFilter': '',
                                   'topicToRender': '/diagnostics', 'sortByLevel': True},
        'RawMessages!setpoints': {'topicPath': f'{ns}/cell/clamps/setpoints',
                                  'diffEnabled': False, 'diffMethod': 'custom',
                                  'diffTopicPath': '', 'showFullMessageForDiff': False,
                                  'expansion': 'all'},
    }
    layout = {
        'direction': 'row', 'splitPercentage': 55,
        'first': '3D!cell',
        'second': {
            'direction': 'column', 'splitPercentage': 60,
            'first': {'direction': 'column', 'splitPercentage': 50,
                      'first': 'Plot!liftoff', 'second': 'Plot!slip'},
            'second': {'direction': 'row', 'splitPercentage': 50,
                       'first': {'direction': 'column', 'splitPercentage': 55,
                                 'first': 'Plot!accel', 'second': 'RawMessages!setpoints'},
                       'second': 'DiagnosticSummary!cell'},
        },
    }
    return {'configById': config, 'globalVariables': {}, 'userNodes': {},
            'playbackConfig': {'speed': 1.0, 'messageOrder': 'headerStamp'},
            'layout': layout}


def foxglove_layout_text(contacts: list[str], namespace: str = '') -> str:
    """:func:`foxglove_layout` as the JSON file Foxglove imports."""
    return json.dumps(foxglove_layout(contacts, namespace), indent=2) + '\n'


RVIZ = """\
# RViz 2 config of a fixture cell: fixed frame `fixture`, the TF tree (sensors, contact
# frames, the magnified workpiece pose), the markers of view_node and the workpiece mesh.
#   rviz2 -d $(ros2 pkg prefix --share fixture_nodes)/layouts/fixture_cell.rviz
Panels:
  - Class: rviz_common/Displays
    Name: Displays
  - Class: rviz_common/Time
    Name: Time
Visualization Manager:
  Class: ""
  Displays:
    - Class: rviz_default_plugins/Grid
      Name: Grid
      Enabled: true
      Cell Size: 0.05
      Plane Cell Count: 20
      Reference Frame: fixture
    - Class: rviz_default_plugins/TF
      Name: TF
      Enabled: true
      Show Names: true
      Show Axes: true
      Marker Scale: 0.2
    - Class: rviz_default_plugins/MarkerArray
      Name: Contacts, forces, tool, path, setpoints
      Enabled: true
      Topic:
        Value: /cell/markers
        Depth: 5
        Reliability Policy: Reliable
        Durability Policy: Volatile
        History Policy: Keep Last
    - Class: rviz_default_plugins/Marker
      Name: Workpiece
      Enabled: true
      Topic:
        Value: /cell/workpiece/mesh
        Depth: 1
        Reliability Policy: Reliable
        Durability Policy: Transient Local
        History Policy: Keep Last
  Enabled: true
  Global Options:
    Background Color: 48; 48; 48
    Fixed Frame: fixture
    Frame Rate: 30
  Name: root
  Tools:
    - Class: rviz_default_plugins/MoveCamera
    - Class: rviz_default_plugins/Select
  Value: true
  Views:
    Current:
      Class: rviz_default_plugins/Orbit
      Distance: 0.9
      Focal Point: {X: 0.0, Y: 0.0, Z: 0.0}
      Pitch: 0.6
      Yaw: 0.8
      Target Frame: fixture
      Name: Current View
    Saved: ~
Window Geometry:
  Height: 900
  Width: 1400
"""
