#!/usr/bin/python3
"""Figures of skein run and compare directories, drawn with matplotlib.

    skein_plot.py DIR [DIR ...]

Each DIR is a run directory (it has summary.json) or a compare directory (it has
compare.csv). The figures go to DIR/figures/ as PNG and SVG, with figures.json listing
each one's file stem and caption, in order; `skein plot` then writes report.html from
it. Several compare directories together (Table 7's fleet sizes) also give the step-time
against fleet-size figure, in each of them.

A figure is one function registered with @run_figure or @compare_figure: it gets the
directory's data and returns a matplotlib figure, or None when the data it needs is not
there (a run without an assembly orbit has no tracking-error figure).

Exit status: 0 on success, 2 on a directory that is not a readable run or compare
directory (one line naming the file and what is wrong), 3 when matplotlib or PyYAML is
missing.
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")  # files only: no display needed
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import yaml  # the scenario as run: orbits, tolerances, thresholds
except ImportError as missing:
    sys.stderr.write(
        f"skein plot: {missing.name} is missing; install Debian's python3-matplotlib and "
        "python3-yaml (apt-get install python3-matplotlib python3-yaml)\n"
    )
    sys.exit(3)

MARKER_EVERY_S = 5.0  # Figs. 10 and 12 mark each vehicle every 5 s


def log_axis(ax):
    """A logarithmic y axis labelled in plain numbers (20, not 2 x 10^1); call it after
    plotting. Within one decade the minor ticks carry the labels."""
    ax.set_yscale("log")
    formatter = matplotlib.ticker.FuncFormatter(lambda value, _: f"{value:g}")
    ax.yaxis.set_major_formatter(formatter)
    low, high = ax.get_ylim()
    within_a_decade = low > 0 and high / low < 10.0
    ax.yaxis.set_minor_formatter(formatter if within_a_decade else matplotlib.ticker.NullFormatter())


def finish(ax, xlabel, ylabel, title, legend=True):
    """The labels, grid and legend every line figure shares."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3, which="both")
    if legend:
        ax.legend(loc="best", fontsize=8)
    ax.set_title(title)


class BadDirectory(Exception):
    """A directory, or a file in it, that cannot be plotted; the message says why."""


RUN_FIGURES = []
COMPARE_FIGURES = []
FLEET_FIGURES = []


def run_figure(name, caption):
    def register(function):
        RUN_FIGURES.append((name, caption, function))
        return function

    return register


def compare_figure(name, caption):
    def register(function):
        COMPARE_FIGURES.append((name, caption, function))
        return function

    return register


# ---- reading -------------------------------------------------------------------------


def number(text):
    return float(text) if text not in ("", "nan", "NaN") else math.nan


def read_table(path, required=()):
    """A CSV file as (header, rows of strings); errors name the file and line."""
    if not os.path.isfile(path):
        raise BadDirectory(f"{path}: missing")
    with open(path, newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if not header:
            raise BadDirectory(f"{path}: empty (no header line)")
        rows = []
        for line, row in enumerate(reader, start=2):
            if len(row) != len(header):
                raise BadDirectory(
                    f"{path}:{line}: {len(row)} fields, the header has {len(header)}"
                )
            rows.append(row)
    missing = [column for column in required if column not in header]
    if missing:
        raise BadDirectory(f"{path}: no column {', '.join(missing)}")
    return header, rows


def numeric_columns(path, header, rows, columns):
    out = {}
    for column in columns:
        index = header.index(column)
        values = []
        for line, row in enumerate(rows, start=2):
            try:
                values.append(number(row[index]))
            except ValueError:
                raise BadDirectory(f"{path}:{line}: column {column}: not a number: {row[index]!r}")
        out[column] = values
    return out


def read_json(path):
    if not os.path.isfile(path):
        raise BadDirectory(f"{path}: missing")
    try:
        with open(path) as handle:
            return json.load(handle)
    except json.JSONDecodeError as error:
        raise BadDirectory(f"{path}:{error.lineno}: not valid JSON ({error.msg})")


class Run:
    """A run directory: summary.json, trajectories.csv and, if the plugin has one,
    metrics.csv."""

    def __init__(self, directory):
        self.directory = directory
        self.summary = read_json(os.path.join(directory, "summary.json"))
        for key in ("scenario", "final_states"):
            if key not in self.summary:
                raise BadDirectory(f"{os.path.join(directory, 'summary.json')}: no '{key}'")
        self.name = self.summary["scenario"]
        path = os.path.join(directory, "trajectories.csv")
        header, rows = read_table(path, ("time_s", "agent", "name"))
        states = [c for c in header if c not in ("time_s", "agent", "name")]
        values = numeric_columns(path, header, rows, ["time_s"] + states)
        agent_index = header.index("agent")
        self.agents = {}  # agent id -> {"name", column -> list}
        for i, row in enumerate(rows):
            try:
                agent = int(row[agent_index])
            except ValueError:
                raise BadDirectory(f"{path}:{i + 2}: agent {row[agent_index]!r} is not an id")
            track = self.agents.setdefault(agent, {"name": row[header.index("name")]})
            for column in ["time_s"] + states:
                track.setdefault(column, []).append(values[column][i])
        if not self.agents:
            raise BadDirectory(f"{path}: no rows")
        states = self.summary["final_states"]
        if not isinstance(states, list) or not all(isinstance(s, dict) for s in states):
            raise BadDirectory(
                f"{os.path.join(directory, 'summary.json')}: final_states is not a list of objects"
            )
        self.roles = {s.get("agent"): s.get("role", "") for s in states}
        self.metrics = None
        metrics_path = os.path.join(directory, "metrics.csv")
        if os.path.isfile(metrics_path):
            header, rows = read_table(metrics_path, ("time_s",))
            self.metrics = numeric_columns(metrics_path, header, rows, header)
        scenario_path = os.path.join(directory, "scenario.yaml")
        if not os.path.isfile(scenario_path):
            raise BadDirectory(f"{scenario_path}: missing")
        try:
            with open(scenario_path) as handle:
                self.scenario = yaml.safe_load(handle) or {}
        except yaml.YAMLError as error:
            raise BadDirectory(f"{scenario_path}: not valid YAML ({error})")
        if not isinstance(self.scenario, dict):
            raise BadDirectory(f"{scenario_path}: not a scenario (a mapping)")

    def leader(self):
        for agent, role in self.roles.items():
            if role == "leader":
                return agent
        return None

    def problem(self, *path, default=None):
        node = self.scenario.get("problem", {}) if isinstance(self.scenario, dict) else {}
        for key in path:
            if not isinstance(node, dict) or key not in node:
                return default
            node = node[key]
        return node

    def metric_columns(self, prefix):
        if not self.metrics:
            return []
        return [c for c in self.metrics if c.startswith(prefix)]


class Compare:
    """A compare directory: compare.csv, compare_curve.csv and runs/."""

    def __init__(self, directory):
        self.directory = directory
        path = os.path.join(directory, "compare.csv")
        header, rows = read_table(path, ("solver", "seed", "agents", "mean_iterations_to_best"))
        numeric = [c for c in header if c != "solver"]
        self.columns = numeric_columns(path, header, rows, numeric)
        self.columns["solver"] = [row[header.index("solver")] for row in rows]
        self.solvers = list(dict.fromkeys(self.columns["solver"]))
        if not self.solvers:
            raise BadDirectory(f"{path}: no rows")
        path = os.path.join(directory, "compare_curve.csv")
        header, rows = read_table(path, ("solver", "step", "generation", "mean_best_cost"))
        values = numeric_columns(path, header, rows, ["generation", "mean_best_cost"])
        self.curves = {}
        for i, row in enumerate(rows):
            curve = self.curves.setdefault(row[header.index("solver")], ([], []))
            curve[0].append(values["generation"][i])
            curve[1].append(values["mean_best_cost"][i])
        self.curve_step = int(number(rows[0][header.index("step")])) if rows else None
        self.step_times = {}  # solver -> every run's decision step wall times, s
        runs = os.path.join(directory, "runs")
        if not os.path.isdir(runs):
            raise BadDirectory(f"{runs}: missing")
        self.scenario = os.path.basename(os.path.normpath(directory))
        for run in sorted(os.listdir(runs)):
            if not os.path.isdir(os.path.join(runs, run)):
                continue  # not a run directory
            summary = read_json(os.path.join(runs, run, "summary.json"))
            self.scenario = summary.get("scenario", self.scenario)
            solver = summary.get("solver", "?")
            steps = os.path.join(runs, run, "step_times.csv")
            if not os.path.isfile(steps):
                continue
            header, rows = read_table(steps, ("time_s", "wall_time_s"))
            walls = numeric_columns(steps, header, rows, ["wall_time_s"])["wall_time_s"]
            self.step_times.setdefault(solver, []).extend(walls)
        self.agents = int(self.columns["agents"][0])

    def mean_by_solver(self, column):
        out = {}
        for solver in self.solvers:
            values = [
                v
                for s, v in zip(self.columns["solver"], self.columns[column])
                if s == solver and not math.isnan(v)
            ]
            out[solver] = sum(values) / len(values) if values else math.nan
        return out


# ---- run figures ---------------------------------------------------------------------


def track_label(run, agent):
    name = run.agents[agent]["name"]
    return f"{name} (leader)" if agent == run.leader() else name


def marker_indices(times):
    """Indices of the first sample at or after each multiple of MARKER_EVERY_S."""
    out, next_mark = [], 0.0
    for i, t in enumerate(times):
        if t >= next_mark - 1e-9:
            out.append(i)
            next_mark += MARKER_EVERY_S
    return out


def heading_marker(track, i):
    """A triangle pointing along the heading, if the state has one."""
    if "heading_rad" in track:
        return (3, 0, math.degrees(track["heading_rad"][i]) - 90.0)
    return "o"


def position_columns(run):
    track = next(iter(run.agents.values()))
    for x, y in (("x_m", "y_m"), ("x", "y")):
        if x in track and y in track:
            return x, y
    return None


@run_figure(
    "trajectories_2d",
    "Trajectories seen from above (east, north), each vehicle marked every 5 s by a "
    "triangle along its heading (paper Figs. 10 and 12b).",
)
def trajectories_2d(run):
    columns = position_columns(run)
    if not columns:
        return None
    x, y = columns
    fig, ax = plt.subplots(figsize=(9, 5.5))
    for agent, track in sorted(run.agents.items()):
        (line,) = ax.plot(track[x], track[y], linewidth=1.2, label=track_label(run, agent))
        for i in marker_indices(track["time_s"]):
            ax.plot(track[x][i], track[y][i], marker=heading_marker(track, i), markersize=7,
                    color=line.get_color(), linestyle="none")
    orbit = None
    if run.problem("assembly") is not None:
        orbit = run.problem("assembly", "orbit", default={})
    elif run.problem("mission") is not None and run.problem("mission", "assembly",
                                                            default="circle") == "circle":
        orbit = run.problem("mission", "orbit", default={})
    if isinstance(orbit, dict):
        centre = orbit.get("centre_m", [0.0, 0.0])
        radius = float(orbit.get("radius_m", 100.0))
        ax.add_patch(plt.Circle((float(centre[0]), float(centre[1])), radius, fill=False,
                                linestyle="--", color="grey", label="assembly orbit"))
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"{run.name}: trajectories")
    return fig


@run_figure(
    "trajectories_3d",
    "Trajectories in 3-D (east, north, altitude), each vehicle marked every 5 s "
    "(paper Figs. 6 and 12a).",
)
def trajectories_3d(run):
    columns = position_columns(run)
    track = next(iter(run.agents.values()))
    if not columns or "h_m" not in track:
        return None
    x, y = columns
    fig = plt.figure(figsize=(9, 6.5))
    ax = fig.add_subplot(projection="3d")
    for agent, track in sorted(run.agents.items()):
        (line,) = ax.plot(track[x], track[y], track["h_m"], linewidth=1.2,
                          label=track_label(run, agent))
        marks = marker_indices(track["time_s"])
        ax.scatter([track[x][i] for i in marks], [track[y][i] for i in marks],
                   [track["h_m"][i] for i in marks], marker="^", s=25, color=line.get_color())
    ax.set_box_aspect((2.0, 1.2, 0.7))
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_zlabel("altitude (m)")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"{run.name}: trajectories in 3-D")
    return fig


LOG_FLOOR = 1e-4  # errors are drawn on a log axis, zero at this floor


def floored(values, scale=1.0):
    return [max(scale * v, LOG_FLOOR) if not math.isnan(v) else math.nan for v in values]


@run_figure(
    "tracking_error",
    "Circle tracking error |distance to the orbit's centre - R| / R of each vehicle "
    "against time, with the tracking tolerance (paper Fig. 7); a mission's vehicles "
    "leave the orbit where their errors rise again.",
)
def tracking_error(run):
    columns = run.metric_columns("tracking_error.")
    if not columns or not run.metrics["time_s"]:
        return None
    tolerance = run.problem("mission", "tolerance", default=None)
    if tolerance is None:
        tolerance = run.problem("assembly", "tolerance", default=0.01)
    tolerance = float(tolerance)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    t = run.metrics["time_s"]
    # Once every vehicle has left the orbit for good the error only grows: end the axis
    # 10 s after the last time any vehicle was near it.
    near = [i for c in columns for i, v in enumerate(run.metrics[c]) if v < 10.0 * tolerance]
    end = min(t[-1], t[max(near)] + 10.0) if near else t[-1]
    for column in columns:
        ax.plot(t, floored(run.metrics[column], 100.0), linewidth=1.2,
                label=column.split(".", 1)[1])
    ax.axhline(100.0 * tolerance, color="black", linestyle="--", linewidth=0.8,
               label=f"tolerance {100.0 * tolerance:g} %")
    ax.set_xlim(t[0], end)
    log_axis(ax)
    finish(ax, "time (s)", "tracking error (% of R)", f"{run.name}: circle tracking error")
    return fig


@run_figure(
    "distance_to_leader",
    "Distance of each wing to the leader against time (paper Fig. 8); the lines settle "
    "at each slot's distance once the formation is stable.",
)
def distance_to_leader(run):
    leader = run.leader()
    columns = position_columns(run)
    if leader is None or not columns or len(run.agents) < 2:
        return None
    x, y = columns
    lead = run.agents[leader]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for agent, track in sorted(run.agents.items()):
        if agent == leader:
            continue
        distance = []
        for i in range(len(track["time_s"])):
            dz = track["h_m"][i] - lead["h_m"][i] if "h_m" in track else 0.0
            distance.append(math.hypot(track[x][i] - lead[x][i], track[y][i] - lead[y][i], dz))
        ax.plot(track["time_s"], distance, linewidth=1.2, label=track["name"])
    finish(ax, "time (s)", "distance to the leader (m)",
           f"{run.name}: wing-to-leader distance")
    return fig


@run_figure(
    "summed_error",
    "Summed wing-to-slot distance of the formation against time, with the threshold "
    "counted as formed (paper Fig. 11, 30 m).",
)
def summed_error(run):
    if not run.metrics or "summed_error_m" not in run.metrics or len(run.agents) < 2:
        return None  # no wings, no formation error
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(run.metrics["time_s"], floored(run.metrics["summed_error_m"]), linewidth=1.4,
            label="summed wing error")
    threshold = float(run.problem("formation_threshold_m", default=30.0))
    ax.axhline(threshold, color="black", linestyle="--", linewidth=0.8,
               label=f"formed below {threshold:g} m")
    log_axis(ax)
    finish(ax, "time (s)", "summed wing error (m)", f"{run.name}: formation error")
    return fig


@run_figure("speed", "Each vehicle's speed against time.")
def speed(run):
    if "speed_mps" not in next(iter(run.agents.values())):
        return None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for agent, track in sorted(run.agents.items()):
        ax.plot(track["time_s"], track["speed_mps"], linewidth=1.2, label=track["name"])
    finish(ax, "time (s)", "speed (m/s)", f"{run.name}: speeds")
    return fig


# ---- compare figures -----------------------------------------------------------------


@compare_figure(
    "convergence",
    "Mean best cost after each generation of one local solve, every agent and run, per "
    "solver (paper Fig. 9a); a solve that stopped early holds its last value.",
)
def convergence(compare):
    if not compare.curves:
        return None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for solver, (generations, costs) in compare.curves.items():
        ax.plot(generations, costs, linewidth=1.4, label=solver)
    log_axis(ax)
    finish(ax, "generation (nlopt:*: evaluation, ipopt: iteration)", "mean best cost",
           f"{compare.scenario}: convergence at local solve {compare.curve_step}")
    return fig


@compare_figure(
    "iterations_to_best",
    "Mean iterations to the best answer per local solve, per solver (paper Fig. 9b): "
    "generations for the evolutionary solvers, evaluations for nlopt:*, iterations for "
    "ipopt.",
)
def iterations_to_best(compare):
    means = compare.mean_by_solver("mean_iterations_to_best")
    solves = compare.mean_by_solver("solves")
    if not any(n > 0 for n in solves.values() if not math.isnan(n)):
        return None  # no optimiser ran
    fig, ax = plt.subplots(figsize=(9, 4.5))
    bars = ax.bar(list(means), list(means.values()), color="tab:blue")
    ax.bar_label(bars, fmt="%.0f", fontsize=8)
    ax.set_ylabel("iterations to best")
    ax.grid(True, axis="y", alpha=0.3)
    ax.set_title(f"{compare.scenario}: iterations to best")
    return fig


@compare_figure(
    "step_times",
    "Distribution of the whole formation's decision-step wall time over every run, per "
    "solver (box: quartiles, whiskers: 5th and 95th percentiles).",
)
def step_times(compare):
    solvers = [s for s in compare.solvers if compare.step_times.get(s)]
    if not solvers:
        return None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.boxplot([[1e3 * v for v in compare.step_times[s]] for s in solvers], labels=solvers,
               whis=(5, 95), showfliers=False)
    log_axis(ax)
    ax.set_ylabel("decision step (ms)")
    ax.grid(True, axis="y", alpha=0.3, which="both")
    ax.set_title(f"{compare.scenario}: decision-step time")
    return fig


def fleet_figure(compares):
    """Median decision step against fleet size, per solver (paper Table 7)."""
    fig, ax = plt.subplots(figsize=(9, 4.5))
    solvers = list(dict.fromkeys(s for c in compares for s in c.solvers))
    for solver in solvers:
        points = sorted(
            (c.agents, c.mean_by_solver("step_time_median_s")[solver] * 1e3)
            for c in compares
            if solver in c.solvers
        )
        ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=solver)
    ax.set_xlabel("fleet size (agents)")
    ax.set_ylabel("median decision step (ms)")
    log_axis(ax)
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(loc="best", fontsize=8)
    ax.set_title("decision-step time against fleet size")
    return fig


FLEET_CAPTION = (
    "Median whole-formation decision step against fleet size, per solver, over the "
    "compare directories plotted together (paper Table 7)."
)


# ---- writing -------------------------------------------------------------------------


def save(directory, entries):
    """Writes each (stem, caption, figure) as PNG and SVG, then figures.json; a figure
    the data does not support is left out. Figures of an earlier plot are replaced."""
    out = os.path.join(directory, "figures")
    os.makedirs(out, exist_ok=True)
    manifest = []
    for stem, caption, fig in entries:
        if fig is None:
            continue
        fig.tight_layout()
        for extension in ("png", "svg"):
            fig.savefig(os.path.join(out, f"{stem}.{extension}"), dpi=120)
        plt.close(fig)
        manifest.append({"file": stem, "caption": caption, "formats": ["png", "svg"]})
    staging = os.path.join(out, f".figures.json.tmp-{os.getpid()}")
    with open(staging, "w") as handle:
        json.dump(manifest, handle, indent=1)
    os.replace(staging, os.path.join(out, "figures.json"))
    return len(manifest)


def main(arguments):
    if not arguments:
        sys.stderr.write("usage: skein_plot.py DIR [DIR ...]\n")
        return 2
    try:
        runs, compares = [], []
        for directory in arguments:
            if os.path.isfile(os.path.join(directory, "compare.csv")):
                compares.append(Compare(directory))
            elif os.path.isfile(os.path.join(directory, "summary.json")):
                runs.append(Run(directory))
            else:
                raise BadDirectory(
                    f"{directory}: neither a run directory (summary.json) nor a compare "
                    "directory (compare.csv)"
                )
    except (ValueError, KeyError, TypeError, IndexError) as error:
        sys.stderr.write(f"skein plot: {directory}: cannot be read: {error}\n")
        return 2
    except BadDirectory as problem:
        sys.stderr.write(f"skein plot: {problem}\n")
        return 2
    # Silent on success: skein reports what it wrote.
    try:
        for run in runs:
            save(run.directory, [(n, c, draw(f, n, run)) for n, c, f in RUN_FIGURES])
        for compare in compares:
            entries = [(n, c, draw(f, n, compare)) for n, c, f in COMPARE_FIGURES]
            if len(compares) > 1:
                entries.append(("fleet_size", FLEET_CAPTION, draw(fleet_figure, "fleet_size",
                                                                 compares)))
            save(compare.directory, entries)
    except BadDirectory as problem:
        sys.stderr.write(f"skein plot: {problem}\n")
        return 2
    return 0


def draw(function, name, data):
    """One figure; data it cannot draw is the directory's fault, named as such."""
    try:
        return function(data)
    except (ValueError, KeyError, TypeError, IndexError, ZeroDivisionError) as error:
        where = data.directory if hasattr(data, "directory") else "the compare directories"
        raise BadDirectory(f"{where}: cannot draw {name}: {type(error).__name__}: {error}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
