#!/usr/bin/python3
"""The figures and the page of `aerofit report` (docs/report.md).

Run by the aerofit program (app/report_command.cpp), not by hand:

    aerofit_report.py --kind fit|replay --run-dir RUN_DIR --out STAGING [--curves CURVES.json]

It reads the run's output files (fit_summary.json, residuals.csv, the per-shot
trajectory and stations files; for a replay replay_residuals.csv and its
trajectory files), draws the figures with matplotlib (Agg) into STAGING/report/
and writes STAGING/report.html, whose figures it names as report/NAME.png. The
program then moves both into RUN_DIR. CURVES.json holds the fitted coefficient
curves and their derivatives with respect to each term, evaluated by the program
from fitted.aero.yaml.

Errors: bad input is one line "aerofit: error: FILE[:LINE]: message" on stderr and
exit status 2; a missing matplotlib is such a line and exit status 1.
"""

import argparse
import csv
import datetime
import html
import json
import math
import os
import sys

CHANNELS = ["x_m", "y_m", "z_m", "phi_deg", "theta_deg", "psi_deg"]
RESIDUAL_COLUMNS = ["shot", "station", "line", "t_s", "channel", "measured", "simulated",
                    "residual", "sigma", "normalized_residual"]
TRAJECTORY_COLUMNS = ["x_m", "alpha_deg", "beta_deg", "alpha_t_deg"]
STATIONS_COLUMNS = ["station", "measured_x_m", "simulated_x_m", "measured_alpha_deg",
                    "measured_beta_deg", "measured_alpha_t_deg", "phi_measured"]
# Correlations above this in magnitude are named under the heat map.
HIGH_CORRELATION = 0.9
# Replays have no summary: stations beyond this many sigmas are listed as outliers
# (the default of a fit, settings.outlier_threshold_sigma).
REPLAY_OUTLIER_SIGMA = 5.0
ARGUMENT_LABELS = {"alpha": "alpha (deg)", "beta": "beta (deg)", "alpha_t": "alpha_T (deg)",
                   "mach": "Mach", "none": "alpha_T (deg)"}
DYNAMIC = {"C_lp": "p l/(kV)", "C_m_q_plus_alpha_dot": "(q + alpha_dot) l/(2kV)",
           "C_n_r_minus_beta_dot": "(r - beta_dot) l/(2kV)", "C_mq": "q l/(kV)",
           "C_nr": "r l/(kV)"}
DPI = 100


class BadInput(Exception):
    """One line: FILE[:LINE]: message."""


def bad(path, message, line=None):
    raise BadInput(f"{path}:{line}: {message}" if line else f"{path}: {message}")


# ---------------------------------------------------------------------------
# Reading the run's files.

def need_file(path, hint):
    if not os.path.isfile(path):
        bad(path, f"no such file ({hint})")


def number(path, line, column, text, optional=False):
    if text == "" and optional:
        return math.nan
    try:
        v = float(text)
    except ValueError:
        bad(path, f"{column}: not a number: {text!r}", line)
    if not math.isfinite(v):
        bad(path, f"{column}: not a finite number: {text!r}", line)
    return v


def read_csv(path, columns, hint):
    """Rows as (line, dict), every column of `columns` required."""
    need_file(path, hint)
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        bad(path, "empty file", 1)
    header = rows[0]
    for c in columns:
        if c not in header:
            bad(path, f"no column {c} (expected the header {','.join(columns)}, ...)", 1)
    out = []
    for i, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            bad(path, f"expected {len(header)} cells, got {len(row)}", i)
        out.append((i, dict(zip(header, row))))
    if not out:
        bad(path, "no data rows", 1)
    return out


def read_residuals(path, hint):
    """{shot: {channel: [(station, t, residual, sigma, normalized)]}} in file order."""
    shots = {}
    for line, r in read_csv(path, RESIDUAL_COLUMNS, hint):
        ch = r["channel"]
        if ch not in CHANNELS:
            bad(path, f"channel: unknown channel {ch!r} (one of {', '.join(CHANNELS)})", line)
        try:
            station = int(r["station"])
        except ValueError:
            bad(path, f"station: not a station number: {r['station']!r}", line)
        res = number(path, line, "residual", r["residual"], optional=True)
        sig = number(path, line, "sigma", r["sigma"], optional=True)
        z = number(path, line, "normalized_residual", r["normalized_residual"], optional=True)
        t = number(path, line, "t_s", r["t_s"])
        per_shot = shots.setdefault(r["shot"], {c: [] for c in CHANNELS})
        if math.isfinite(res):
            if not (sig > 0):
                bad(path, "sigma: a measured value needs a positive sigma", line)
            per_shot[ch].append((station, t, res, sig, z))
    return shots


def read_columns(path, columns, hint):
    """{column: list of floats (NaN for empty cells)}."""
    rows = read_csv(path, columns, hint)
    return {c: [number(path, line, c, r[c], optional=True) for line, r in rows] for c in columns}


def read_json(path, hint):
    need_file(path, hint)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        bad(path, f"not valid JSON: {e.msg}", e.lineno)
    except UnicodeDecodeError as e:
        bad(path, f"not UTF-8 text: {e}")


def field(obj, path, key, kind=None, where=""):
    name = f"{where}{key}"
    if not isinstance(obj, dict) or key not in obj:
        bad(path, f"{name}: missing (not a fit_summary.json of aerofit fit?)")
    v = obj[key]
    if kind is not None and not isinstance(v, kind):
        bad(path, f"{name}: expected {kind.__name__ if isinstance(kind, type) else 'a number'}")
    return v


def num_or_none(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def read_summary(path):
    s = read_json(path, "aerofit fit writes it")
    if not isinstance(s, dict) or s.get("format") != "aerofit-fit-summary":
        bad(path, "format: expected aerofit-fit-summary (the fit_summary.json of aerofit fit)")
    for key in ("case", "converged", "parameters", "correlation", "shots", "statistics",
                "solver", "outliers", "reference", "settings", "undetermined"):
        field(s, path, key)
    params = field(s, path, "parameters", list)
    for i, p in enumerate(params):
        for key in ("name", "coefficient", "term", "initial", "value", "sigma", "determined"):
            field(p, path, key, where=f"parameters[{i}].")
    corr = field(s, path, "correlation", dict)
    names = field(corr, path, "names", list, "correlation.")
    matrix = field(corr, path, "matrix", list, "correlation.")
    if len(matrix) not in (0, len(names)) or any(
            not isinstance(row, list) or len(row) != len(names) for row in matrix):
        bad(path, f"correlation.matrix: expected {len(names)} rows of {len(names)} numbers")
    for i, sh in enumerate(field(s, path, "shots", list)):
        field(sh, path, "id", str, f"shots[{i}].")
    return s


# ---------------------------------------------------------------------------
# Figures.

def save(fig, out_dir, name):
    fig.savefig(os.path.join(out_dir, "report", name), dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    return "report/" + name


def channel_scale(ch):
    """Residuals are plotted in mm and deg."""
    return (1000.0, ch[0] + " residual (mm)") if ch.endswith("_m") else (
        1.0, ch.split("_")[0] + " residual (deg)")


def residual_figure(shot, channels, threshold, out_dir, what):
    # A fixed layout: constrained_layout would double the time to save (one figure per
    # shot makes this the report's largest cost).
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    fig.subplots_adjust(left=0.07, right=0.985, bottom=0.065, top=0.91, hspace=0.28,
                        wspace=0.2)
    legend = {}
    for k, ch in enumerate(CHANNELS):
        ax = axes[k % 3][k // 3]
        scale, label = channel_scale(ch)
        rows = sorted(channels[ch])
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_ylabel(label)
        if not rows:
            ax.text(0.5, 0.5, "not measured", transform=ax.transAxes, ha="center", va="center",
                    color="0.4")
            continue
        st = np.array([r[0] for r in rows], dtype=float)
        res = np.array([r[2] for r in rows]) * scale
        sig = np.array([r[3] for r in rows]) * scale
        z = np.array([r[4] for r in rows])
        ax.fill_between(st, -sig, sig, color="tab:blue", alpha=0.18, lw=0, label="±1 sigma")
        ax.plot(st, 3 * sig, ":", color="tab:blue", lw=0.8, label="±3 sigma")
        ax.plot(st, -3 * sig, ":", color="tab:blue", lw=0.8)
        ax.plot(st, res, "o", ms=2.6, color="black", label="residual")
        out = np.abs(z) > threshold
        if out.any():
            ax.plot(st[out], res[out], "o", ms=7, mfc="none", mec="red", mew=1.4,
                    label=f"outlier (> {threshold:g} sigma)")
        rms = math.sqrt(float(np.mean(res ** 2)))
        ax.set_title(f"{ch}: RMS {rms:.3g} {'mm' if scale != 1 else 'deg'}, {len(rows)} values",
                     fontsize=9)
        for h, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, h)
    if legend:  # beside the title, clear of the data
        fig.legend(list(legend.values()), list(legend), loc="upper right", ncol=4, fontsize=8,
                   frameon=False, bbox_to_anchor=(0.99, 0.995))
    for ax in axes[2]:
        ax.set_xlabel("station")
    fig.suptitle(f"{shot}: residuals (measured - {what}) per channel", x=0.07, y=0.985,
                 ha="left")
    return fig


def pitch_yaw_figure(shots, motion_label):
    n = len(shots)
    ncols = min(3, n)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.3 * ncols, 4.2 * nrows), squeeze=False,
                             constrained_layout=True)
    xs = [x for _, traj, _ in shots for x in traj["x_m"]]
    norm = plt.Normalize(min(xs), max(xs))
    lc = None
    for k, (shot, traj, st) in enumerate(shots):
        ax = axes[k // ncols][k % ncols]
        ax.axhline(0.0, color="0.75", lw=0.7)
        ax.axvline(0.0, color="0.75", lw=0.7)
        # The motion coloured by distance, so that its start and end can be told apart.
        pts = np.column_stack([traj["beta_deg"], traj["alpha_deg"]])
        lc = LineCollection(np.stack([pts[:-1], pts[1:]], axis=1), cmap="viridis", norm=norm,
                            lw=0.8, label=motion_label)
        lc.set_array(np.asarray(traj["x_m"][:-1]))
        ax.add_collection(lc)
        ax.plot(st["measured_beta_deg"], st["measured_alpha_deg"], "o", ms=3, mfc="none",
                mec="black", mew=0.8, label="data (measured attitude)")
        ax.plot(traj["beta_deg"][:1], traj["alpha_deg"][:1], "s", color="tab:green", ms=6,
                label="first station")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("beta (deg)")
        ax.set_ylabel("alpha (deg)")
        ax.set_title(shot)
        if k == 0:
            ax.legend(fontsize=7, loc="best")
    for k in range(n, nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)
    fig.colorbar(lc, ax=axes, shrink=0.7, label="X_P, distance down-range (m)")
    fig.suptitle("Pitch-yaw: alpha against beta")
    return fig


def alpha_t_figure(shots, motion_label):
    n = len(shots)
    fig, axes = plt.subplots(n, 1, figsize=(10, 1.9 * n + 1.0), sharex=True, squeeze=False,
                             constrained_layout=True)
    for k, (shot, traj, st) in enumerate(shots):
        ax = axes[k][0]
        x = [m if math.isfinite(m) else s for m, s in zip(st["measured_x_m"], st["simulated_x_m"])]
        ax.plot(traj["x_m"], traj["alpha_t_deg"], "-", color="tab:blue", lw=0.9,
                label=motion_label)
        ax.plot(x, st["measured_alpha_t_deg"], "o", ms=2.6, mfc="none", mec="black", mew=0.7,
                label="data (measured attitude)")
        ax.set_ylabel(f"{shot}\nalpha_T (deg)")
        ax.set_ylim(bottom=0)
        if k == 0:
            ax.legend(fontsize=7, loc="upper right")
    axes[-1][0].set_xlabel("X_P, distance down-range (m)")
    fig.suptitle("Total angle of attack against distance")
    return fig


def curve_band(curve, params, corr_index, corr):
    """The 1-sigma of the curve from the covariance of its free terms, or None."""
    basis = np.array(curve["basis"], dtype=float)
    sig = [p["sigma"] for p in params]
    if any(num_or_none(s) is None for s in sig) or any(p["name"] not in corr_index for p in params):
        return None
    idx = [corr_index[p["name"]] for p in params]
    cov = np.array([[sig[a] * sig[b] * (corr[idx[a]][idx[b]] if a != b else 1.0)
                     for b in range(len(params))] for a in range(len(params))], dtype=float)
    if not np.all(np.isfinite(cov)):
        return None
    g = np.array([basis[int(p["term"])] for p in params])  # terms x points
    var = np.einsum("ip,ij,jp->p", g, cov, g)
    return np.sqrt(np.maximum(var, 0.0))


def curve_figure(curve, params, corr_index, corr):
    """The curve with its band (top) and the band's half-width, its 1-sigma (bottom)."""
    x = np.array(curve["x"], dtype=float)
    v = np.array(curve["value"], dtype=float)
    basis = np.array(curve["basis"], dtype=float)
    band = curve_band(curve, params, corr_index, corr)
    start = v.copy()
    for p in params:
        iv, fv = num_or_none(p["initial"]), num_or_none(p["value"])
        if iv is not None and fv is not None:
            start += (iv - fv) * basis[int(p["term"])]
    fig, (ax, axs) = plt.subplots(2, 1, figsize=(6.4, 5.6), sharex=True, constrained_layout=True,
                                  gridspec_kw={"height_ratios": [3, 1.2]})
    lo, hi = curve["data_range"]
    inside = np.flatnonzero((x >= lo) & (x <= hi))
    first, last = (inside[0], inside[-1]) if inside.size else (0, len(x) - 1)
    # The extrapolated pieces, each including the point where the data range ends.
    pieces = [sl for sl in (slice(0, first + 1), slice(last, len(x))) if sl.stop - sl.start > 1]
    mid = slice(first, last + 1)
    for k, sl in enumerate(pieces):
        for a in (ax, axs):
            a.axvspan(x[sl][0], x[sl][-1], facecolor="0.93", edgecolor="0.7", hatch="//", lw=0,
                      label="extrapolated (no data)" if k == 0 and a is ax else None)
        if band is not None:
            ax.fill_between(x[sl], (v - band)[sl], (v + band)[sl], color="tab:blue", alpha=0.12,
                            lw=0)
            axs.plot(x[sl], band[sl], "--", color="tab:blue", lw=1.2)
        ax.plot(x[sl], v[sl], "--", color="tab:blue", lw=1.2)
    if band is not None:
        ax.fill_between(x[mid], (v - band)[mid], (v + band)[mid], color="tab:blue", alpha=0.3,
                        lw=0, label="±1 sigma")
        axs.plot(x[mid], band[mid], "-", color="tab:blue", lw=1.6)
        axs.set_ylim(bottom=0)
    else:
        axs.text(0.5, 0.5, "no band: a term is undetermined or the covariance was not computed",
                 transform=axs.transAxes, ha="center", va="center", fontsize=8, color="0.3")
    ax.plot(x[mid], v[mid], "-", color="tab:blue", lw=1.8, label="fitted")
    ax.plot(x, start, ":", color="0.35", lw=1.0, label="start of the fit")
    for n in curve.get("nodes", []):
        if x[0] <= n <= x[-1]:
            for a in (ax, axs):
                a.axvline(n, color="tab:orange", lw=0.6, alpha=0.6)
    arg = curve["argument"]
    form = curve["form"]
    axs.set_xlabel(ARGUMENT_LABELS.get(arg, arg) +
                   (" (a constant: drawn over the data's alpha_T)" if form == "constant" else ""))
    ax.set_ylabel(curve["key"])
    axs.set_ylabel("1-sigma")
    terms = ", ".join(str(p["term"]) for p in params)
    what = ("constant" if form == "constant" else f"{form} in {arg}" +
            (f" at Mach {curve['at_mach']:.3g}" if form == "table_mach" else ""))
    ax.set_title(f"{curve['key']}: {what}, free terms [{terms}]", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    for a in (ax, axs):
        a.grid(True, color="0.9")
    return fig


def correlation_figure(names, corr):
    n = len(names)
    size = max(4.5, 0.62 * n + 2.5)
    fig, ax = plt.subplots(figsize=(size + 1.0, size), constrained_layout=True)
    m = np.array([[c if c is not None else np.nan for c in row] for row in corr], dtype=float)
    im = ax.imshow(np.ma.masked_invalid(m), cmap="RdBu_r", vmin=-1, vmax=1)
    ax.set_xticks(range(n))
    ax.set_yticks(range(n))
    ax.set_xticklabels(names, rotation=60, ha="right", fontsize=8)
    ax.set_yticklabels(names, fontsize=8)
    if n <= 16:
        for i in range(n):
            for j in range(n):
                if math.isfinite(m[i, j]):
                    ax.text(j, i, f"{m[i, j]:.2f}", ha="center", va="center", fontsize=7,
                            color="white" if abs(m[i, j]) > 0.6 else "black")
    fig.colorbar(im, ax=ax, shrink=0.8, label="correlation r")
    ax.set_title("Correlation of the fitted aero terms")
    return fig


# ---------------------------------------------------------------------------
# The page.

CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1150px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; }
th { background: #f2f2f2; } td.num { text-align: right; font-family: monospace; }
figure { margin: 0.8em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; } .note { color: #8a4b00; }
.grid { display: flex; flex-wrap: wrap; gap: 0 1em; } .grid figure { flex: 0 1 540px; }
"""


# Marks, once the page has loaded, every figure the browser decoded
# (data-rendered="yes") and the page itself (data-loaded), for the headless test.
LOAD_CHECK = """<script>
window.addEventListener("load", function () {
  for (const img of document.images)
    img.dataset.rendered = img.complete && img.naturalWidth > 0 ? "yes" : "no";
  document.body.dataset.loaded = "yes";
});
</script>"""


def esc(x):
    return html.escape(str(x), quote=True)


def fmt(v, digits=6):
    v = num_or_none(v)
    return "—" if v is None else f"{v:.{digits}g}"


def data_value(v):
    """The exact number for data-value: repr of the double (shortest round trip)."""
    v = num_or_none(v)
    return "null" if v is None else repr(v)


def num_cell(field_name, v, digits=6):
    return (f'<td class="num" data-field="{esc(field_name)}" data-value="{esc(data_value(v))}">'
            f"{esc(fmt(v, digits))}</td>")


def figure_html(src, caption, key):
    return (f'<figure data-figure="{esc(key)}"><img src="{esc(src)}" alt="{esc(caption)}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def unit_of(p):
    """The unit of a parameter: per rad^k of its angle (and per rad of the rate)."""
    form, arg, k = p.get("form"), p.get("argument"), int(p["term"])
    power = k if form == "polynomial" else 0
    if p["coefficient"] in DYNAMIC:
        power += 1
    if form == "polynomial" and arg == "mach":
        return f"1/Mach^{k}" if k else "1"
    return {0: "1", 1: "1/rad"}.get(power, f"1/rad^{power}")


def page(title, body):
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{esc(title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
            f"<h1>{esc(title)}</h1>\n" + "\n".join(body) + "\n" + LOAD_CHECK +
            f"\n<footer><p class=\"note\">Written by aerofit report at {now} from the run's "
            "output files (docs/report.md).</p></footer>\n</body>\n</html>\n")


def shot_table(rows):
    """rows: (shot, stations_used, {channel: rms or None}) in m and deg."""
    h = ["<table id=\"shot-table\"><tr><th>shot</th><th>stations</th>"]
    h += [f"<th>RMS {esc(c)}</th>" for c in CHANNELS] + ["</tr>"]
    for shot, used, rms in rows:
        h.append(f'<tr data-shot="{esc(shot)}"><td>{esc(shot)}</td><td class="num">{used}</td>')
        h += [num_cell(f"rms.{c}", rms.get(c), 4) for c in CHANNELS]
        h.append("</tr>")
    return "".join(h) + "</table>"


def outlier_table(outliers, threshold):
    if not outliers:
        return f"<p id=\"outliers-none\">No station beyond {threshold:g} sigma.</p>"
    h = ["<table id=\"outlier-table\"><tr><th>shot</th><th>station</th><th>line</th>"
         "<th>channel</th><th>residual / sigma</th></tr>"]
    for o in outliers:
        h.append(f"<tr><td>{esc(o['shot'])}</td><td class=\"num\">{esc(o['station'])}</td>"
                 f"<td class=\"num\">{esc(o.get('line', ''))}</td><td>{esc(o['channel'])}</td>"
                 + num_cell("normalized_residual", o.get("normalized_residual"), 4) + "</tr>")
    return "".join(h) + "</table>"


def trajectories(run_dir, prefix, shot_ids, hint):
    out = []
    for shot in shot_ids:
        traj = read_columns(os.path.join(run_dir, f"{prefix}_trajectory_{shot}.csv"),
                            TRAJECTORY_COLUMNS, hint)
        st = read_columns(os.path.join(run_dir, f"{prefix}_stations_{shot}.csv"),
                          STATIONS_COLUMNS, hint)
        out.append((shot, traj, st))
    return out


def motion_section(shots, out_dir, motion_label, body):
    body.append("<h2 id=\"motion\">Angular motion</h2>")
    body.append("<p>The data's alpha and beta are those of the measured attitude (T_BP of the "
                f"measured psi, theta, phi, eq 23) against the velocity of the {motion_label} "
                "at each station; where phi is not measured the simulated phi stands in.</p>")
    body.append(figure_html(save(pitch_yaw_figure(shots, motion_label), out_dir, "pitch_yaw.png"),
                            "alpha against beta per shot: data and " + motion_label, "pitch_yaw"))
    body.append(figure_html(save(alpha_t_figure(shots, motion_label), out_dir, "alpha_t.png"),
                            "alpha_T against distance per shot", "alpha_t"))


def residual_section(residuals, shot_ids, threshold, out_dir, what, body):
    body.append("<h2 id=\"residuals\">Residuals</h2>")
    body.append(f"<p>Measured minus {esc(what)} at every station, with the 1-sigma band of "
                "the measurement (shaded) and 3 sigma (dotted); positions in mm.</p>")
    for shot in shot_ids:
        fig = residual_figure(shot, residuals[shot], threshold, out_dir, what)
        body.append(figure_html(save(fig, out_dir, f"residuals_{shot}.png"),
                                f"{shot}: residuals per channel against station",
                                f"residuals_{shot}"))


def fit_report(args, curves_path):
    run = args.run_dir
    summary_path = os.path.join(run, "fit_summary.json")
    s = read_summary(summary_path)
    residuals = read_residuals(os.path.join(run, "residuals.csv"),
                               "aerofit fit writes it beside fit_summary.json")
    shot_ids = [sh["id"] for sh in s["shots"]]
    for shot in shot_ids:
        if shot not in residuals:
            bad(os.path.join(run, "residuals.csv"), f"no rows of shot {shot} of {summary_path}")
    converged = bool(s["converged"])
    threshold = num_or_none(s["settings"].get("outlier_threshold_sigma")) or 5.0
    shots = None
    curves = None
    if converged:
        hint = "aerofit fit writes it when the fit converges; rerun the fit with this aerofit"
        shots = trajectories(run, "fit", shot_ids, hint)
        if curves_path is None:
            need_file(os.path.join(run, "fitted.aero.yaml"), "aerofit fit writes it when the "
                      "fit converges")
        curves = read_json(curves_path, "made by aerofit report")

    params = s["parameters"]
    names = s["correlation"]["names"]
    corr = s["correlation"]["matrix"]
    corr_index = {n: i for i, n in enumerate(names)}
    ref = s["reference"]
    st = s["statistics"]
    solver = s["solver"]
    body = []
    facts = [("case", s.get("case")), ("description", s.get("description")),
             ("case file", s.get("case_file")), ("fitted", s.get("time_utc")),
             ("starting database", s.get("starting_database")),
             ("converged", "yes" if converged else "NO"),
             ("termination", solver.get("termination")),
             ("iterations", solver.get("iterations")),
             ("chi-square", fmt(st.get("chi_square"))), ("dof", st.get("dof")),
             ("reduced chi-square", fmt(st.get("reduced_chi_square"), 5)),
             ("measurements", st.get("measurements")),
             ("loss", (s.get("loss") or {}).get("type")),
             ("sigmas", "scaled by sqrt(reduced chi-square) = " +
              fmt(s.get("sigma_scale_factor"), 5)
              if s.get("sigmas_scaled_by_reduced_chi_square") else "as stated (not scaled)")]
    body.append("<table id=\"fit-facts\">" + "".join(
        f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in facts) + "</table>")
    if not converged:
        body.append("<p class=\"note\">The fit did not converge: there is no fitted database and "
                    "no fitted motion, so the report shows the residuals of its last iterate "
                    "only.</p>")

    # Parameters and reference.
    body.append("<h2 id=\"parameters\">Fitted aero parameters</h2>")
    h = ["<table id=\"parameter-table\"><tr><th>parameter</th><th>value</th><th>1-sigma</th>"
         "<th>sigma / |value|</th><th>unit</th><th>start</th><th>argument</th><th>form</th></tr>"]
    for p in params:
        val, sig = num_or_none(p["value"]), num_or_none(p["sigma"])
        rel = "—" if val in (None, 0.0) or sig is None else f"{100 * sig / abs(val):.3g} %"
        h.append(f'<tr data-param="{esc(p["name"])}"><td>{esc(p["name"])}</td>'
                 + num_cell("value", p["value"], 8)
                 + (num_cell("sigma", sig, 3) if p["determined"] and sig is not None else
                    '<td class="num note" data-field="sigma" data-value="null">undetermined</td>')
                 + f"<td>{esc(rel)}</td><td>{esc(unit_of(p))}</td>"
                 + num_cell("initial", p["initial"], 6)
                 + f"<td>{esc(p.get('argument', '?'))}</td><td>{esc(p.get('form', '?'))}</td></tr>")
    h.append("</table>")
    body.append("".join(h))
    if s["undetermined"]:
        body.append("<p class=\"note\">Undetermined (the data cannot see them): "
                    + esc(", ".join(s["undetermined"])) + "</p>")
    cm = ref.get("centre_of_mass_m") or {}
    rate = ref.get("rate_nondim")
    k = "2" if rate == "D/2V" else "1"
    rows = [("length_m", "reference length D (m)", ref.get("length_m")),
            ("area_m2", "reference area S (m^2)", ref.get("area_m2")),
            ("roll_length_m", "roll length (m)", ref.get("roll_length_m")),
            ("pitch_length_m", "pitch length (m)", ref.get("pitch_length_m")),
            ("yaw_length_m", "yaw length (m)", ref.get("yaw_length_m")),
            ("centre_of_mass_m.xi_m", "centre of mass xi (m)", cm.get("xi_m")),
            ("centre_of_mass_m.eta_m", "centre of mass eta (m)", cm.get("eta_m")),
            ("centre_of_mass_m.zeta_m", "centre of mass zeta (m)", cm.get("zeta_m"))]
    h = ["<table id=\"reference-table\"><tr><th>reference</th><th>value</th></tr>"]
    for key, label, v in rows:
        h.append(f'<tr><th>{esc(label)}</th>{num_cell("reference." + key, v, 8)}</tr>')
    h.append(f'<tr><th>rate non-dimensionalisation</th><td data-field="reference.rate_nondim" '
             f'data-value="{esc(rate)}">{esc(rate)}: rates as p l/({k}V)</td></tr>')
    h.append(f'<tr><th>static model</th><td data-field="reference.static_model">'
             f'{esc(ref.get("static_model"))}</td></tr>')
    h.append(f'<tr><th>yaw tied to pitch</th><td>{esc(s.get("tie_yaw_to_pitch"))}</td></tr>')
    h.append("</table>")
    body.append("".join(h))
    body.append("<p>Units: polynomial coefficients are per rad^k of their argument; the dynamic "
                f"coefficients are also per rad of their non-dimensional rate (p l/({k}V), with l "
                "the length of the moment's axis).</p>")

    # Coefficient curves.
    if curves is not None:
        body.append("<h2 id=\"coefficients\">Fitted coefficient curves</h2>")
        body.append("<p>Each curve with its free terms fitted and its 1-sigma band "
                    "(sqrt(g<sup>T</sup> C g), g the curve's derivative with respect to its free "
                    "terms, C their covariance), drawn solid over the range of its argument that "
                    "the fitted motion covers and dashed over the hatched extrapolation beyond "
                    "it; dotted: the curve the fit started from.</p>")
        by_key = {c.get("key"): c for c in curves.get("curves", [])}
        done, grid = [], []
        for p in params:
            key = p["coefficient"]
            if key in done:
                continue
            done.append(key)
            c = by_key.get(key)
            if c is None or c.get("data_range") is None:
                body.append(f"<p class=\"note\">{esc(key)}: no curve to draw.</p>")
                continue
            mine = [q for q in params if q["coefficient"] == key]
            fig = curve_figure(c, mine, corr_index, corr)
            grid.append(figure_html(save(fig, args.out, f"curve_{key}.png"),
                                    f"{key} against {ARGUMENT_LABELS.get(c['argument'])}",
                                    f"curve_{key}"))
        body.append("<div class=\"grid\">" + "".join(grid) + "</div>")

    # Correlation.
    body.append("<h2 id=\"correlation\">Correlation</h2>")
    if names and corr:
        body.append(figure_html(save(correlation_figure(names, corr), args.out,
                                     "correlation.png"),
                                "correlation matrix of the fitted aero terms", "correlation"))
        pairs = [(names[i], names[j], corr[i][j]) for i in range(len(names))
                 for j in range(i + 1, len(names))
                 if num_or_none(corr[i][j]) is not None and abs(corr[i][j]) > HIGH_CORRELATION]
        if pairs:
            body.append(f"<p>Highly correlated pairs (|r| &gt; {HIGH_CORRELATION:g}):</p>"
                        "<ul id=\"high-correlations\">" + "".join(
                            f"<li>{esc(a)} and {esc(b)}: r = {r:.4f}</li>" for a, b, r in pairs)
                        + "</ul>")
        else:
            body.append(f"<p id=\"high-correlations\">No pair with |r| &gt; "
                        f"{HIGH_CORRELATION:g}.</p>")
    else:
        body.append("<p>No free aero terms (or no covariance): nothing to correlate.</p>")

    if shots is not None:
        motion_section(shots, args.out, "fitted motion", body)

    body.append("<h2 id=\"shots\">Shots</h2>")
    rows = []
    for sh in s["shots"]:
        rms = {c: num_or_none(((sh.get("residuals") or {}).get(c) or {}).get("rms"))
               for c in CHANNELS}
        rows.append((sh["id"], sh.get("stations_used", ""), rms))
    body.append(shot_table(rows))
    body.append(f"<h2 id=\"outliers\">Outlier stations (|residual| &gt; {threshold:g} sigma)</h2>")
    body.append(outlier_table(s["outliers"], threshold))
    residual_section(residuals, shot_ids, threshold, args.out, "fitted", body)
    return page(f"aerofit fit report: {s['case']}", body)


def replay_report(args):
    run = args.run_dir
    res_path = os.path.join(run, "replay_residuals.csv")
    residuals = read_residuals(res_path, "aerofit replay writes it")
    shot_ids = list(residuals)
    hint = "aerofit replay writes it; rerun the replay with this aerofit"
    shots = trajectories(run, "replay", shot_ids, hint)
    body = []
    chi2, count, outliers, rows = 0.0, 0, [], []
    for shot in shot_ids:
        rms = {}
        stations = set()
        for c in CHANNELS:
            vals = residuals[shot][c]
            for station, _, r, sig, z in vals:
                chi2 += z * z
                count += 1
                stations.add(station)
                if abs(z) > REPLAY_OUTLIER_SIGMA:
                    outliers.append({"shot": shot, "station": station, "channel": c,
                                     "normalized_residual": z})
            rms[c] = math.sqrt(sum(v[2] ** 2 for v in vals) / len(vals)) if vals else None
        rows.append((shot, len(stations), rms))
    body.append("<table id=\"replay-facts\">" + "".join(
        f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in [
            ("run folder", os.path.abspath(run)), ("shots", len(shot_ids)),
            ("measured values", count), ("chi-square", fmt(chi2))]) + "</table>")
    motion_section(shots, args.out, "replayed motion", body)
    body.append("<h2 id=\"shots\">Shots</h2>")
    body.append(shot_table(rows))
    body.append(f"<h2 id=\"outliers\">Stations beyond {REPLAY_OUTLIER_SIGMA:g} sigma</h2>")
    body.append(outlier_table(outliers, REPLAY_OUTLIER_SIGMA))
    residual_section(residuals, shot_ids, REPLAY_OUTLIER_SIGMA, args.out, "replayed", body)
    return page(f"aerofit replay report: {os.path.basename(os.path.abspath(run))}", body)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kind", choices=["fit", "replay"], required=True)
    ap.add_argument("--run-dir", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--curves")
    args = ap.parse_args()
    os.makedirs(os.path.join(args.out, "report"), exist_ok=True)
    try:
        text = fit_report(args, args.curves) if args.kind == "fit" else replay_report(args)
    except BadInput as e:
        print(f"aerofit: error: {e}", file=sys.stderr)
        return 2
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        # A file that passed the checks above but holds something else than aerofit
        # writes (a hand edit): bad input all the same.
        name = "fit_summary.json" if args.kind == "fit" else "replay_residuals.csv"
        print(f"aerofit: error: {os.path.join(args.run_dir, name)}: not as aerofit {args.kind} "
              f"writes it ({type(e).__name__}: {e})", file=sys.stderr)
        return 2
    tmp = os.path.join(args.out, "report.html.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, os.path.join(args.out, "report.html"))
    return 0


try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.collections import LineCollection
except ImportError as e:
    print(f"aerofit: error: {sys.executable}: {e}: aerofit report draws its figures with "
          "Debian's python3-matplotlib (apt-get install python3-matplotlib; .ci/install-deps)",
          file=sys.stderr)
    sys.exit(1)

if __name__ == "__main__":
    sys.exit(main())
