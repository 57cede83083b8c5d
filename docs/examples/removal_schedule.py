"""Material removal of the Chapter 3 step (thesis Sections 3.5, 3.6.1) and its closed form.

The step is 254 mm wide and 150 mm deep, milled along Y from the +X edge of the 300 mm
block in 20 passes of 12.7 mm per 5 mm level: 600 passes. The geometric model cuts each
path segment out of the manifold3d solid and tabulates mass, CG and inertia after every
increment (here one increment per segment, ``increment=1.0``: one row per pass and move).
A flat end mill moving straight along Y leaves flat walls, so the remaining part is the
block minus a box, and its mass and CG have a closed form.
Run: ``python docs/examples/removal_schedule.py`` (about a second).
"""

import numpy as np

from fixture_nodes.model import load_config
from fixture_nodes.model.machining import build_schedule, step_milling
from fixture_nodes.resources import config_dir

config = load_config(config_dir() / 'deng2006_ch3.yaml')
op = config.operation
width, depth = 0.254, 0.150                      # [m] the step
path = step_milling(config, width, depth, stepover=op.radial_depth,
                    depth_per_level=op.axial_depth)
schedule = build_schedule(config, path, increment=1.0)

rows = schedule.pass_rows()                      # pass -> row at the end of that pass
print(f'{path.operation_id}: {int(path.pass_index.max())} passes, {len(schedule)} rows')
print(f'{"pass":>5} {"mass [kg]":>10} {"removed":>8} {"CG x, y, z [mm]":>24}')
for p in (1, 20, 100, 300, 600):
    i = rows[p]
    cg = schedule.center_of_mass[i] * 1e3
    print(f'{p:>5} {schedule.mass[i]:10.3f} {schedule.removed_fraction[i] * 100:7.2f}% '
          f'{cg[0]:8.2f} {cg[1]:7.2f} {cg[2]:8.2f}')

# Closed form: the block (300 mm cube at the origin) minus the box the step removes,
# x in [150 - 254, 150] mm, all of y, z in [0, 150] mm.
size = config.workpiece.shape.size
density = config.workpiece.material.density
v_block = float(np.prod(size))
v_step = width * size[1] * depth
c_step = np.array([size[0] / 2 - width / 2, 0.0, size[2] / 2 - depth / 2])
mass = density * (v_block - v_step)
cg = -v_step * c_step / (v_block - v_step)      # the block's first moment is zero
print(f'final: {schedule.mass[-1]:.4f} kg (closed form {mass:.4f}), removed '
      f'{schedule.removed_fraction[-1] * 100:.2f} % (closed form {v_step / v_block * 100:.2f} %;'
      ' thesis: about 43 %)')
assert abs(schedule.removed_fraction[-1] - v_step / v_block) < 1e-9
assert abs(schedule.mass[-1] - mass) < 1e-9 * mass
assert np.allclose(schedule.center_of_mass[-1], cg, atol=1e-9)
# The inertia tensor about the CG: each box about its own centre (m/12 (b^2 + c^2) ...),
# moved to the origin, subtracted, and moved to the CG (parallel axes).
def box_inertia(m, dims, centre):
    own = m / 12 * np.diag([dims[1] ** 2 + dims[2] ** 2, dims[0] ** 2 + dims[2] ** 2,
                            dims[0] ** 2 + dims[1] ** 2])
    return own + m * (centre @ centre * np.eye(3) - np.outer(centre, centre))


step_dims = np.array([width, size[1], depth])
inertia = (box_inertia(density * v_block, size, np.zeros(3))
           - box_inertia(density * v_step, step_dims, c_step)
           - mass * (cg @ cg * np.eye(3) - np.outer(cg, cg)))
print('inertia about the CG [kg m^2]: diagonal',
      ', '.join(f'{v:.4f}' for v in np.diag(schedule.inertia[-1])),
      f'(closed form {", ".join(f"{v:.4f}" for v in np.diag(inertia))}), '
      f'Ixz {schedule.inertia[-1][0, 2]:.4f} ({inertia[0, 2]:.4f})')
assert np.allclose(schedule.inertia[-1], inertia, atol=1e-9 * np.abs(inertia).max())
# Material only ever goes: the mass never increases along the path.
assert np.all(np.diff(schedule.mass) <= 1e-12)
