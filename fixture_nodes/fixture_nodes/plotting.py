"""Every figure of the suite, drawn with matplotlib without a display (Agg) and written as
PNG: the stability margins (thesis Fig. 3.14), the vibration amplitude versus spindle speed
(Fig. 3.10), the MRE prediction errors (Fig. 5.7), the study plots (Figs. 6.6-6.9), the
clamp force search (Fig. 7.6), the replay time series and the 3D view of a replay.
Nothing else in the package draws."""

from __future__ import annotations

import pathlib

import numpy as np


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def save(fig, path, dpi: int = 120) -> None:
    """Lay out, write ``path`` (PNG) and free the figure."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)


def margins_stem(path, names, liftoff, slip, title: str, what: str = 'max') -> None:
    """Lift-off [m] and macro-slip [N] per contact as stems (thesis Fig. 3.14), PNG."""
    plt = pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    idx = np.arange(1, len(names) + 1)
    ax1.stem(idx, np.asarray(liftoff) * 1e6)
    ax1.axhline(0, color='k', lw=0.8)
    ax1.set_ylabel(f'lift-off {what} $\\Delta_z$ [µm]')
    ax2.stem(idx, slip)
    ax2.axhline(0, color='k', lw=0.8)
    ax2.set_ylabel(f'{what} macro-slip [N]')
    ax2.set_xticks(idx, names)
    ax2.set_xlabel('contact')
    fig.suptitle(title)
    save(fig, path)


def harmonic_amplitude(path, name: str, rpm: np.ndarray, amp: np.ndarray,
                       dofs: list[str]) -> None:
    """Steady-state amplitude of the three translations [m] and three rotations [rad]
    (columns of ``amp``, named ``dofs``) versus spindle speed [rpm] (thesis Fig. 3.10)."""
    plt = pyplot()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for j, n in enumerate(dofs[:3]):
        ax1.semilogy(rpm, amp[:, j] * 1e6, label=n)
    for j, n in enumerate(dofs[3:]):
        ax2.semilogy(rpm, amp[:, j + 3] * 1e6, label=n)
    ax1.set_ylabel('translation [µm]')
    ax2.set_ylabel('rotation [µrad]')
    ax2.set_xlabel('spindle speed [rpm]')
    ax1.legend()
    ax2.legend()
    fig.suptitle(f'{name}: vibration amplitude vs spindle speed (Fig. 3.10)')
    save(fig, path)


def mre_errors(path, name: str, table) -> None:
    """Mean |prediction error| of MRE0..MRE5 versus removed volume (thesis Fig. 5.7) from
    an :class:`~fixture_nodes.analysis.mre_table.MRETable`, PNG."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for k in range(6):
        ax.plot(table.removed_fraction * 100, table.mean_abs_error[:, k] * 100, 'o-',
                label=f'MRE{k}')
    ax.set_xlabel('volume removed [%]')
    ax.set_ylabel('mean |prediction error| [%]')
    ax.legend()
    fig.suptitle(f'{name}: prediction errors of MRE0-MRE5 (Fig. 5.7)')
    save(fig, path)


def clamp_search(path, name: str, histories: list[tuple[str, list[float]]]) -> None:
    """Best objective |F| [N] per iteration of each clamp force search (label, history)
    (thesis Fig. 7.6), PNG."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, history in histories:
        ax.plot(np.arange(len(history)), history, marker='.', label=label)
    ax.set_xlabel('iteration (PSO) / line search (ray)')
    ax.set_ylabel('best objective |F| [N] (penalised if unstable)')
    ax.set_yscale('log')
    ax.legend()
    ax.set_title(f'{name}: clamp force search (thesis Fig. 7.6)')
    save(fig, path)


def study_plots(result, directory) -> list[str]:
    """PNG files of thesis Fig. 6.6-6.9 in ``directory``: lift-off and macro-slip per case
    and contact (3-D bars), plus the main effects (factorial) or the sensitivity curves."""
    from fixture_nodes.model import studies as study
    plt = pyplot()
    out = pathlib.Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    spec = result.spec
    ok = [r for r in result.results if not r.error]
    if not ok:
        return []
    names = ok[0].names
    written = []
    fig_no = ('6.6', '6.7') if spec.design == 'factorial' else ('6.8', '6.9')
    for key, unit, scale, label, fig_id in (
            ('liftoff', 'µm', 1e6, 'lift-off', fig_no[0]),
            ('slip', 'N', 1.0, 'macro-slip', fig_no[1])):
        values = np.array([getattr(r, key) * scale if not r.error else
                           np.full(len(names), np.nan) for r in result.results])
        fig = plt.figure(figsize=(9, 6))
        ax = fig.add_subplot(projection='3d')
        nc, nk = values.shape
        xs, ys = np.meshgrid(np.arange(nk), np.arange(nc))
        v = np.nan_to_num(values.ravel())
        colors = np.where(v > 0, 'tab:red', 'tab:blue')
        ax.bar3d(xs.ravel(), ys.ravel(), np.minimum(v, 0), 0.6, 0.6, np.abs(v),
                 color=colors, shade=True)
        ax.set_xticks(np.arange(nk) + 0.3, names)
        ax.set_yticks(np.arange(nc) + 0.3, [str(i + 1) for i in range(nc)])
        ax.set_xlabel('contact')
        ax.set_ylabel('case')
        ax.set_zlabel(f'{label} [{unit}]')
        ax.set_title(f'{spec.name}: {label} check (thesis Fig. {fig_id}; red > 0 unstable)')
        path = out / f'{key}.png'
        save(fig, path)
        written.append(str(path))
    if spec.design == 'factorial':
        effects = study.main_effects(result)
        n = len(effects)
        fig, axes = plt.subplots(2, n, figsize=(3 * n, 5.5), squeeze=False)
        for j, (name, rows) in enumerate(effects.items()):
            lv = [study.format_level(name, r[0]) for r in rows]
            axes[0, j].plot(lv, [r[1] * 1e6 for r in rows], 'o-')
            axes[1, j].plot(lv, [r[2] for r in rows], 'o-', color='tab:red')
            axes[1, j].set_xlabel(study.factor(name).label)
            for ax in axes[:, j]:
                ax.axhline(0, color='k', lw=0.8)
        axes[0, 0].set_ylabel('mean worst lift-off [µm]')
        axes[1, 0].set_ylabel('mean worst macro-slip [N]')
        fig.suptitle(f'{spec.name}: main effects (mean over the other factors)')
        path = out / 'main_effects.png'
    else:
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        cases = np.arange(1, len(result.results) + 1)
        lift = [r.worst_liftoff * 1e6 for r in result.results]
        slip = [r.worst_slip for r in result.results]
        ax1.plot(cases, lift, 'o-')
        ax2.plot(cases, slip, 'o-', color='tab:red')
        for ax in (ax1, ax2):
            ax.axhline(0, color='k', lw=0.8)
        ax1.set_ylabel('worst lift-off [µm]')
        ax2.set_ylabel('worst macro-slip [N]')
        dev = spec.deviations()
        ticks = [', '.join(f'{k} {v * 100:+.0f} %' for k, v in d.items()) or 'base'
                 for d in dev]
        ax2.set_xticks(cases, ticks, rotation=20, fontsize=8)
        fig.suptitle(f'{spec.name}: sensitivity (thesis Table 6.6)')
        path = out / 'sensitivity.png'
    save(fig, path)
    written.append(str(path))
    return written


def replay_plots(result, directory: pathlib.Path) -> list[pathlib.Path]:
    """``margins.png`` (worst lift-off and slip per contact, thesis Fig. 3.14) and
    ``time_series.png`` (margins over time; predicted against measured acceleration, the
    last 25 ms) of a :class:`~fixture_nodes.analysis.replay_check.ReplayResult`."""
    plt = pyplot()
    directory.mkdir(parents=True, exist_ok=True)
    stem = directory / 'margins.png'
    margins_stem(stem, result.contacts, result.worst_liftoff, result.worst_slip,
                 f'{result.config_name}: replay of {result.bag.name} (> 0 unstable)', 'worst')
    series = directory / 'time_series.png'
    s = result.series
    rows = 3 if 'accel_time' in s else 2
    fig, axes = plt.subplots(rows, 1, figsize=(9, 2.8 * rows))
    axes[0].sharex(axes[1])
    for i, name in enumerate(result.contacts):
        if len(s['time']):
            axes[0].plot(s['time'], s['liftoff'][:, i] * 1e6, label=name, lw=0.8)
            axes[1].plot(s['time'], s['slip'][:, i], label=name, lw=0.8)
    axes[0].axhline(0, color='k', lw=0.8)
    axes[1].axhline(0, color='k', lw=0.8)
    axes[0].set_ylabel('lift-off [µm]')
    axes[1].set_ylabel('slip [N]')
    axes[0].legend(ncol=5, fontsize=7)
    axes[1].set_xlabel('time since the first sample [s]')
    if rows == 3:
        # The last 25 ms only: at full length the two signals are a solid band.
        t = s['accel_time']
        last = t >= t[-1] - 0.025
        for j, axis in enumerate('xyz'):
            axes[2].plot(t[last] * 1e3, s['accel_predicted'][last, j], lw=1.0,
                         label=f'predicted {axis}', color=f'C{j}')
            axes[2].plot(t[last] * 1e3, s['accel_measured'][last, j], lw=0.8, ls='--',
                         label=f'measured {axis}', color=f'C{j}', alpha=0.8)
        axes[2].set_ylabel('accel [m/s²]')
        axes[2].set_xlabel('time since the first sample [ms] (last 25 ms)')
        axes[2].legend(fontsize=7, ncol=3)
    save(fig, series)
    return [stem, series]


def view_3d(path, bag, at: float | None = None) -> str:
    """The 3D view of a replay's output bag as RViz/Foxglove draw it, rendered from its
    ``/cell/markers`` (contacts coloured by margin, force arrows, tool, path, setpoints),
    the workpiece mesh (``/cell/workpiece/mesh`` in the predicted pose of ``/tf``) and
    ``/tf_static``: the marker array at data time ``at`` [s since the first message] or,
    by default, the first one with a red contact and the planner's setpoints (else the
    first with a red contact, else the last). PNG; returns the title."""
    from rosbags.highlevel import AnyReader
    from scipy.spatial.transform import Rotation

    from fixture_nodes.bag.io import fixture_typestore
    plt = pyplot()
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    arrays, meshes, poses = [], [], []
    with AnyReader([pathlib.Path(bag)], default_typestore=fixture_typestore()) as reader:
        start = reader.start_time
        topics = {'/cell/markers', '/cell/workpiece/mesh', '/tf'}
        conns = [c for c in reader.connections if c.topic in topics]
        for conn, t, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == '/cell/markers':
                arrays.append((t, msg))
            elif conn.topic == '/tf':
                poses.extend((t, ts.transform) for ts in msg.transforms
                             if ts.child_frame_id == 'workpiece')
            else:
                meshes.append((t, msg))
    if not arrays:
        raise ValueError(f'{bag}: no /cell/markers to draw')

    def red(msg) -> bool:
        return any(m.ns == 'contacts' and m.color.r > 0.8 and m.color.g < 0.3
                   for m in msg.markers)
    def setpoints(msg) -> bool:
        return any(m.ns == 'clamp_setpoints' for m in msg.markers)
    if at is not None:
        t_at, shown = min(arrays, key=lambda a: abs(a[0] - start - at * 1e9))
    else:       # the alarm, with the planner's answer to it once there
        alarm = [a for a in arrays if red(a[1])]
        t_at, shown = next((a for a in alarm if setpoints(a[1])), (alarm or arrays)[-1]
                           if not alarm else alarm[0])
    fig = plt.figure(figsize=(8, 6.5))
    ax = fig.add_subplot(projection='3d')
    # The mesh in force then, else the first one (its worker may finish after the alarm).
    mesh = [m for t, m in meshes if t <= t_at][-1:] or [m for _, m in meshes[:1]]
    if mesh:
        pts = np.array([[p.x, p.y, p.z] for p in mesh[0].points])
        pose = [tf for t, tf in poses if t <= t_at][-1:]
        if pose:
            tr, q = pose[0].translation, pose[0].rotation
            pts = pts @ Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix().T \
                + np.array([tr.x, tr.y, tr.z])
        ax.add_collection3d(Poly3DCollection(pts.reshape(-1, 3, 3), facecolor=(0.7, 0.75, 0.8),
                                             edgecolor='none', alpha=0.25))
    everything = [pts] if mesh else []
    for m in shown.markers:
        rgba = (m.color.r, m.color.g, m.color.b)
        p = np.array([m.pose.position.x, m.pose.position.y, m.pose.position.z])
        if m.ns == 'contacts':
            ax.scatter(*p, s=120, color=rgba, edgecolor='k', depthshade=False)
            everything.append(p[None])
        elif m.ns == 'contact_forces' and len(m.points) == 2:
            a = np.array([[q.x, q.y, q.z] for q in m.points])
            ax.quiver(*a[0], *(a[1] - a[0]), color=rgba, linewidth=1.5,
                      arrow_length_ratio=0.25)
        elif m.ns in ('contact_labels', 'clamp_setpoints'):
            ax.text(*p, m.text, fontsize=7, color='k' if m.ns == 'contact_labels' else rgba)
        elif m.ns == 'tool':
            ax.plot([p[0]] * 2, [p[1]] * 2, [p[2] - m.scale.z / 2, p[2] + m.scale.z / 2],
                    color=rgba, lw=6, solid_capstyle='butt')
        elif m.ns == 'tool_path' and m.points:
            a = np.array([[q.x, q.y, q.z] for q in m.points])
            ax.plot(*a.T, color=rgba, lw=1.2)
    box = np.vstack(everything)
    lo, hi = box.min(axis=0), box.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2 * 1.1
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_zlabel('z [m]')
    unstable = [m.text for m in shown.markers if m.ns == 'contact_labels'
                and ('LIFT-OFF' in m.text or 'SLIP' in m.text)]
    title = f't = {(t_at - start) * 1e-9:.3f} s: ' + (', '.join(unstable) or 'all contacts stick')
    ax.set_title(title, fontsize=10)
    ax.view_init(elev=25, azim=-60)
    save(fig, path)
    return title
