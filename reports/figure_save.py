"""Writes one figure of a plot module: DIR/figures/NAME at its resolution, closes it, and records its
caption for REPORT.md (figures.json). Shared by plot_gsa, plot_uq, plot_unequal and plot_switching."""
import os

import matplotlib.pyplot as plt


def save_figure(fig, fig_dir, name, captions, caption, dpi=200, label=None):
    """Saves `fig` as fig_dir/name, closes it and sets captions[name]; prints 'LABEL: wrote PATH' when given."""
    path = os.path.join(fig_dir, name)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    captions[name] = caption
    if label:
        print(f"{label}: wrote {path}")
