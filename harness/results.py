"""Results on disk: results.csv (every output at every communication point) and summary.json."""

import json
from pathlib import Path

import numpy as np


def write_csv(path, results, columns=None, precision=17, comment=None):
    """CSV with a header row; an optional first line '# comment' (the golden file keeps its flight there)."""
    columns = list(columns or results.dtype.names)
    table = np.column_stack([results[c] for c in columns])
    with open(path, "w") as f:
        if comment:
            f.write(f"# {comment}\n")
        np.savetxt(f, table, delimiter=",", header=",".join(columns), comments="", fmt=f"%.{precision}g")


def read_csv(path):
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{path} does not exist")
    with open(path) as f:
        comment_lines = 0
        for line in f:
            if not line.startswith("#"):
                break
            comment_lines += 1
    data = np.genfromtxt(path, delimiter=",", names=True, skip_header=comment_lines)
    if data.dtype.names is None or "time" not in data.dtype.names:
        raise ValueError(f"{path} is not a results table with a time column")
    return np.atleast_1d(data)


def write_summary(path, summary):
    Path(path).write_text(json.dumps(summary, indent=2) + "\n")


def read_summary(path):
    return json.loads(Path(path).read_text())
