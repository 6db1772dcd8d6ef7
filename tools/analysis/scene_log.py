"""Read a cfddem scene's log.lammps: thermo columns and the scene's parameters.

Thermo blocks are parsed by tools/summarize_log.py (imported, not duplicated). Scenes
print their parameters on one line each, in the form

    cfddem: param NAME VALUE [NAME VALUE ...]

(e.g. ``cfddem: param K 11 n 0.41 U 5e-4 l 0.05 b 0.002``), so the analysis needs no
command-line repetition of what the run already knows. Values are SI.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from summarize_log import thermo_blocks  # noqa: E402  (path set just above)

PARAM_PREFIX = "cfddem: param"


class LogError(Exception):
    """A log lacks what an analysis needs; the message names what is missing."""


def parse_params(lines):
    """Merge every 'cfddem: param' line into one dict (numbers as float, else str)."""
    params = {}
    for line in lines:
        if not line.startswith(PARAM_PREFIX):
            continue
        words = line[len(PARAM_PREFIX):].split()
        if len(words) % 2:
            raise LogError(f"odd number of words in parameter line: {line.strip()}")
        for name, value in zip(words[::2], words[1::2]):
            try:
                params[name] = float(value)
            except ValueError:
                params[name] = value
    return params


def parse_columns(lines):
    """Concatenate all thermo blocks into {column: list of floats}.

    A column missing from some block is padded with NaN so rows stay aligned."""
    columns, nrows = {}, 0
    for header, rows in thermo_blocks(lines):
        for name in header:
            columns.setdefault(name, [float("nan")] * nrows)
        for name in columns:
            if name in header:
                i = header.index(name)
                columns[name].extend(r[i] for r in rows)
            else:
                columns[name].extend([float("nan")] * len(rows))
        nrows += len(rows)
    return columns


class SceneLog:
    """Thermo columns and parameters of one run."""

    def __init__(self, path):
        self.path = path
        with open(path, errors="replace") as f:
            lines = f.readlines()
        self.columns = parse_columns(lines)
        self.params = parse_params(lines)

    def column(self, *names):
        """The first of the given columns present in the log."""
        for name in names:
            if name in self.columns:
                return self.columns[name]
        raise LogError(f"{self.path}: no thermo column {' or '.join(names)} "
                       f"(columns: {', '.join(self.columns) or 'none'})")

    def has(self, name):
        return name in self.columns

    def param(self, name, default=None):
        if name in self.params:
            return self.params[name]
        if default is not None:
            return default
        raise LogError(f"{self.path}: no '{PARAM_PREFIX} {name} ...' line "
                       f"(parameters: {', '.join(self.params) or 'none'})")

    def time(self):
        """Simulated time of each row (s) since the scene's stage start (parameter t0,
        LAMMPS keeps counting time through compaction): column Time, else Step times dt."""
        if self.has("Time"):
            t = self.columns["Time"]
        else:
            dt = self.param("dt")
            t = [s * dt for s in self.column("Step")]
        t0 = self.params.get("t0", 0.0)
        return [v - t0 for v in t]
