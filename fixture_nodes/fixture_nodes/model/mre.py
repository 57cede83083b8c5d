"""Material-removal-effect levels MRE0..MRE5 (thesis Section 5.5, Table 5.5).

Each level adds one sub-effect of material removal to the model of the previous one:

====  =====================================================================================
MRE0  material removal not considered: the uncut part's [M], C.G., frame and [K]
MRE1  + change of mass and moments of inertia (principal moments of the current part,
      in the uncut part's principal axes, about the uncut part's C.G.)
MRE2  + change of the C.G. and of the orientation of the (xyz) frame: the current
      inertia tensor about the current C.G., and [S] about the current C.G. (3.21)
MRE3  + rate of change of inertia [dM/dt] (3.6, 3.8)
MRE4  + change of contact compliance: the static model (3.19) re-solved with the
      current weight and geometry, so the contact stiffness (3.28) follows
MRE5  + workpiece structural compliance at the contacts by FE (Section 5.4), in series
      (3.27)
====  =====================================================================================

Below MRE4 the contact stiffness comes from the static solution of the uncut part; the
configuration matrix that maps it into [K] (3.26) is taken about the C.G. the level uses."""

from __future__ import annotations

import dataclasses

import numpy as np

MRE_LEVELS = {
    0: 'material removal not considered',
    1: '+ mass and moments of inertia',
    2: '+ C.G. and (xyz) frame orientation',
    3: '+ rate of change of inertia [dM/dt]',
    4: '+ contact compliance (static model re-solved)',
    5: '+ workpiece structural compliance (FE)',
}


def check_level(level: int) -> int:
    """The level as an int in 0..5, or ValueError naming the choices."""
    if isinstance(level, bool) or int(level) != level or not 0 <= int(level) <= 5:
        raise ValueError(f'MRE level must be an integer 0..5 (thesis Table 5.5), got {level!r}')
    return int(level)


def level_states(level: int, initial, current):
    """(dynamic, static) mass states of MRE ``level``: the part whose [M], [dM/dt] and C.G.
    enter the dynamic model (3.8), and the part whose weight and C.G. enter the static
    model (3.19). ``initial`` and ``current`` are the
    :class:`~fixture_nodes.model.mechanics.system.MassState` of the uncut and the current
    workpiece."""
    level = check_level(level)
    static = current if level >= 4 else initial
    if level == 0:
        dynamic = dataclasses.replace(initial, mass_rate=0.0,
                                      inertia_rate=np.zeros((3, 3)))
    elif level == 1:
        axes = np.linalg.eigh(initial.inertia)[1]
        moments = np.linalg.eigvalsh(current.inertia)
        dynamic = dataclasses.replace(initial, mass=current.mass,
                                      inertia=axes @ np.diag(moments) @ axes.T,
                                      mass_rate=0.0, inertia_rate=np.zeros((3, 3)))
    elif level == 2:
        dynamic = dataclasses.replace(current, mass_rate=0.0, inertia_rate=np.zeros((3, 3)))
    else:
        dynamic = current
    return dynamic, static
