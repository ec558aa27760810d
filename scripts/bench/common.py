"""Helpers shared by the reports of scripts/bench.sh (bench/report.py) and
scripts/bench-scale.sh (bench-scale/report.py)."""

# the sections of the log's "MPI task timing breakdown", LAMMPS's and sable's
SECTIONS = ["Pair", "Neigh", "Comm", "Output", "Modify", "Other"]


def read_env(path):
    """KEY=VALUE lines (run.env, machine.env) as a dict."""
    env = {}
    for line in open(path):
        if "=" in line:
            k, v = line.rstrip("\n").split("=", 1)
            env[k] = v
    return env


def secs(t):
    """[[h:]m:]s as printed by /usr/bin/time -v, in seconds."""
    p = [float(x) for x in t.split(":")]
    return p[-1] + 60 * p[-2] + (3600 * p[-3] if len(p) > 2 else 0)
