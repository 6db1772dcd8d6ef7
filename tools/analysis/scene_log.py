"""Read a cfddem scene's log.lammps: thermo columns, the scene's parameters and results.

The one log reader of the project: the tools import it from here, and it is installed as
the cfddem Python module's cfddem.scene_log. Scenes print their parameters on one line
each, in the form

    cfddem: param NAME VALUE [NAME VALUE ...]

(e.g. ``cfddem: param K 11 n 0.41 U 5e-4 l 0.05 b 0.002``), so the analysis needs no
command-line repetition of what the run already knows. Values are SI. What a scene
computed at its end comes as text with units,

    cfddem: result P_peak 5012.3 Pa P_peak/sigma3 3.34

read by word: the value of P_peak is the number right after the word P_peak.
"""

PARAM_PREFIX = "cfddem: param"
RESULT_PREFIX = "cfddem: result"


def thermo_blocks(lines):
    """Yield (header, rows) for each thermo block."""
    header, rows = None, []
    for line in lines:
        words = line.split()
        if words[:1] == ["Step"]:
            if header is not None and rows:
                yield header, rows    # a block cut off (a killed run) before a continuation
            header, rows = words, []
            continue
        if header is None:
            continue
        if line.startswith("Loop time"):
            yield header, rows
            header = None
            continue
        try:
            values = [float(w) for w in words]
        except ValueError:
            continue
        if len(values) == len(header):
            rows.append(values)
    if header is not None and rows:
        yield header, rows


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


def parse_results(lines):
    """The text after the prefix of every 'cfddem: result' line, in order."""
    return [line[len(RESULT_PREFIX):].strip() for line in lines if line.startswith(RESULT_PREFIX)]


def result_value(results, name):
    """The number right after the word NAME in the last result line that has one, else None."""
    for text in reversed(results):
        words = text.split()
        for word, value in zip(reversed(words[:-1]), reversed(words[1:])):
            if word == name:
                try:
                    return float(value)
                except ValueError:
                    continue
    return None


def parse_columns(lines, *continued):
    """Concatenate all thermo blocks into {column: list of floats}.

    A column missing from some block is padded with NaN so rows stay aligned. A block that
    starts at an earlier Step than the last row before it (a run continued from a restart
    file, its log appended to the first) replaces the rows from its first Step on; a block
    that starts at the last row's Step (the next run of a script) is appended as it is.
    continued: the lines of the logs of continuations from restart files, in order; the first
    block of each replaces the rows from its first Step on also when it starts at the last
    row's Step (a finished run continued to a later end), so no step appears twice."""
    columns, nrows = {}, 0
    sources = [(lines, False)] + [(more, True) for more in continued]
    for text, is_continuation in sources:
        for b, (header, rows) in enumerate(thermo_blocks(text)):
            if "Step" in header and "Step" in columns and rows and nrows:
                first, last = rows[0][header.index("Step")], columns["Step"][nrows - 1]
                if first < last or (is_continuation and b == 0 and first == last):
                    keep = nrows
                    while keep > 0 and columns["Step"][keep - 1] >= first:
                        keep -= 1
                    for name in columns:
                        del columns[name][keep:]
                    nrows = keep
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


def run_timings(lines):
    """The timing summary LAMMPS prints after each run, one dict per run in order:
      loop, procs, steps, atoms   from "Loop time of L on P procs for S steps with A atoms";
      cpu                         the "% CPU use" that follows (None if absent);
      sections                    {name: (avg time in s, %CPU or None)} of the task timing
                                  breakdown (Pair, Neigh, Comm, Output, Modify, Other; %CPU
                                  only with `timer full`);
      builds                      "Neighbor list builds" (None if absent);
      loop_cpu                    loop * cpu / 100 (CPU seconds; loop when cpu is absent).
    The one reader of these lines for the benchmarks and the studies."""
    runs, header = [], None
    for line in lines:
        if line.startswith("Loop time of "):
            w = line.split()
            runs.append({"loop": float(w[3]), "procs": int(w[5]), "steps": int(w[8]),
                         "atoms": int(w[11]), "cpu": None, "sections": {}, "builds": None})
            header = None
            continue
        if not runs:
            continue
        run = runs[-1]
        if "% CPU use" in line and run["cpu"] is None:
            run["cpu"] = float(line.split("%")[0])
        elif line.startswith("Section |"):
            header = [c.strip() for c in line.split("|")]
        elif header and "|" in line and not line.startswith("-"):
            cols = [c.strip() for c in line.split("|")]
            if len(cols) == len(header) and cols[0]:
                avg = float(cols[header.index("avg time")])
                pct = float(cols[header.index("%CPU")]) if "%CPU" in header and cols[
                    header.index("%CPU")] else None
                run["sections"][cols[0]] = (avg, pct)
        elif line.startswith("Neighbor list builds ="):
            run["builds"] = int(line.split("=")[1])
            header = None
    for run in runs:
        run["loop_cpu"] = run["loop"] * (run["cpu"] if run["cpu"] else 100.0) / 100.0
    return runs


class SceneLog:
    """Thermo columns, parameters and result lines of one run."""

    def __init__(self, path, *continued):
        """path: the log of a run; continued: the logs of its continuations from restart
        files, in order (their rows replace the first log's from the step they restarted)."""
        self.path = path
        texts = []
        for p in (path,) + continued:
            with open(p, errors="replace") as f:
                texts.append(f.readlines())
        lines = [line for text in texts for line in text]
        self.columns = parse_columns(*texts)
        self.params = parse_params(lines)
        self.results = parse_results(lines)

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

    def result(self, name):
        """The number after the word NAME in the 'cfddem: result' lines (the last one)."""
        value = result_value(self.results, name)
        if value is None:
            raise LogError(f"{self.path}: no '{RESULT_PREFIX} ... {name} VALUE' line "
                           f"({len(self.results)} result lines)")
        return value

    def time(self):
        """Simulated time of each row (s) since the scene's stage start: (Step - step0) dt
        when the log gives step0 and dt (continuous across a run continued from a restart
        file, where LAMMPS starts its clock again at 0); else column Time minus the
        parameter t0 (LAMMPS keeps counting time through compaction); else Step times dt."""
        step0, dt = self.params.get("step0"), self.params.get("dt")
        if isinstance(step0, float) and isinstance(dt, float) and self.has("Step"):
            return [(s - step0) * dt for s in self.columns["Step"]]
        if self.has("Time"):
            t = self.columns["Time"]
        else:
            dt = self.param("dt")
            t = [s * dt for s in self.column("Step")]
        t0 = self.params.get("t0", 0.0)
        return [v - t0 for v in t]
