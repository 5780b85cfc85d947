# Post-flutter maps with Snakemake (7.x): one job per point (`taifun-map point`, one HDF5 file
# per point in OUT/points/), then `taifun-map gather` into OUT/map.h5.
#
#   snakemake -s workflows/map.smk --cores 2 \
#       --config case=CASE.inp axes="Pre-stress Rx=-20:0:10;Lambda=0:600:100" out=DIR
#   snakemake -s workflows/map.smk --profile workflows/profiles/slurm --config ...   (Slurm)
#
# Config keys:
#   case   the case file (required)
#   axes   the axes, "ID=a:b:step;ID=v1,v2,..." (';' separates axes; or a YAML list)
#   out    the output directory (required): OUT/map.h5 and OUT/points/KEY.h5
#   set    optional extra case lines, "Id = value;Id = value" (or a YAML list), as --set
#   bin    optional directory of the TAIFUN tools; default: taifun-map on PATH, else the
#          build/ directory beside workflows/
#   point_mem_mb, point_runtime   optional per-point resources (MB, minutes; defaults below)
#
# The point keys come from `taifun-map plan` at parse time; a key is derived from the point's
# effective case, so a changed case gives new points and an extended axis keeps the old ones:
# existing point files are never recomputed. docs/workflows.md has the details.

import base64
import difflib
import json
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path


def _fail(message):
    # One line, like the tools' errors, and exit 1 before any job. Snakemake catches
    # WorkflowError and SystemExit at parse time and adds a traceback of this file; nothing is
    # locked or written yet, so leaving at once is safe.
    print("map.smk: " + message, file=sys.stderr, flush=True)
    os._exit(1)


def _required(key):
    value = config.get(key)
    if value is None or str(value).strip() == "":
        _fail(
            f"config key '{key}' is missing (--config case=CASE.inp "
            "axes='ID=a:b:step;ID=v1,v2' out=DIR)"
        )
    return value


def _items(key, value):
    """A ';'-separated string or a YAML list of strings -> list of non-empty strings."""
    if value is None:
        return []
    if isinstance(value, str):
        parts = value.split(";")
    elif isinstance(value, (list, tuple)):
        parts = [str(v) for v in value]
    else:
        _fail(f"config key '{key}': expected a ';'-separated string or a list (got '{value}')")
    return [p.strip() for p in parts if p.strip()]


def _find_tool(name):
    """The tool from config 'bin', else PATH, else the build/ beside workflows/."""
    build = Path(workflow.basedir).resolve().parent / "build"
    if config.get("bin"):
        candidate = Path(str(config["bin"])).expanduser() / name
        if os.access(candidate, os.X_OK):
            return str(candidate.resolve())
        _fail(f"{name} not found in bin={config['bin']} (config key 'bin')")
    found = shutil.which(name)
    if found:
        return found
    candidate = build / name
    if os.access(candidate, os.X_OK):
        return str(candidate)
    _fail(
        f"{name} not found: not on PATH and not in {build} "
        "(build TAIFUN, or give its directory: --config bin=DIR)"
    )


# Characters that Snakemake 7 itself cannot pass through its own cluster job scripts and submit
# commands: it writes paths and `--config` values there with Python's repr() (inside a job
# script that /bin/sh runs) and the job script's path in double quotes. Only text free of these
# reaches a cluster shell intact; map.smk sends its own values encoded (below), so this rule is
# left for what Snakemake writes itself: the working directory, the Snakefile's path, --directory.
_SHELL_UNSAFE = set("'\"$`\\")


def _shell_safe(text):
    return text.isprintable() and not (_SHELL_UNSAFE & set(text))


def _no_wildcards(key, path):
    # Snakemake reads {name} in a file name as a wildcard: such an out or case path would not
    # name one file.
    if "{" in path or "}" in path:
        _fail(f"config key '{key}': '{{' and '}}' are not allowed in the path (Snakemake "
              f"takes them for wildcards; got '{path}')")
    return path


# Inside a cluster job the settings come from one key that the submitting Snakemake wrote into
# the job script (encoded: letters, digits, '-', '_', '='); the user's own --config values and
# --configfile paths never appear there (see _hide_values_from_job_scripts).
_ENCODED = "taifun_map"
_ENCODING = "m1-"  # version of the encoding


def _decode(value):
    text = str(value)
    try:
        if not text.startswith(_ENCODING):
            raise ValueError("unknown version")
        return json.loads(base64.urlsafe_b64decode(text[len(_ENCODING):].encode("ascii")))
    except (ValueError, UnicodeError) as e:
        _fail(f"config key '{_ENCODED}': not a value written by map.smk ({e})")


def _settings():
    """The workflow's settings: resolved from the config keys on the submitting side, or decoded
    from the one key a cluster job gets."""
    if _ENCODED in config:
        return _decode(config[_ENCODED])
    # A misspelt key (sets= for set=) would otherwise be dropped and the map run without it.
    known = ("case", "axes", "set", "out", "bin", "point_mem_mb", "point_runtime")
    for key in config:
        if key not in known:
            near = difflib.get_close_matches(str(key), known, n=1)
            _fail(f"config key '{key}': unknown" + (f" (did you mean '{near[0]}'?)" if near else "")
                  + f"; the keys are {', '.join(known)}")
    s = {
        "case": _no_wildcards("case", str(Path(str(_required("case"))).expanduser().resolve())),
        "axes": _items("axes", _required("axes")),
        "sets": _items("set", config.get("set")),
        "out": _no_wildcards("out", str(Path(str(_required("out"))).expanduser().resolve())),
    }
    if not s["axes"]:
        _fail("config key 'axes' has no axis (expected 'ID=a:b:step;ID=v1,v2')")
    s["taifun_map"] = _find_tool("taifun-map")
    s["point_mem_mb"] = _positive_int("point_mem_mb", 1000)  # MB
    s["point_runtime"] = _positive_int("point_runtime", 30)  # minutes (Slurm's --time)
    return s


def _positive_int(key, default):
    value = config.get(key, default)
    try:
        number = int(str(value))
    except ValueError:
        number = 0
    if number <= 0:
        _fail(f"config key '{key}': must be a positive integer (got '{value}')")
    return number


def _hide_values_from_job_scripts(settings):
    """Snakemake 7 copies the --config values (repr-quoted) and the --configfile paths into every
    cluster job script, which /bin/sh runs on the node: a value holding a ' is put in double
    quotes there, so $(...), backticks and $VAR in it expand (a TAIFUN string or choice in
    single quotes is such a value). So the job scripts get the resolved settings as one encoded
    key instead (urlsafe base64 of JSON: no character a shell interprets), on every executor."""
    if not hasattr(workflow, "config_args"):
        if not workflow.run_local:
            _fail("this Snakemake has no config_args: map.smk cannot keep its values out of the "
                  "cluster job scripts (tested with Snakemake 7.21); run with --cores")
        return
    blob = base64.urlsafe_b64encode(json.dumps(settings, sort_keys=True).encode()).decode()
    workflow.config_args = [f"{_ENCODED}={_ENCODING}{blob}"]
    workflow.overwrite_configfiles = []
    if not workflow.run_local:
        for what, text in (
            ("the working directory", os.getcwd()),
            ("the path of map.smk", str(workflow.main_snakefile)),
        ):
            if not _shell_safe(text):
                _fail(f"{what} '{text}' holds a character (' \" $ ` \\ or a control character) "
                      "that Snakemake 7 writes unquoted into its cluster job scripts; run from "
                      "(or install into) a directory without them")


SETTINGS = _settings()
_hide_values_from_job_scripts(SETTINGS)
CASE = SETTINGS["case"]
AXES = SETTINGS["axes"]
SETS = SETTINGS["sets"]
OUT = SETTINGS["out"]
TAIFUN_MAP = SETTINGS["taifun_map"]
POINT_MEM_MB = SETTINGS["point_mem_mb"]
POINT_RUNTIME = SETTINGS["point_runtime"]

# The arguments every subcommand shares, quoted once for the shell of the rules (shlex.quote:
# single quotes, a ' as '"'"', so every byte reaches the tool as written). They are used in the
# rules through this global and not through `params`: Snakemake 7 reruns a job whose params
# changed, and an extended axis changes this string while the old points (same keys) stay valid.
# --max-memory is the point job's memory (point_mem_mb): `plan` refuses at parse time a point
# that would need more than its Slurm job may use, instead of a job killed for memory.
MAX_MEMORY = str(POINT_MEM_MB * 1024 * 1024)
MAP_ARGS = " ".join(
    [shlex.quote(CASE)]
    + [f"--axis {shlex.quote(a)}" for a in AXES]
    + [f"--set {shlex.quote(s)}" for s in SETS]
    + [f"--max-memory {MAX_MEMORY}"]
)


def _plan():
    command = [TAIFUN_MAP, "plan", CASE]
    for a in AXES:
        command += ["--axis", a]
    for s in SETS:
        command += ["--set", s]
    command += ["--max-memory", MAX_MEMORY]
    try:
        done = subprocess.run(command, capture_output=True, text=True)
    except OSError as e:
        _fail(f"{TAIFUN_MAP}: {e.strerror}")
    if done.returncode != 0:
        # The tool's own one-line error (last line of stderr; warnings come before it).
        lines = [l for l in done.stderr.splitlines() if l.strip()]
        _fail(lines[-1] if lines else f"taifun-map plan failed (exit {done.returncode})")
    # Warnings of the case (e.g. an unknown identifier) are shown once, here.
    sys.stderr.write(done.stderr)
    points = {}
    for number, line in enumerate(done.stdout.splitlines(), 1):
        key, tab, assignment = line.partition("\t")
        if not tab or not key or "/" in key or key.startswith("."):
            _fail(f"taifun-map plan: line {number}: not 'KEY<TAB>assignment' (got '{line}')")
        if key in points:
            _fail(f"taifun-map plan: line {number}: key {key} twice")
        points[key] = assignment
    if not points:
        _fail("taifun-map plan gave no points")
    return points


POINTS = _plan()


def _clear_stale_incomplete_markers():
    """A point file that exists is complete: the tool writes it to a temporary and renames it.
    When Snakemake itself was killed (SIGKILL, a lost login session) after a job had written
    its file, the file keeps Snakemake's "incomplete" marker and the next call would stop with
    IncompleteFilesException, or with --rerun-incomplete recompute the point. Remove the
    markers of existing point files (Snakemake 7's layout: .snakemake/incomplete/<urlsafe
    base64 of the path>); markers of missing files stay, so a point whose Slurm job still runs
    is resumed by its job id."""
    marker_dir = Path(".snakemake") / "incomplete"
    if not marker_dir.is_dir():
        return
    for key in POINTS:
        path = f"{OUT}/points/{key}.h5"
        marker = marker_dir / base64.urlsafe_b64encode(path.encode()).decode()
        if os.path.isfile(path) and marker.is_file():
            marker.unlink(missing_ok=True)


_clear_stale_incomplete_markers()
# Made now, not by the jobs: the Slurm profile sends each job's own output to OUT/logs/, and
# sbatch does not create directories (a job whose output file cannot be opened fails at once).
os.makedirs(f"{OUT}/logs", exist_ok=True)
TAIFUN_MAP_Q = shlex.quote(TAIFUN_MAP)
POINTS_DIR_Q = shlex.quote(f"{OUT}/points")


wildcard_constraints:
    key="[A-Za-z0-9_+-][A-Za-z0-9._+-]*",


localrules:
    all,
    gather,


rule all:
    input:
        f"{OUT}/map.h5",


rule point:
    """One point of the map: its own HDF5 file, written atomically by the tool (a killed job
    leaves no file; Snakemake removes the output of a failed job)."""
    output:
        f"{OUT}/points/{{key}}.h5",
    # No input: the key already stands for the case's content (an edit that changes nothing,
    # a comment, must not recompute the map), and an input's path would be written into the
    # cluster job script by Snakemake itself (its --wait-for-files, repr-quoted).
    params:
        # Constant per key (shown in the log; changes neither with extended axes).
        point=lambda wildcards: POINTS.get(wildcards.key, "?"),
        # The job's own output file for the Slurm profile (sbatch --output): sbatch expands
        # %j, %x, ... in it, so a literal % is written %%.
        slurm_log=lambda wildcards: f"{OUT}/logs/{wildcards.key}.log.slurm".replace("%", "%%"),
    log:
        f"{OUT}/logs/{{key}}.log",
    threads: 1
    resources:
        mem_mb=POINT_MEM_MB,
        runtime=POINT_RUNTIME,
    message:
        "point {wildcards.key}: {params.point}"
    shell:
        # The tool's messages go to the log, and to the terminal when it fails.
        "{TAIFUN_MAP_Q} point {MAP_ARGS} --key {wildcards.key:q} -o {output:q} 2> {log:q}"
        " || {{ rc=$?; cat {log:q} >&2; exit $rc; }}"


rule gather:
    output:
        f"{OUT}/map.h5",
    input:
        ancient(CASE),
        expand(f"{OUT}/points/{{key}}.h5", key=list(POINTS)),
    log:
        f"{OUT}/logs/gather.log",
    threads: 1
    resources:
        mem_mb=POINT_MEM_MB,
        runtime=POINT_RUNTIME,
    shell:
        "{TAIFUN_MAP_Q} gather {MAP_ARGS} --points {POINTS_DIR_Q} -o {output:q} 2> {log:q}"
        " || {{ rc=$?; cat {log:q} >&2; exit $rc; }}"
