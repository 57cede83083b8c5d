"""Point the ROS wheels' exported CMake files at this interpreter's include paths.

The ros-jazzy-* wheels are built in a manylinux container; their exported CMake targets
(``share/*/cmake/*Export*.cmake``) keep that machine's Python and numpy include
directories (``/opt/python/cp3XY-cp3XY/...``). CMake refuses an imported target whose
include path does not exist, so any colcon build of a message package fails until these
paths are rewritten to the ones of the virtualenv that runs the build.
"""

import pathlib
import re
import sys
import sysconfig

import numpy

BUILD_PREFIX = r'/opt/python/cp3\d+-cp3\d+'
NUMPY_INCLUDE = re.compile(BUILD_PREFIX + r'/lib/python3\.\d+/site-packages/numpy/[^;"\s]*include')
PYTHON_INCLUDE = re.compile(BUILD_PREFIX + r'/include/python3\.\d+')


def main(prefix: str) -> int:
    python_include = sysconfig.get_paths()['include']
    numpy_include = numpy.get_include()
    changed = 0
    for path in pathlib.Path(prefix, 'share').glob('*/cmake/*.cmake'):
        text = path.read_text()
        if '/opt/python/' not in text:
            continue
        new = NUMPY_INCLUDE.sub(numpy_include, text)
        new = PYTHON_INCLUDE.sub(python_include, new)
        if new != text:
            path.write_text(new)
            changed += 1
    left = [p for p in pathlib.Path(prefix, 'share').glob('*/cmake/*.cmake')
            if '/opt/python/' in p.read_text()]
    if left:
        print(f'rewrite_cmake_prefix: unrecognised build paths remain in {left[0]}',
              file=sys.stderr)
        return 1
    print(f'rewrite_cmake_prefix: {changed} CMake export files now use {python_include}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else sys.prefix))
