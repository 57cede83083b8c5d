"""The text report of a replay."""

from __future__ import annotations

import numpy as np

from fixture_nodes.analysis.replay_check import ReplayResult


def format_report(r: ReplayResult) -> str:
    lines = [f'replay of {r.bag} ({r.config_name}): {r.bag_duration:.3f} s of data in '
             f'{r.wall_time:.1f} s wall ({r.bag_duration / max(r.wall_time, 1e-9):.2f} x real '
             f'time); {r.samples_in} wrench samples in, {r.samples_out} motion samples out, '
             f'{r.windows} margin windows',
             '  worst values over the run (eq. 3.1; > 0 is unstable):',
             f'  {"contact":<8} {"lift-off [um]":>14} {"slip [N]":>10}']
    for name, lv, sv in zip(r.contacts, r.worst_liftoff, r.worst_slip, strict=True):
        flag = '  LIFT-OFF' if lv > 0 else ('  SLIP' if sv > 0 else '')
        lines.append(f'  {name:<8} {lv * 1e6:14.2f} {sv:10.1f}{flag}')
    if r.events:
        lines.append('  instability events (first window per contact and kind):')
        for e in r.events:
            value = f'{e.value * 1e6:.2f} um' if e.kind == 'liftoff' else f'{e.value:.1f} N'
            lines.append(f'    t = {e.time:8.4f} s  {e.kind:<8} at {e.contact:<4} ({value})')
    elif r.windows:
        lines.append(f'  no instability: every contact stuck in every one of the {r.windows} '
                     f'windows')
    else:
        lines.append('  NO RESULT: no margin window was evaluated')
    for text in r.rejected[:10]:
        lines.append(f'  rejected: {text}')
    if len(r.rejected) > 10:
        lines.append(f'  ... and {len(r.rejected) - 10} more rejected messages')
    if r.rms_measured is not None and r.rms_predicted is not None:   # set together
        rel = np.abs(r.rms_predicted - r.rms_measured) / r.rms_measured
        lines.append('  RMS acceleration at the accelerometer [m/s^2] (x, y, z): measured '
                     + ', '.join(f'{v:.3f}' for v in r.rms_measured) + '; predicted '
                     + ', '.join(f'{v:.3f}' for v in r.rms_predicted) + '; difference '
                     + ', '.join(f'{v * 100:.1f} %' for v in rel))
    if r.output_bag is not None:
        lines.append(f'  node outputs recorded to {r.output_bag}')
    return '\n'.join(lines)
