"""What the cases' plot scripts share (cases/*/plot_*.py): the run arguments and a figure's finish."""
import json
import sys


def read_runs(argv, doc):
    """OUT_PREFIX RUN_DIR[=LABEL] ...: the prefix and (folder, label or None, summary) per run."""
    if len(argv) < 3:
        sys.exit(doc)
    runs = []
    for spec in argv[2:]:
        folder, _, label = spec.partition("=")
        with open(f"{folder}/summary.json") as f:
            runs.append((folder, label or None, json.load(f)))
    return argv[1], runs


def finish(fig, ax, xlabel, ylabel, title, path):
    """Labels, grid and legend; writes the PNG."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
