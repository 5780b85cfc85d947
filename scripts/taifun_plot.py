#!/usr/bin/python3
"""Plots of TAIFUN files (PNG, matplotlib Agg backend; Debian python3 with h5py + matplotlib).

  taifun_plot.py history HISTORY.h5 [--point P] [--analysis FILE] [-o PNG]
      w/h over tau at plot point P (1-based; default: 'Analyse sol. at point' of the run, else the
      middle point) with the extrema and the envelope through them: the extrema of the history's
      /analysis group (or of --analysis FILE) when stored, else detected from slope changes.
  taifun_plot.py surface SURFACE.h5 [--times T1,T2,...] [-o PNG]
      snapshots of w/h(xi, eta) at the frames nearest to the given times (default: 4 frames).
  taifun_plot.py sweep STUDY.h5 [--quantity amplitude|omega|log_decrement] [-o PNG]
      LCO amplitude (or another quantity) over the swept parameter, coloured by classification.
  taifun_plot.py boundary STUDY.h5|CURVE.csv ... [-o PNG]
      critical lambda over Mach from several study files (schemas/study.json, one per Mach
      number) or CSV files (columns mach, lambda_crit).
  taifun_plot.py boundary BOUNDARY.h5 [--at NAME=VALUE ...] [-o PNG]
      a boundary file of taifun-boundary -o FILE.h5 (schemas/boundary.json): lambda_crit over the
      one axis of the map, or for two axes a map (filled contours) with the points marked;
      further axes are fixed by --at (nearest value; default the first).
  taifun_plot.py rootlocus BOUNDARY.h5 [--at NAME=VALUE ...] [-o PNG]
      V-g plot of one point of a boundary file written with --locus: growth rate Re p (top) and
      frequency Im p (bottom) of every branch over lambda, the critical branch labelled and the
      onset lambda_crit marked.
  taifun_plot.py flutter-mode BOUNDARY.h5 [--at NAME=VALUE ...] [-o PNG]
      the flutter mode of one point: modal amplitudes (|x_k|, Re, Im) and, when the file has the
      mode shape (--mode-grid), |w| and the phase on the plate (a line for the 2-D panel).
  taifun_plot.py trajectory HISTORY.h5 [--critical CURVE.csv] [--point P] [-o PNG]
      like thesis Fig. 5.18: deflection over M (left), lambda_actual and lambda_crit over M (right)
      from a history with mach[time] and lambda[time].

  taifun_plot.py margin MARGIN.csv|MARGIN.h5 [--factor F] [-o PNG]
      the flutter margin along a trajectory (taifun-boundary --along-trajectory): q_crit and
      q_flight over the flight time, the margin q_crit/q_flight and the speed margin with 1 and
      the design factor F (default 1.5) marked, the minimum annotated with its branch.

  taifun_plot.py map MAP.h5 [--overlay CSV] [--secondary-x|-y SCALE:LABEL] [-o PNG]
      the regions of a taifun-map file (schemas/map.json): one colour per motion (flat, buckled,
      lco, quasi-periodic, chaotic, diverged, undetermined) over its two axes (the first along
      x); --overlay draws a curve (CSV: x, y in the axes' units, e.g. a linear flutter onset).

File layouts: schemas/*.json, docs/surface.md. Exit status 0, 1 for bad input (one line on stderr).
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import h5py
except ImportError:  # pragma: no cover
    h5py = None

PROG = "taifun_plot.py"


class PlotError(Exception):
    pass


def text(v):
    if isinstance(v, (bytes, np.bytes_)):
        return v.decode()
    if isinstance(v, np.ndarray) and v.shape == ():
        return text(v[()])
    return v if isinstance(v, str) else str(v)


def open_h5(path):
    if h5py is None:
        raise PlotError("h5py is not installed (Debian: python3-h5py)")
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise PlotError(f"{path}: cannot open ({e})")


def need(f, name):
    if name not in f:
        raise PlotError(f"{f.filename}:/{name}: missing in the file")
    return f[name]


def si_scales(f):
    """The SI scales of a dimensioned case (Dimensioned values = .true.) from a file's /input and
    /derived groups (history, boundary file): thickness h [m], edges a, b [m], t0 [s per unit
    tau], D [N m], rho [kg/m^3]; None for a non-dimensional case (docs/units.md)."""
    g = f.get("input")
    if g is None or text(g.attrs.get("Dimensioned values", b".false.")).lower() not in (".true.", "true", "t"):
        return None
    d = f.get("derived")
    try:
        # h as the run used it (/derived si_thickness: a laminate's is its ply stack's; the
        # /input group holds the identifiers as given); older files: the Thickness given.
        h = float(d.attrs["si_thickness"]) if "si_thickness" in d.attrs else float(g.attrs["Thickness"])
        return {"h": h, "a": float(g.attrs["Edge a"]),
                "b": float(g.attrs["Edge b"]), "t0": float(d.attrs["si_time_scale"]),
                "D": float(d.attrs["si_bending_stiffness"]), "rho": float(d.attrs["si_fluid_density"]),
                "r": float(d.attrs.get("aspect_ratio", 0.0))}
    except (KeyError, TypeError, AttributeError):
        return None


def aspect_ratio_of(f):
    """a/b of the case of a file (0: the 2-D panel), from /derived or the root attribute."""
    for g in (f.get("derived"), f):
        if g is not None and "aspect_ratio" in g.attrs:
            return float(g.attrs["aspect_ratio"])
    return None


# Distinct colours for root-locus branches: a qualitative palette without red, which is kept for
# the critical branch alone (drawn thick, on top).
BRANCH_PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                  "#bcbd22", "#17becf", "#393b79", "#637939", "#8c6d31", "#7b4173", "#3182bd",
                  "#31a354", "#756bb1", "#636363", "#e6550d", "#969696", "#9c9ede"]
CRITICAL_COLOUR = "#d62728"


def extrema(t, w):
    """Local maxima and minima (index arrays) from sign changes of the slope, plateaus skipped."""
    d = np.diff(w)
    nz = np.nonzero(d)[0]
    if len(nz) < 2:
        return np.array([], int), np.array([], int)
    s = np.sign(d[nz])
    change = np.nonzero(s[1:] != s[:-1])[0]
    idx = nz[change + 1]  # first sample after the turning point
    maxima = idx[s[change] > 0]
    minima = idx[s[change] < 0]
    return maxima, minima


def analysis_extrema(f):
    """Extrema of the oscillation analysis stored in a file (schemas/history.json: group
    /analysis with extremum_tau, extremum_value, extremum_is_max [extremum]; 'Plot amplitudes').
    Returns (tau_max, w_max, tau_min, w_min) or None."""
    for g in (f.get("analysis"), f):
        if isinstance(g, h5py.Group) and "extremum_tau" in g and "extremum_value" in g:
            t, v = g["extremum_tau"][:], g["extremum_value"][:]
            if "extremum_is_max" in g:
                is_max = g["extremum_is_max"][:].astype(bool)
            else:
                is_max = v >= np.median(v)
            return t[is_max], v[is_max], t[~is_max], v[~is_max]
    return None


def save(fig, out):
    fig.tight_layout()
    tmp = os.path.join(os.path.dirname(os.path.abspath(out)), "." + os.path.basename(out) + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, out)
    print(f"{PROG}: wrote {out}", file=sys.stderr)


def default_point(f, n):
    p = None
    if "input" in f and "Analyse sol. at point" in f["input"].attrs:
        p = int(f["input"].attrs["Analyse sol. at point"])
    if p is None or not 1 <= p <= n:
        p = (n + 1) // 2
    return p


def cmd_history(a):
    with open_h5(a.file) as f:
        t = need(f, "time")[:]
        w = need(f, "w")[:]
        x = need(f, "x")[:]
        p = a.point or default_point(f, len(x))
        if not 1 <= p <= len(x):
            raise PlotError(f"--point {p}: the file has plot points 1..{len(x)}")
        wp = w[:, p - 1]
        si = si_scales(f)
        if si is not None and "time_s" in f and not a.nondimensional:
            t_axis, t_label = f["time_s"][:], "time t [s]"
            w_scale, w_label, si_axes = si["h"] * 1e3, "w [mm]", True
        else:
            t_axis, t_label, w_scale, w_label, si_axes = t, "tau", 1.0, "w/h", False
        title = text(f.attrs.get("title", "TAIFUN history"))
        # The run's lambda and the analysis verdict, when the file has them.
        notes = []
        if "derived" in f and "lambda" in f["derived"].attrs:
            notes.append(f"lambda = {float(f['derived'].attrs['lambda']):.6g}")
        if "analysis" in f and "classification" in f["analysis"].attrs:
            notes.append(text(f["analysis"].attrs["classification"]))
        if notes:
            title += " (" + ", ".join(notes) + ")"
        found = analysis_extrema(f) if not a.analysis else None
    if a.analysis:
        with open_h5(a.analysis) as af:
            found = analysis_extrema(af)
        if found is None:
            raise PlotError(f"{a.analysis}:/analysis/extremum_tau: missing (no extrema stored)")
    # SI axes for a dimensioned case (time in s, deflection in mm), w/h on the right.
    ts = (t_axis - t) if t_axis is not t else None  # offset of the flight time (trajectories)
    to_t = (lambda v: t_axis[0] + (v - t[0]) * (t_axis[-1] - t_axis[0]) / (t[-1] - t[0])) \
        if ts is not None and len(t) > 1 and t[-1] > t[0] else (lambda v: v)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    def twin_h(ax):
        # (a flag, not w_scale != 1: a 1 mm panel has w_scale 1 and still its SI axes)
        if si_axes:
            sec = ax.secondary_yaxis("right", functions=(lambda v: v / w_scale, lambda v: v * w_scale))
            sec.set_ylabel("w/h")
    if a.log:  # |w/h| on a log axis: growth and decay are straight lines
        ax.semilogy(to_t(t), abs(wp) * w_scale, lw=0.6, color="0.2",
                    label=f"|{w_label.split()[0]}| at xi = {x[p - 1]:.3g}")
        ax.set_xlabel(t_label)
        ax.set_ylabel(f"|{w_label.split()[0]}|" + (" [mm]" if si_axes else ""))
        ax.set_title(f"{title}: {os.path.basename(a.file)}", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="best")
        twin_h(ax)
        save(fig, a.output or "history.png")
        return
    ax.plot(to_t(t), wp * w_scale, lw=0.8, color="0.2", label=f"{w_label.split()[0]} at xi = {x[p - 1]:.3g}")
    if found is not None:
        tmax, vmax, tmin, vmin = found
        src = "analysis"
    else:
        imax, imin = extrema(t, wp)
        tmax, vmax, tmin, vmin = t[imax], wp[imax], t[imin], wp[imin]
        src = "detected"
    tmax, tmin = to_t(np.asarray(tmax)), to_t(np.asarray(tmin))
    vmax, vmin = np.asarray(vmax) * w_scale, np.asarray(vmin) * w_scale
    ax.plot(tmax, vmax, "v", ms=4, color="tab:red", label=f"maxima ({len(tmax)}, {src})")
    ax.plot(tmin, vmin, "^", ms=4, color="tab:blue", label=f"minima ({len(tmin)}, {src})")
    if len(tmax) > 1:
        ax.plot(tmax, vmax, "--", lw=0.8, color="tab:red", label="envelope")
    if len(tmin) > 1:
        ax.plot(tmin, vmin, "--", lw=0.8, color="tab:blue")
    ax.set_xlabel(t_label)
    ax.set_ylabel(w_label)
    twin_h(ax)
    ax.set_title(f"{title}: {os.path.basename(a.file)}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    save(fig, a.output or "history.png")


def cmd_surface(a):
    with open_h5(a.file) as f:
        t = need(f, "time")[:]
        x, y, wds = need(f, "x")[:], need(f, "y")[:], need(f, "w")
        if len(t) == 0:
            raise PlotError(f"{a.file}: the surface file has no frames")
        if a.times:
            want = [float(s) for s in a.times.split(",")]
            frames = [int(np.argmin(np.abs(t - v))) for v in want]
        else:
            frames = sorted(set(np.linspace(0, len(t) - 1, min(4, len(t))).round().astype(int)))
        si = "x_m" in f and "w_m" in f and not a.nondimensional
        snaps = [(f["w_m"][k] * 1e3 if si else wds[k]) for k in frames]
        r = float(f.attrs.get("aspect_ratio", 0.0))
        if si:  # the panel in metres (a 2-D panel: a strip of height a/4)
            X = f["x_m"][:]
            Y = f["y_m"][:] if "y_m" in f else None
            ts = f["time_s"][:] if "time_s" in f else None
        else:
            X, Y, ts = x, None, None
    # Physical proportions: y in units of a is eta b / a = eta / r.
    if Y is None:
        Y = y / r if r > 0 else y * (X[-1] - X[0]) / 4
    xl, yl = ("x [m]", "y [m]") if si else ("x/a", "y/a" if r > 0 else "(2-D panel: no width)")
    vmax = max(float(np.abs(s).max()) for s in snaps) or 1.0
    n = len(frames)
    cols = min(n, 2)
    rows = (n + cols - 1) // cols
    width = float(X[-1] - X[0]) or 1.0
    height = float(Y[-1] - Y[0]) or width / 4
    cell = 4.6
    fig, axes = plt.subplots(rows, cols, figsize=(cell * cols, max(2.2, min(cell * height / width, 7.0) + 1.2) * rows),
                             squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    for ax, k, snap in zip(axes.ravel(), frames, snaps):
        m = ax.pcolormesh(X, Y, snap, shading="gouraud" if len(x) > 1 and len(y) > 1 else "auto",
                          cmap="RdBu_r", vmin=-vmax, vmax=vmax)
        ax.set_title(f"t = {ts[k]:.5g} s (tau = {t[k]:.5g})" if ts is not None else f"tau = {t[k]:.5g}",
                     fontsize=9)
        ax.set_xlabel(xl + "   (flow ->)")
        ax.set_ylabel(yl)
        ax.set_aspect("equal")
        fig.colorbar(m, ax=ax, label="w [mm]" if si else "w/h", shrink=0.6)
    save(fig, a.output or "surface.png")


CLASS_NAMES = ["damped", "sustained", "excited", "undetermined"]  # schemas/study.json flags


def read_study(path):
    """A study file (schemas/study.json): parameter_value[run], classification[run] (int flags
    0 damped, 1 sustained, 2 excited, 3 undetermined, or strings), log_decrement, amplitude,
    omega [run] (rad per unit tau); attributes parameter, critical_value / critical_lower / critical_upper
    (adjustment); the Mach number in /derived (or a root attribute mach)."""
    with open_h5(path) as f:
        d = {}
        for k in ("parameter_value", "classification", "log_decrement", "amplitude", "omega"):
            if k in f:
                ds = f[k]
                v = ds[:]
                if k == "classification" and v.dtype.kind in "iu":
                    names = CLASS_NAMES
                    if "flag_meanings" in ds.attrs:
                        names = text(ds.attrs["flag_meanings"]).split()
                        vals = list(ds.attrs.get("flag_values", range(len(names))))
                        lut = dict(zip((int(x) for x in vals), names))
                    else:
                        lut = dict(enumerate(names))
                    v = np.array([lut.get(int(c), "undetermined") for c in v])
                elif v.dtype.kind in "SOU":
                    v = np.array([text(c) for c in v])
                d[k] = v
        if "parameter_value" not in d:
            raise PlotError(f"{path}:/parameter_value: missing (not a study file)")
        d["parameter"] = text(f.attrs.get("parameter", "parameter"))
        mach = f.attrs.get("mach")
        if mach is None and "derived" in f:
            mach = f["derived"].attrs.get("mach")
        d["mach"] = None if mach is None else float(mach)
        for k in ("critical_value", "critical_lower", "critical_upper"):
            d[k] = float(f.attrs[k]) if k in f.attrs else None
    return d


COLORS = {"damped": "tab:blue", "sustained": "tab:green", "lco": "tab:green",
          "excited": "tab:red", "diverged": "black", "undetermined": "0.6", "undecided": "0.6"}


def cmd_sweep(a):
    d = read_study(a.file)
    q = a.quantity
    if q not in d:
        raise PlotError(f"{a.file}:/{q}: missing in the study file")
    pv, yv = d["parameter_value"], d[q]
    order = np.argsort(pv)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(pv[order], yv[order], "-", lw=0.8, color="0.6")
    cls = d.get("classification", np.array(["undetermined"] * len(pv)))
    for c in sorted(set(cls)):
        sel = cls == c
        ax.plot(pv[sel], yv[sel], "o", color=COLORS.get(c.lower(), "tab:purple"), label=c)
    if d["critical_value"] is not None:
        ax.axvline(d["critical_value"], ls="--", color="k", lw=0.8, label="critical value")
    ax.set_xlabel(d["parameter"])
    ax.set_ylabel({"amplitude": "LCO amplitude a/h", "omega": "omega [rad per unit tau]",
                   "log_decrement": "log. decrement"}.get(q, q))
    ax.set_title(f"sweep of {d['parameter']}: {os.path.basename(a.file)}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, a.output or "sweep.png")


def critical_from_study(d, path):
    if d["critical_value"] is not None:
        return d["critical_value"]
    if d["critical_lower"] is not None and d["critical_upper"] is not None:
        return 0.5 * (d["critical_lower"] + d["critical_upper"])
    if "classification" not in d:
        raise PlotError(f"{path}: no critical_value attribute and no classification")
    pv, cls = d["parameter_value"], d["classification"]
    o = np.argsort(pv)
    pv, cls = pv[o], cls[o]
    keep = np.array([c.lower() != "undetermined" for c in cls])
    pv, cls = pv[keep], cls[keep]
    stable = np.array([c.lower() == "damped" for c in cls])
    for i in range(len(pv) - 1):
        if stable[i] and not stable[i + 1]:
            return 0.5 * (pv[i] + pv[i + 1])
    raise PlotError(f"{path}: the classification does not change from damped to not damped")


def read_curve(path):
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise PlotError(f"{path}: empty CSV")
    head = [h.strip().lower() for h in rows[0]]
    try:
        im = head.index("mach")
        # lambda_crit (a margins CSV also has lambda_flight), else the first lambda column
        il = head.index("lambda_crit") if "lambda_crit" in head else \
            next(i for i, h in enumerate(head) if h.startswith("lambda"))
        rows = rows[1:]
    except (ValueError, StopIteration):
        im, il = 0, 1
    try:
        m = np.array([float(r[im]) for r in rows])
        lam = np.array([float(r[il]) for r in rows])
    except (ValueError, IndexError):
        raise PlotError(f"{path}: expected columns mach, lambda_crit")
    o = np.argsort(m)
    return m[o], lam[o]


def cmd_boundary(a):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    if len(a.files) == 1 and not a.files[0].lower().endswith((".csv", ".txt", ".tsv")):
        d = read_boundary(a.files[0])  # a boundary file: its own plot (line or map)
        if d is not None:
            plt.close(fig)
            return cmd_boundary_file(d, a)
    pts = []
    for path in a.files:
        if path.lower().endswith((".csv", ".txt", ".tsv")):
            m, lam = read_curve(path)
            ax.plot(m, lam, "-o", ms=3, label=os.path.basename(path))
        else:
            d = read_study(path)
            if d["mach"] is None:
                raise PlotError(f"{path}:/derived: no mach attribute (study file)")
            pts.append((d["mach"], critical_from_study(d, path)))
    if pts:
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-s", color="k", ms=4, label="studies")
    ax.set_xlabel("Mach number M")
    ax.set_ylabel("critical lambda")
    ax.set_title("stability boundary")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, a.output or "boundary.png")


# --- boundary files (taifun-boundary -o FILE.h5, schemas/boundary.json) ---------------------


def read_boundary(path):
    """The boundary file as a dict of numpy arrays, or None for another kind of HDF5 file."""
    with open_h5(path) as f:
        if text(f.attrs.get("taifun_file_kind", b"")) != "boundary":
            return None
        dims = text(need(f, "lambda_crit").parent.attrs.get("map_dimensions", b"")).split()
        if not dims:
            raise PlotError(f"{path}: no map_dimensions attribute")
        d = {"path": path, "dims": dims,
             "axes": [(n, text(need(f, n).attrs.get("taifun_identifier", n)), need(f, n)[:])
                      for n in dims],
             "axis_units": [text(need(f, n).attrs.get("units", b"1")) for n in dims]}
        for v in ("lambda_crit", "branch", "found", "mode_real", "mode_imag", "mode_m", "mode_n"):
            d[v] = need(f, v)[()]
        # omega (rad per unit tau); files of schema version 1 call it frequency.
        d["omega"] = need(f, "omega" if "omega" in f else "frequency")[()]
        for v in ("lambda", "growth", "locus_branch", "x", "y", "mode_shape_abs", "mode_shape_phase",
                  "q_crit", "velocity_crit", "frequency_hz"):
            d[v] = f[v][()] if v in f else None
        bo = "branch_omega" if "branch_omega" in f else "branch_frequency"
        d["branch_omega"] = f[bo][()] if bo in f else None
        d["aerodynamics"] = text(f.attrs.get("aerodynamics", b""))
        d["edges"] = text(f.attrs.get("edges", b""))
        d["si"] = si_scales(f)
        d["aspect_ratio"] = aspect_ratio_of(f)
    return d


def select_point(d, at):
    """Index tuple of the point: --at NAME=VALUE (dimension name or input identifier; nearest
    value), every other axis at its first value."""
    idx = [0] * len(d["axes"])
    for spec in at or []:
        if "=" not in spec:
            raise PlotError(f"--at {spec!r}: expected NAME=VALUE")
        name, value = (x.strip() for x in spec.split("=", 1))
        k = next((i for i, (n, ident, _) in enumerate(d["axes"])
                  if name.lower() in (n.lower(), ident.lower())), None)
        if k is None:
            raise PlotError(f"--at {spec!r}: no axis {name!r} (axes: {', '.join(d['dims'])})")
        try:
            v = float(value)
        except ValueError:
            raise PlotError(f"--at {spec!r}: not a number")
        idx[k] = int(np.argmin(np.abs(d["axes"][k][2] - v)))
    return tuple(idx)


def axis_label(d, k):
    """The identifier of axis k with its units ("Ply angle (2,15) [deg]"; none when '1')."""
    units = d.get("axis_units", ["1"] * len(d["axes"]))[k]
    return d["axes"][k][1] + (f" [{units}]" if units not in ("1", "") else "")


def per_point_scale(lam, q):
    """True when q_crit / lambda_crit differs between the points (beyond round-off): the points'
    reference D or edge a differ, so a single q axis beside lambda would be wrong."""
    ok = np.isfinite(lam) & np.isfinite(q) & (lam != 0)
    if ok.sum() < 2:
        return False
    r = q[ok] / lam[ok]
    return bool(np.ptp(r) > 1e-9 * np.abs(r).max())


def point_label(d, idx):
    return ", ".join(f"{ident} = {vals[i]:.6g}" for (_, ident, vals), i in zip(d["axes"], idx))


def cmd_boundary_file(d, a):
    lam = d["lambda_crit"]
    free = [k for k, (_, _, v) in enumerate(d["axes"]) if len(v) > 1]
    fixed = list(select_point(d, a.at))
    if len(free) > 2:
        named = {x.split("=", 1)[0].strip().lower() for x in (a.at or [])}
        free = [k for k in free if d["axes"][k][0] not in named and
                d["axes"][k][1].lower() not in named][:2]
    if len(free) <= 1:
        k = free[0] if free else 0
        sl = tuple(slice(None) if i == k else fixed[i] for i in range(lam.ndim))
        x, y = d["axes"][k][2], lam[sl]
        fig, ax = plt.subplots(figsize=(7, 4.5))
        ax.plot(x, y, "-o", ms=3, color="k", label="lambda_crit")
        nf = ~np.isfinite(y)
        if nf.any():
            ax.plot(x[nf], np.full(nf.sum(), np.nanmax(y) if np.isfinite(y).any() else 1.0),
                    "x", color="tab:red", label="not found")
        ax.set_xlabel(axis_label(d, k))
        ax.set_ylabel("critical lambda")
        si = d.get("si")
        q = d["q_crit"][sl] if d.get("q_crit") is not None else None
        if si is not None and q is not None and per_point_scale(y, q):
            # lambda is made non-dimensional with each point's own D (a ply angle, a thickness, an
            # edge length on the axis): q_crit is not one scale of lambda, so it is its own curve.
            axq = ax.twinx()
            axq.plot(x, q / 1e3, "-s", ms=3, color="tab:blue", label="q_crit (right)")
            axq.set_ylabel("critical dynamic pressure q_crit [kPa]", color="tab:blue")
            axq.tick_params(axis="y", colors="tab:blue")
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = axq.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize=8)
        else:
            if si is not None:  # q_crit = lambda D / (2 a^3), in kPa
                kq = si["D"] / (2 * si["a"] ** 3) / 1e3
                sec = ax.secondary_yaxis("right", functions=(lambda v: v * kq, lambda v: v / kq))
                sec.set_ylabel("critical dynamic pressure q_crit [kPa]")
            ax.legend(fontsize=8)
    else:
        k0, k1 = free
        sl = tuple(slice(None) if i in (k0, k1) else fixed[i] for i in range(lam.ndim))
        z = lam[sl]  # [k0, k1] in file order
        zlabel = "critical lambda"
        q = d["q_crit"][sl] if d.get("q_crit") is not None else None
        if d.get("si") is not None and q is not None and per_point_scale(z.ravel(), q.ravel()):
            # lambda's reference D or edge a changes over the map: only q_crit compares points.
            z, zlabel = q / 1e3, "critical dynamic pressure q_crit [kPa]"
        x, y = d["axes"][k0][2], d["axes"][k1][2]
        fig, ax = plt.subplots(figsize=(7.5, 5))
        Z = np.ma.masked_invalid(z.T)
        if min(len(x), len(y)) >= 2 and Z.count() >= 4:
            cs = ax.contourf(x, y, Z, levels=14, cmap="viridis")
            ax.contour(x, y, Z, levels=cs.levels, colors="k", linewidths=0.4)
        else:
            cs = ax.pcolormesh(x, y, Z, shading="nearest", cmap="viridis")
        fig.colorbar(cs, ax=ax, label=zlabel)
        X, Y = np.meshgrid(x, y)
        ax.plot(X.ravel(), Y.ravel(), ".", color="w", ms=2)
        nf = ~np.isfinite(z.T)
        if nf.any():
            ax.plot(X[nf], Y[nf], "x", color="tab:red", label="not found")
            ax.legend(fontsize=8)
        ax.set_xlabel(axis_label(d, k0))
        ax.set_ylabel(axis_label(d, k1))
    ax.set_title(f"flutter boundary ({d['aerodynamics']}, {d['edges']})")
    ax.grid(alpha=0.3)
    save(fig, a.output or "boundary.png")


def cmd_rootlocus(a):
    d = read_boundary(a.file)
    if d is None:
        raise PlotError(f"{a.file}: not a boundary file (taifun-boundary -o FILE.h5)")
    if d["growth"] is None:
        raise PlotError(f"{a.file}: no root locus (run taifun-boundary with --locus FROM:TO:N)")
    idx = select_point(d, a.at)
    lam, g, fq = d["lambda"], d["growth"][idx], d["branch_omega"][idx]
    crit = int(d["branch"][idx])
    lc = float(d["lambda_crit"][idx])
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    others = 0
    for b in range(g.shape[1]):
        ok = np.isfinite(g[:, b])
        if not ok.any():
            continue
        num = b + 1
        is_crit = num == crit
        label = f"branch {num}" + (" (critical)" if is_crit else "")
        if is_crit:
            style = dict(color=CRITICAL_COLOUR, lw=2.6, zorder=4)
        else:
            style = dict(color=BRANCH_PALETTE[others % len(BRANCH_PALETTE)], lw=0.9, zorder=2,
                         alpha=0.85)
            others += 1
        ax1.plot(lam[ok], g[ok, b], "-o", ms=2.5, label=label, **style)
        ax2.plot(lam[ok], fq[ok, b], "-o", ms=2.5, **style)
    ax1.axhline(0, color="k", lw=0.8)
    if np.isfinite(lc):
        for ax in (ax1, ax2):
            ax.axvline(lc, color=CRITICAL_COLOUR, ls="--", lw=1)
        ax1.plot([lc], [0], "D", color=CRITICAL_COLOUR, ms=7, zorder=5)
        # The label inside the axes (never over the title), on the side of the onset with room,
        # with an arrow to it.
        x0, x1 = ax1.get_xlim()
        frac = (lc - x0) / (x1 - x0) if x1 > x0 else 0.5
        ax1.annotate(f"onset lambda_crit = {lc:.5g}\n(branch {crit})", (lc, 0),
                     xycoords="data", textcoords="axes fraction",
                     xytext=(frac + 0.04 if frac < 0.6 else frac - 0.34, 0.12), fontsize=9,
                     color=CRITICAL_COLOUR, annotation_clip=False,
                     bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
                     arrowprops=dict(arrowstyle="-", color=CRITICAL_COLOUR, lw=0.8))
        ax2.plot([lc], [float(d["omega"][idx])], "D", color=CRITICAL_COLOUR, ms=7, zorder=5)
    ax1.set_ylabel("growth rate Re p [1/tau]")
    ax2.set_ylabel("omega = Im p [rad/tau]")
    ax2.set_xlabel("lambda")
    ax1.set_title(f"root locus: {point_label(d, idx)}")
    ax1.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    ax1.legend(fontsize=7, ncol=2)
    save(fig, a.output or "rootlocus.png")


def cmd_flutter_mode(a):
    d = read_boundary(a.file)
    if d is None:
        raise PlotError(f"{a.file}: not a boundary file (taifun-boundary -o FILE.h5)")
    idx = select_point(d, a.at)
    if not int(d["found"][idx]):
        raise PlotError(f"{a.file}: no boundary at {point_label(d, idx)} (lambda_crit = NaN)")
    x = d["mode_real"][idx] + 1j * d["mode_imag"][idx]
    ok = np.isfinite(x)
    shape = d["mode_shape_abs"]
    plate = shape is not None and d["y"] is not None
    ncol = 1 if shape is None else (3 if plate else 2)
    fig, axs = plt.subplots(1, ncol, figsize=(5.2 * ncol, 4.3))
    axs = np.atleast_1d(axs)
    k = np.arange(1, len(x) + 1)[ok]
    labels = [f"{m},{n}" if d["y"] is not None or int(n) != 1 else f"{m}"
              for m, n in zip(d["mode_m"][ok], d["mode_n"][ok])]
    ax = axs[0]
    ax.bar(k - 0.27, np.abs(x[ok]), 0.27, color="0.3", label="|x_k|")
    ax.bar(k, x[ok].real, 0.27, color="tab:blue", label="Re x_k")
    ax.bar(k + 0.27, x[ok].imag, 0.27, color="tab:orange", label="Im x_k")
    ax.set_xticks(k)
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_xlabel("mode (m,n)" if d["y"] is not None else "mode m")
    ax.set_ylabel("modal amplitude")
    ax.axhline(0, color="k", lw=0.6)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    hz = d.get("frequency_hz")
    ax.set_title(f"flutter mode, branch {int(d['branch'][idx])}, lambda = "
                 f"{float(d['lambda_crit'][idx]):.5g}"
                 + (f", {float(hz[idx]):.4g} Hz" if hz is not None else ""), fontsize=10)
    if shape is not None:
        w, ph = shape[idx], d["mode_shape_phase"][idx]
        if plate:
            # Physical proportions: x/a and y/a = eta / r (metres for a dimensioned case).
            r = d.get("aspect_ratio") or 1.0
            si = d.get("si")
            X, Y = (d["x"] * si["a"], d["y"] * si["b"]) if si else (d["x"], d["y"] / r)
            xl, yl = ("x [m] (flow ->)", "y [m]") if si else ("x/a (flow ->)", "y/a")
            for axx, z, lab, cm in ((axs[1], w, "|w|", "viridis"), (axs[2], ph, "phase [rad]",
                                                                    "twilight")):
                lim = dict(vmin=-np.pi, vmax=np.pi) if cm == "twilight" else {}
                im = axx.pcolormesh(X, Y, z, shading="gouraud", cmap=cm, **lim)
                fig.colorbar(im, ax=axx, label=lab, shrink=0.8)
                axx.set_xlabel(xl)
                axx.set_ylabel(yl)
                axx.set_aspect("equal")
                axx.set_title(lab + " of the flutter mode", fontsize=10)
        else:
            axx = axs[1]
            si = d.get("si")
            X = d["x"] * si["a"] if si else d["x"]
            axx.plot(X, w, "-", color="k", label="|w|")
            axx.set_xlabel("x [m] (flow ->)" if si else "x/a (flow ->)")
            axx.set_ylabel("|w| (largest modal amplitude 1)")
            ax2 = axx.twinx()
            ax2.plot(X, ph, "--", color="tab:purple", label="phase")
            ax2.set_ylabel("phase [rad]", color="tab:purple")
            axx.grid(alpha=0.3)
            axx.set_title("flutter mode shape (2-D panel)", fontsize=10)
    fig.suptitle(point_label(d, idx), fontsize=9)
    save(fig, a.output or "flutter-mode.png")


def cmd_trajectory(a):
    with open_h5(a.file) as f:
        mach, lam = need(f, "mach")[:], need(f, "lambda")[:]
        w, x = need(f, "w")[:], need(f, "x")[:]
        p = a.point or default_point(f, len(x))
        wp = w[:, p - 1]
        si = si_scales(f)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax1.plot(mach, wp, lw=0.6, color="0.3", label=f"w/h at xi = {x[p - 1]:.3g}")
    imax, imin = extrema(np.arange(len(wp)), wp)
    if len(imax) > 1:
        ax1.plot(mach[imax], wp[imax], ":", color="tab:red", label="maxima")
    if len(imin) > 1:
        ax1.plot(mach[imin], wp[imin], ":", color="tab:blue", label="minima")
    ax1.set_xlabel("Mach number M")
    ax1.set_ylabel("w/h")
    ax1.set_title("deflection along the trajectory")
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=8)
    ax2.plot(mach, lam, "-", color="k", label="lambda_act")
    if a.critical:
        m, lc = read_curve(a.critical)
        ax2.plot(m, lc, "--", color="tab:red", label="lambda_crit*")
    ax2.set_xlabel("Mach number M")
    ax2.set_ylabel("lambda")
    if si is not None:  # q = lambda D / (2 a^3), in kPa
        kq = si["D"] / (2 * si["a"] ** 3) / 1e3
        sec = ax2.secondary_yaxis("right", functions=(lambda v: v * kq, lambda v: v / kq))
        sec.set_ylabel("q [kPa]")
        hsec = ax1.secondary_yaxis("right", functions=(lambda v: v * si["h"] * 1e3,
                                                       lambda v: v / (si["h"] * 1e3)))
        hsec.set_ylabel("w [mm]")
    ax2.set_title("dynamic pressure")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    save(fig, a.output or "trajectory.png")

def read_table(path):
    """A CSV with a header row (comment lines '#' skipped): {column: numpy array} (NaN for
    'nan' and empty cells; text columns kept as strings)."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    if len(rows) < 2:
        raise PlotError(f"{path}: no data rows")
    head = [h.strip() for h in rows[0]]
    cols = {}
    for i, h in enumerate(head):
        vals = [r[i].strip() if i < len(r) else "" for r in rows[1:]]
        try:
            cols[h] = np.array([float(v) if v not in ("", "nan") else np.nan for v in vals])
        except ValueError:
            cols[h] = np.array(vals)
    return cols


def read_margins(path):
    """The margins along a trajectory from the CSV or the HDF5 boundary file of taifun-boundary
    --along-trajectory, as CSV column names: {column: numpy array}."""
    if not path.endswith((".h5", ".hdf5", ".nc")):
        return read_table(path)
    with open_h5(path) as f:
        if text(f.attrs.get("taifun_file_kind", b"")) != "boundary" or \
                text(f.attrs.get("map_dimensions", b"")) != "time":
            raise PlotError(f"{path}: not a boundary file along a trajectory (map_dimensions "
                            "'time'; write it with taifun-boundary --along-trajectory -o FILE.h5)")
        d = {}
        tname = "t_s" if text(f["time"].attrs.get("units", b"1")) == "s" else "tau_as_written"
        d[tname] = f["time"][()]
        names = {"tau": "tau", "mach": "mach", "margin_q": "margin_q",
                 "margin_speed": "margin_speed", "lambda_flight": "lambda_flight",
                 "lambda_crit": "lambda_crit", "q_flight": "q_flight_pa", "q_crit": "q_crit_pa",
                 "branch": "branch", "status": "status_code"}
        for v, k in names.items():
            if v in f:
                d[k] = np.asarray(f[v][()], dtype=float)
        if "branch" in d:
            d["branch"] = np.where(d["branch"] > 0, d["branch"], np.nan)
        if "status_code" in d:
            d["status"] = np.where(d["status_code"] == 2, "failed",
                                   np.where(d["status_code"] == 1, "not_found", "found"))
        if "tau_as_written" in d:
            d["tau"] = d["tau_as_written"]
    return d


def cmd_margin(a):
    """Flutter margin along a trajectory (taifun-boundary --along-trajectory): q_crit and q_flight
    over the flight time (top), the margin q_crit / q_flight and the speed margin (bottom) with the
    design margins marked: 1 (flutter) and --factor; the minimum annotated with its branch."""
    d = read_margins(a.file)
    for k in ("margin_q", "mach"):
        if k not in d:
            raise PlotError(f"{a.file}: no column {k!r} (write it with taifun-boundary "
                            "--along-trajectory)")
    if "t_s" in d and np.isfinite(d["t_s"]).any():
        x, xl = d["t_s"], "flight time t [s]"
    else:
        x, xl = d["tau"], "tau"
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.5, 7), sharex=True)
    si = "q_crit_pa" in d and np.isfinite(d["q_crit_pa"]).any()
    if si:
        ax1.plot(x, d["q_flight_pa"] / 1e3, "-", color="k", lw=1.5, label="q flight")
        ax1.plot(x, d["q_crit_pa"] / 1e3, "-o", ms=3, color=CRITICAL_COLOUR, lw=1.5,
                 label="q_crit (flutter boundary at the row's M and mu)")
        ax1.set_ylabel("dynamic pressure [kPa]")
    else:
        ax1.plot(x, d["lambda_flight"], "-", color="k", lw=1.5, label="lambda flight")
        ax1.plot(x, d["lambda_crit"], "-o", ms=3, color=CRITICAL_COLOUR, lw=1.5, label="lambda_crit")
        ax1.set_ylabel("lambda")
    ax1.set_yscale("log")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=8)
    mq = d["margin_q"]
    ax2.plot(x, mq, "-o", ms=3, color="k", lw=1.5, label="margin q_crit / q_flight")
    if "margin_speed" in d:
        ax2.plot(x, d["margin_speed"], "--", color="tab:blue", lw=1.2,
                 label="speed margin U_crit / U_flight")
    ax2.axhline(1.0, color=CRITICAL_COLOUR, lw=1.5, label="1: flutter")
    ax2.axhline(a.factor, color="tab:orange", lw=1.2, ls="-.", label=f"design factor {a.factor:g}")
    ok = np.isfinite(mq)
    if ok.any():
        i = int(np.nanargmin(np.where(ok, mq, np.nan)))
        br = ""
        if "branch" in d and np.isfinite(d["branch"][i]):
            br = f", branch {int(d['branch'][i])}"
        ax2.plot([x[i]], [mq[i]], "D", color=CRITICAL_COLOUR if mq[i] < a.factor else "k", ms=8, zorder=5)
        ax2.annotate(f"minimum {mq[i]:.3g} at {xl.split()[0] if 'tau' in xl else 't'} = {x[i]:.4g}"
                     f"{' s' if 't_s' in d else ''}, M = {d['mach'][i]:.3g}{br}", (x[i], mq[i]),
                     textcoords="offset points", xytext=(12, -4), fontsize=9, va="top",
                     bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.6", alpha=0.9))
    status = d.get("status")
    failed = np.array([str(v) == "failed" for v in status]) if status is not None else ~ok & False
    missing = ~ok & ~failed
    lo = np.nanmin(mq) if ok.any() else 1.0
    if missing.any():
        top = np.nanmax(mq) if ok.any() else 1.0
        ax2.plot(x[missing], np.full(missing.sum(), top), "^", color="0.5",
                 label="no boundary below --lambda-limit (margin above)")
    if failed.any():  # rows not computed (outside the model's Mach range, the atmosphere, ...)
        ax2.plot(x[failed], np.full(failed.sum(), min(lo, 1.0) / 1.25), "x", color="0.35", ms=7,
                 label="row not computed (status failed: see reason)")
    ax2.set_yscale("log")
    ax2.set_ylabel("margin [-]")
    ax2.set_xlabel(xl)
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8, loc="best")
    ax1.set_title(a.title or f"flutter margin along the trajectory: {os.path.basename(a.file)}",
                  fontsize=10)
    save(fig, a.output or "margin.png")


MOTION_COLOURS = {"flat": "#d9d9d9", "buckled": "#4daf4a", "lco": "#377eb8",
                  "quasi-periodic": "#984ea3", "chaotic": "#e41a1c", "diverged": "#000000",
                  "undetermined": "#ffff99"}


def cmd_map(a):
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    with open_h5(a.file) as f:
        if text(f.attrs.get("taifun_file_kind", b"")) != "map":
            raise PlotError(f"{a.file}: not a taifun-map file (taifun_file_kind != 'map')")
        mot = need(f, "motion")
        codes = mot[()]
        meanings = text(mot.attrs["flag_meanings"]).split()
        values = [int(v) for v in mot.attrs["flag_values"]]
        axes = []
        for dim in mot.dims:
            if len(dim) == 0:
                raise PlotError(f"{a.file}:/motion: a dimension without coordinate")
            c = dim[0]
            axes.append((c[()], text(c.attrs.get("long_name", c.name)), text(c.attrs.get("units", ""))))
    if codes.ndim == 1:
        codes = codes[:, None]
        axes.append((np.array([0.0]), "", ""))
    if codes.ndim != 2:
        raise PlotError(f"{a.file}: the map has {codes.ndim} axes; the plot draws 1 or 2")
    (xv, xl, xu), (yv, yl, yu) = axes
    colours = [MOTION_COLOURS.get(m, "#ffffff") for m in meanings]
    cmap = ListedColormap(colours)

    def edges(v):
        v = np.asarray(v, float)
        if len(v) == 1:
            return np.array([v[0] - 0.5, v[0] + 0.5])
        mid = (v[1:] + v[:-1]) / 2
        return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])

    idx = np.vectorize(lambda c: values.index(int(c)) if int(c) in values else len(values) - 1)(codes)
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    ax.pcolormesh(edges(xv), edges(yv), idx.T, cmap=cmap, vmin=-0.5, vmax=len(colours) - 0.5,
                  shading="flat", edgecolors="face")
    if a.overlay:
        ox, oy = read_curve(a.overlay)
        ax.plot(ox, oy, "k--", lw=1.5, label=a.overlay_label or os.path.basename(a.overlay))
    present = sorted(set(int(i) for i in idx.ravel()))
    handles = [Patch(facecolor=colours[i], edgecolor="0.3", label=meanings[i]) for i in present]
    if a.overlay:
        handles.append(ax.get_lines()[-1])
    ax.legend(handles=handles, fontsize=8, loc="best", framealpha=0.85)
    unit = lambda u: f" [{u}]" if u and u not in ("1", "-") else ""
    ax.set_xlabel(xl + unit(xu))
    ax.set_ylabel(yl + unit(yu))
    for spec, which in ((a.secondary_x, "x"), (a.secondary_y, "y")):
        if spec:  # "SCALE:LABEL": a second axis showing the values times SCALE
            try:
                k, label = spec.split(":", 1)
                k = float(k)
            except ValueError:
                raise PlotError(f"--secondary-{which} {spec!r}: expected SCALE:LABEL")
            fns = (lambda v, k=k: v * k, lambda v, k=k: v / k)  # bound now, not at draw time
            sec = (ax.secondary_xaxis("top", functions=fns) if which == "x"
                   else ax.secondary_yaxis("right", functions=fns))
            sec.set_xlabel(label) if which == "x" else sec.set_ylabel(label)
    ax.set_title(a.title or f"motion map: {os.path.basename(a.file)} ({codes.size} points)")
    save(fig, a.output or "map.png")


def run_map(a):
    try:
        cmd_map(a)
    except PlotError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    except (OSError, KeyError, ValueError) as e:
        print(f"{PROG}: map: {e}", file=sys.stderr)
        return 1
    return 0


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = ap.add_subparsers(dest="cmd", required=True)
    h = sub.add_parser("history", help="w/h over tau with extrema and envelope")
    h.add_argument("file")
    h.add_argument("--point", type=int)
    h.add_argument("--log", action="store_true", help="|w/h| on a logarithmic axis")
    h.add_argument("--nondimensional", action="store_true",
                   help="tau and w/h axes also for a dimensioned case (default: t [s], w [mm])")
    h.add_argument("--analysis", help="file with /analysis/extremum_tau, extremum_value "
                   "(default: the history's own /analysis group when present)")
    s = sub.add_parser("surface", help="snapshots of the surface deflection")
    s.add_argument("file")
    s.add_argument("--times", help="comma-separated tau values (nearest frames)")
    s.add_argument("--nondimensional", action="store_true",
                   help="x/a, y/a and w/h also for a dimensioned case (default: m and mm)")
    w = sub.add_parser("sweep", help="quantity over the swept parameter of a study")
    w.add_argument("file")
    w.add_argument("--quantity", default="amplitude",
                   choices=["amplitude", "omega", "log_decrement"])
    b = sub.add_parser("boundary", help="critical lambda over Mach")
    b.add_argument("files", nargs="+")
    b.add_argument("--at", action="append", help="boundary file: NAME=VALUE fixes an axis")
    rl = sub.add_parser("rootlocus", help="V-g plot: growth and frequency of every branch over lambda")
    rl.add_argument("file")
    rl.add_argument("--at", action="append", help="NAME=VALUE: the point (nearest value)")
    fm = sub.add_parser("flutter-mode", help="modal amplitudes and |w|, phase of the flutter mode")
    fm.add_argument("file")
    fm.add_argument("--at", action="append", help="NAME=VALUE: the point (nearest value)")
    t = sub.add_parser("trajectory", help="deflection and lambda over M (thesis Fig. 5.18)")
    t.add_argument("file")
    t.add_argument("--critical", help="CSV mach, lambda_crit")
    t.add_argument("--point", type=int)
    mg = sub.add_parser("margin", help="flutter margin q_crit/q_flight along a trajectory")
    mg.add_argument("file", help="CSV or HDF5 file (.h5) of taifun-boundary --along-trajectory")
    mg.add_argument("--factor", type=float, default=1.5,
                    help="design factor on the dynamic pressure marked beside 1 (default 1.5)")
    mg.add_argument("--title")
    for p in (h, s, w, b, t, rl, fm, mg):
        p.add_argument("-o", "--output", help="PNG file (default: <subcommand>.png)")
    mp = sub.add_parser("map", help="regions of a taifun-map file (motion per point)")
    mp.add_argument("file")
    mp.add_argument("--overlay", help="CSV curve x, y drawn over the map (e.g. taifun-boundary)")
    mp.add_argument("--overlay-label", help="legend entry of the overlay (default: its file name)")
    mp.add_argument("--secondary-x", help="SCALE:LABEL, a top axis showing x * SCALE")
    mp.add_argument("--secondary-y", help="SCALE:LABEL, a right axis showing y * SCALE")
    mp.add_argument("--title", help="title (default: the file and its number of points)")
    mp.add_argument("-o", "--output", help="PNG file (default: map.png)")
    a = ap.parse_args(argv[1:])
    if a.cmd == "map":
        return run_map(a)
    try:
        {"history": cmd_history, "surface": cmd_surface, "sweep": cmd_sweep,
         "boundary": cmd_boundary, "trajectory": cmd_trajectory,
         "rootlocus": cmd_rootlocus, "flutter-mode": cmd_flutter_mode,
         "margin": cmd_margin}[a.cmd](a)
    except PlotError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    except (OSError, KeyError, ValueError) as e:
        print(f"{PROG}: {a.cmd}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
