"""Matplotlib without a display, and the figures both the CLI and the replay report draw."""


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def margins_stem(path, names, liftoff, slip, title: str, what: str = 'max') -> None:
    """Lift-off [m] and macro-slip [N] per contact as stems (thesis Fig. 3.14), PNG."""
    import numpy as np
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


def save(fig, path, dpi: int = 120) -> None:
    """Lay out, write ``path`` (PNG) and free the figure."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
