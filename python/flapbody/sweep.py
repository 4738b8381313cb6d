"""flapbody.sweep: a `flapbody sweep` whose points are Dask tasks (docs/CLUSTER.md).

    from dask.distributed import Client, LocalCluster
    client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
    table = flapbody.sweep("urdf/hawkmoth.urdf", "alpha_m", numpy.linspace(30, 60, 31),
                           analyses=["stability"], client=client, journal="alpha.jsonl")

The sweep is the command's: the same plan and checks (built from the command's arguments),
the same point computation (one journal line per point, from scratch on its own model) and the
same journal (docs/SWEEP.md): the driver is its only writer, appending each line as its task
finishes, with the command's writer (one write(2) per line). So a journal is readable by both:
``flapbody sweep ... --out F --resume`` continues one written here and ``resume=True`` one
the command wrote. Without a client the points run one after another in this process.

Fault tolerance: a task is a pure function of (arguments, index); Dask reruns the tasks of a
worker that dies on the others, and the driver appends a line only when its task's result
arrives, so every point is written exactly once. A killed driver leaves the finished lines;
``resume=True`` computes only the missing ones.
"""
import json
import math
import os

import numpy as np

from . import _args
from . import _flapbody

_ANALYSES = ("stability", "floquet")
# Per worker process, the plans of the sweeps it has run points of, so that a task does not
# read and check the model again; keyed by the arguments and the model file's size and time
# (a changed file is a new plan; the driver also checks each line's identity).
_plans = {}


def _plan_key(args):
    st = os.stat(args[1])
    return (tuple(args), st.st_size, st.st_mtime_ns)


def evaluate_point(args, index):
    """The journal line of point ``index`` of the sweep ``flapbody <args>`` (a Dask task)."""
    key = _plan_key(args)
    plan = _plans.get(key)
    if plan is None:
        plan = _plans[key] = _flapbody.SweepPlan(list(args))
    return plan.point(index)


def _range(values):
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise TypeError(f"values={values!r}: expected a sequence of numbers")
    v = [_args.number("values", x) for x in values]
    if not v:
        raise ValueError("values=[]: give at least one value")
    return v[0], v[-1], len(v), v


def _check_spacing(values, plan_values):
    span = max(abs(plan_values[-1] - plan_values[0]), abs(plan_values[0]), 1.0)
    for given, planned in zip(values, plan_values):
        if abs(given - planned) > 1e-9 * span:
            raise ValueError(
                f"values: {given!r} is not on the equally spaced range from {values[0]!r} to "
                f"{values[-1]!r} in {len(values)} points (expected {planned!r}); a sweep "
                f"journal records a range (numpy.linspace)")


def _sweep_args(model, param, start, stop, steps, analyses, method, smoothing, n, U, at):
    path = model.path if hasattr(model, "path") else _args.path("model", model)
    if not isinstance(param, str):
        raise TypeError(f"param={param!r}: expected a parameter name (docs/SWEEP.md)")
    if isinstance(analyses, str):
        analyses = [analyses]
    for a in analyses:
        if a not in _ANALYSES:
            raise ValueError(f"analyses: unknown analysis {a!r} (use {', '.join(_ANALYSES)})")
    args = ["sweep", path, "--param", param, "--from", _args.text(start), "--to",
            _args.text(stop), "--steps", str(steps)]
    if "floquet" in analyses:
        args.append("--floquet")
    if method is not None:
        args += ["--method", _args.choice("method", method, ("exact", "series"))]
    if smoothing is not None:
        args += ["--smoothing", _args.choice("smoothing", smoothing, ("one-sided", "smoothed"))]
    if n is not None:
        args += ["--n", _args.text(_args.number("n", n, positive=True))]
    if U is not None:
        args += ["--U", _args.text(_args.number("U", U))]
    for key, value in (at or {}).items():
        args += ["--at", f"{key}={_args.text(_args.number(f'at[{key!r}]', value))}"]
    return args


def _parameter_error(e, param):
    """The command names --param; the caller typed param=..."""
    text = str(e)
    if text.startswith("--param"):
        return ValueError(f"param={param!r}:" + text.split(":", 1)[1])
    return e


def _check_line(line, index, identity):
    doc = json.loads(line)
    if doc.get("index") != index or doc.get("sweep") != identity:
        raise RuntimeError(f"sweep point {index}: a worker returned the line of another sweep "
                           f"(index {doc.get('index')}; its model file differs?)")
    return doc


def _compute(args, plan, pending, client, append, progress):
    """Runs the pending points and calls append(index, line) as each one finishes."""
    total = len(pending)
    if client is None:
        for done, i in enumerate(pending, 1):
            append(i, plan.point(i))
            if progress:
                progress(f"sweep: {done}/{total} points")
        return
    from dask.distributed import as_completed
    futures = client.map(evaluate_point, [args] * total, pending, pure=False)
    index_of = {f.key: i for f, i in zip(futures, pending)}
    for done, future in enumerate(as_completed(futures), 1):
        append(index_of[future.key], future.result())
        if progress:
            progress(f"sweep: {done}/{total} points")


def _open_journal(journal, resume, identity, steps, progress):
    """({index: line} already in the journal, its writer), or ({}, None) without a journal.
    The writer closes the file when it is dropped (the end of the sweep call)."""
    if journal is None:
        return {}, None
    journal = os.fspath(journal)
    exists = os.path.exists(journal)
    if exists and not resume:
        raise FileExistsError(f"journal={journal!r}: exists; resume=True continues it, "
                              f"delete it to start over")
    lines, keep = {}, 0
    if exists:
        lines, keep, dropped = _flapbody.read_journal(journal, json.dumps(identity), steps)
        if dropped and progress:
            progress(f"sweep: {journal}: dropping a truncated last line ({dropped} bytes)")
    return lines, _flapbody.JournalWriter(journal, resume, keep)


def sweep(model, param, values, analyses=("stability",), client=None, journal="sweep.jsonl",
          resume=False, method=None, smoothing=None, n=None, U=None, at=None, progress=None):
    """Sweeps one parameter (``flapbody sweep``) with each point a task.

    model: a Model or a URDF / morphology .json path. param: a name of docs/SWEEP.md (e.g.
    ``"alpha_m"``, in its unit). values: the equally spaced values (``numpy.linspace``; the
    journal records from, to and steps). analyses: ``["stability"]`` (the averaged trim and
    stability, always) and optionally ``"floquet"``. client: a ``dask.distributed.Client``, or
    None to run in this process. journal: the JSON Lines file (None: none). resume: continue
    an existing journal (as ``--resume``); without it an existing journal is an error.
    method, smoothing, n, U, at: as ``flapbody sweep``.

    Returns a numpy structured array sorted by index: index, value, status, error, U_trim,
    max_real_eigenvalue, verdict, and with Floquet floquet_status, leading_modulus,
    floquet_verdict. The full lines: ``read_journal(journal)``.
    """
    start, stop, steps, vals = _range(values)
    args = _sweep_args(model, param, start, stop, steps, analyses, method, smoothing, n, U, at)
    try:
        plan = _flapbody.SweepPlan(args)
    except ValueError as e:
        raise _parameter_error(e, param) from None
    _check_spacing(vals, plan.values)
    identity = plan.identity
    lines, writer = _open_journal(journal, resume, identity, steps, progress)
    pending = [i for i in range(steps) if i not in lines]

    def append(index, line):
        _check_line(line, index, identity)
        if writer is not None:
            writer.append(line)
        lines[index] = line

    _compute(args, plan, pending, client, append, progress)
    return table([lines[i] for i in sorted(lines)])


def read_journal(path):
    """The lines of a sweep journal (the command's or this module's) as dicts, by index."""
    docs = {}
    with open(path) as f:
        for line in f:
            if line.endswith("\n"):
                d = json.loads(line)
                docs[d["index"]] = d
    return [docs[i] for i in sorted(docs)]


def table(lines):
    """Journal lines (text or dicts) as a numpy structured array sorted by index."""
    docs = sorted((json.loads(x) if isinstance(x, str) else x for x in lines),
                  key=lambda d: d["index"])
    floquet = any("floquet" in d for d in docs)
    fields = [("index", "i4"), ("value", "f8"), ("status", "U8"), ("error", "O"),
              ("U_trim", "f8"), ("max_real_eigenvalue", "f8"), ("verdict", "U32")]
    if floquet:
        fields += [("floquet_status", "U8"), ("leading_modulus", "f8"),
                   ("floquet_verdict", "U32")]
    out = np.zeros(len(docs), dtype=fields)
    for row, d in zip(out, docs):
        ok = d["status"] == "ok"
        row["index"], row["value"], row["status"] = d["index"], d["value"], d["status"]
        row["error"] = d.get("error", "")
        # A sweep at a given U (--U) evaluates instead of trimming: its U is under evaluated_at.
        given = d.get("evaluated_at", {}).get("U", math.nan)
        row["U_trim"] = d.get("U_trim", given) if ok else math.nan
        row["max_real_eigenvalue"] = (max(e[0] for e in d["eigenvalues"])
                                      if ok and d["eigenvalues"] else math.nan)
        row["verdict"] = d.get("verdict", "")
        if floquet:
            f = d.get("floquet", {})
            row["floquet_status"] = f.get("status", "")
            row["leading_modulus"] = f.get("leading_modulus", math.nan)
            row["floquet_verdict"] = f.get("verdict", "")
    return out
