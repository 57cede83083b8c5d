"""The three forms of the stability criteria (eq. 3.1) on the Chapter 3 and Chapter 6
examples, under each static variant (eq. 3.19), from rest and in the steady state.

- ``thesis``: eq. 3.1 as written (k_z |Delta_z| in the slip term; lift-off when the part
  has moved by the static Hertz approach delta_z);
- ``force``: the contact forces linearised about the static state (N = P - k_z d_z,
  T = Q - k_t d_t); lift-off at d_z = P / k_z = 2/3 delta_z for a Hertz contact;
- ``hertz``: the exact Hertz normal force N = P (1 - d_z / delta_z)^(3/2) (element spring
  in series) with the linear tangential force; lift-off at d_z = delta_z (+ the element's
  share).

At rest the three agree on lift-off only for thesis and hertz (the force form opens at
2/3 of the approach), and on slip only for force and hertz (|Q| - mu P); the thesis form
keeps about 0.5 mu P more. Printed: worst lift-off [um] and slip [N] over the contacts at
rest and over two tool revolutions (from rest and steady state, 5 % modal damping, which
the steady state needs near these resonances). docs/mechanics.md has the table.
Run: ``python docs/examples/criteria_forms.py``.
"""

import numpy as np

from fixture_nodes.model import (
    FixtureModel,
    load_config,
    MillingCondition,
    simulate_operation,
    StaticModelError,
)
from fixture_nodes.model.config import CRITERIA, STATIC_VARIANTS
from fixture_nodes.resources import config_dir

EXAMPLES = {'Ch. 3 first pass (7,861 / 5,527 N)': 'deng2006_ch3.yaml',
            'Ch. 6 case 1 (layout 1, 3,000 N, mu 0.25, 12,000 rpm)': 'deng2006_ch6_layout1.yaml'}
ZETA = 0.05

for title, file in EXAMPLES.items():
    config = load_config(config_dir() / file)
    condition = MillingCondition.from_operation(config.operation)
    point = config.operation.machining_point
    print(f'{title}: worst lift-off [um] / slip [N] over the contacts (> 0 unstable), '
          f'zeta {ZETA:g}')
    print(f'  {"static":<13} {"form":<7} {"at rest":>16} {"from rest":>16} '
          f'{"steady state":>16}')
    for variant in STATIC_VARIANTS:
        try:
            model = FixtureModel(config, static_variant=variant, damping_ratio=ZETA)
        except StaticModelError as exc:     # the variant cannot hold the part
            print(f'  {variant:<13} static model failed: {exc}')
            continue
        runs = {mode: simulate_operation(model, condition, point, revolutions=2,
                                         steady_state=mode == 'steady')
                for mode in ('rest', 'steady')}
        rest_values = {}
        for form in CRITERIA:
            crit = model.criteria(form)
            rest = crit.evaluate(np.zeros((1, 6)))
            rest_values[form] = rest
            cells = [f'{rest.liftoff.max() * 1e6:7.2f} / {rest.slip.max():6.0f}']
            for mode in ('rest', 'steady'):
                m = crit.evaluate(runs[mode].motion)
                cells.append(f'{m.liftoff.max() * 1e6:7.2f} / {m.slip.max():6.0f}')
            print(f'  {variant:<13} {form:<7} ' + ' '.join(f'{c:>16}' for c in cells))
        st = model.static
        k_z = model.local_stiffness[:, 2]
        # At rest: thesis and hertz lift-off values are -delta_z (hertz adds the element's
        # share P e); force's is -P / k_z, 2/3 of delta_z for a pure Hertz contact.
        np.testing.assert_allclose(rest_values['thesis'].liftoff,
                                   -st.contact_deformation[:, 2])
        np.testing.assert_allclose(rest_values['force'].liftoff, -st.normal_force / k_z)
        assert np.all(rest_values['hertz'].liftoff <= rest_values['thesis'].liftoff + 1e-15)
        ratio = (st.normal_force / k_z) / st.contact_deformation[:, 2]
        assert np.all((ratio > 0.66) & (ratio < 0.70)), ratio
        # Slip at rest: force and hertz both give |Q| - mu P.
        reserve = np.hypot(*st.tangential_force.T) - model.friction * st.normal_force
        np.testing.assert_allclose(rest_values['force'].slip, reserve, atol=1e-6)
        np.testing.assert_allclose(rest_values['hertz'].slip, reserve, atol=1e-6)
        # The steady state repeats every revolution; from rest it is a transient.
        steady = runs['steady'].motion
        per_rev = condition.tool.flutes * 64
        np.testing.assert_allclose(steady[per_rev:2 * per_rev], steady[:per_rev])
    print()
