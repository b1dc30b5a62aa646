"""Small matplotlib helpers shared by the design and report plots."""


def mark_frequency(ax, x, text, *, color="0.5", fontsize=8):
    """A dotted vertical line at frequency ``x`` with its label just above
    the plotting area, where no curve can be."""
    ax.axvline(x, color=color, lw=0.8, ls=":")
    ax.annotate(
        text,
        (x, 1.0),
        xycoords=("data", "axes fraction"),
        xytext=(0, 2),
        textcoords="offset points",
        ha="center",
        va="bottom",
        fontsize=fontsize,
        color="0.35",
        annotation_clip=False,
    )
