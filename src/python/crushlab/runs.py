"""A run directory read back into NumPy: summary.json, history.csv and cracks.csv (docs/python.md)."""
import csv
import json
import os

import numpy as np


def read_csv_columns(path):
    """A CSV file with a header line as {column: float64 array} (a column that is not numeric stays a list
    of strings). Empty file body: arrays of length 0."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        values = [r[k] for r in body]
        try:
            columns[name] = np.array([float(v) for v in values], dtype=np.float64)
        except ValueError:
            columns[name] = values
    return columns


class Run:
    """A finished (or interrupted) run directory: `summary` (dict), `history` and `cracks` ({column:
    array}; cracks empty without cracks.csv), `path`."""

    def __init__(self, path):
        self.path = os.fspath(path)
        with open(os.path.join(self.path, "summary.json")) as f:
            self.summary = json.load(f)
        self.history = read_csv_columns(os.path.join(self.path, "history.csv"))
        cracks = os.path.join(self.path, "cracks.csv")
        self.cracks = read_csv_columns(cracks) if os.path.exists(cracks) else {}

    def __repr__(self):
        return "<crushlab.Run %s: %s>" % (self.path, self.summary.get("status"))


def read_run(path):
    """Reads a run directory written by `crushlab run` or crushlab.run_case."""
    return Run(path)
