"""The figures: one run (`run`), a study's maps (`maps`, also the `touchdown-maps` command),
the validation study (`validation`), the benchmarks (`bench`) and the reference scenarios
(`scenarios`, also the `touchdown-scenario-plots` command). Each module draws with
matplotlib's Agg backend into PNG files."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, path, dpi: int):
    """Lays the figure out, writes it to `path` and closes it."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
