"""Reading a committed bag's wrench, and what the mean cutting force says.

``bags/ch3-first-pass`` is a synthetic recording of the Chapter 3 first pass: 10 kHz
dynamometer batches with runout (15 µm) and sensor noise (1 % of the peak), made by the
truth model (docs/bags.md). ``read_wrench`` decodes it with rosbags and the fixture_msgs
definitions (no ROS needed). Averaged over whole tool revolutions, runout only moves load
between the flutes and the noise averages out, so once the tool is fully engaged the
recorded mean force equals the mechanistic model's mean force for the sidecar's cutting
condition. Run: ``python docs/examples/read_bag_wrench.py``.
"""

import math
import pathlib

import numpy as np

from fixture_nodes.bag import find_sidecar, load_sidecar, read_wrench
from fixture_nodes.model import load_config, milling_forces, MillingCondition
from fixture_nodes.resources import config_dir

bag = pathlib.Path(__file__).resolve().parents[2] / 'bags' / 'ch3-first-pass'
sidecar = load_sidecar(find_sidecar(bag))
times, force, torque, frame = read_wrench(bag)
t = times - times[0]                             # [s] since the first sample
rate = sidecar['sample_rates_Hz']['wrench_batch']
print(f'{bag.name}: {len(t)} wrench samples in frame {frame!r}, {t[-1] + 1 / rate:.3f} s '
      f'at {rate:.0f} Hz; peak |F| per axis ' + ', '.join(f'{v:.0f}' for v in
                                                       np.abs(force).max(axis=0)) + ' N')
assert frame == sidecar['frames']['wrench_batch']
assert len(t) == round(rate * sidecar['duration_s'])

# The cutting condition the bag was made with: the config's operation and the runout.
config = load_config(config_dir() / pathlib.Path(sidecar['config']).name)
op = sidecar['operation']
condition = MillingCondition.from_operation(config.operation, runout=op['runout_m'],
                                            runout_angle=op['runout_angle_rad'])
revolution = 2 * math.pi / condition.spindle_speed          # [s]
model_mean = milling_forces(condition, np.linspace(0, revolution, 2048,
                                                   endpoint=False))[0].mean(axis=0)

# The dynamometer frame turned into the fixture frame (here the rotation is the identity).
force = force @ config.sensors['dynamometer'].rotation.T
# Ten whole revolutions, starting well after the tool is fully engaged.
start = 0.5                                      # [s]
assert start > op['path_time_at_bag_start_s'] + op['full_engagement_from_s']
window = (t >= start) & (t < start + 10 * revolution)
recorded_mean = force[window].mean(axis=0)
error = np.linalg.norm(recorded_mean - model_mean) / np.linalg.norm(model_mean)
print(f'mean force over 10 revolutions from {start} s [N]: recorded '
      + ', '.join(f'{v:.1f}' for v in recorded_mean) + '; model '
      + ', '.join(f'{v:.1f}' for v in model_mean) + f'; difference {error * 100:.2f} %')
assert error < 0.01
