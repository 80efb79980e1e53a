"""The report of `aerofit reconstruct` (docs/report.md): the run, the reconstructed
trajectory (altitude, Mach, dynamic pressure, alpha_T against time with their
1-sigma and the data that measure them), the sensor biases and density scale, the
aero parameters and their Mach tables with 1-sigma bands, the residuals per
channel.

It reads reconstruct_summary.json, residuals.csv, trajectory_FLIGHT.csv of every
flight and, when the reconstruction converged, the curves the program evaluated
from reconstructed.aero.yaml (CURVES.json).
"""

import math
import os

from report_common import (bad, esc, field, figure_html, fmt, need_file, np, num_cell,
                           num_or_none, page, plt, read_csv, read_json, reference_table, save)
from report_curves import correlation_section, curve_grid, node_status, unit_of
from report_flight import (DEG_PER_RAD, FLIGHT_CHANNELS, channel_unit, flight_residual_figure,
                           read_flight_residuals)

SUMMARY = "reconstruct_summary.json"
WHAT = "a reconstruct_summary.json of aerofit reconstruct"
TRAJECTORY_COLUMNS = ["t_s", "h_m", "h_sigma_m", "speed_m_s", "speed_sigma_m_s", "mach",
                      "mach_sigma", "q_inf_pa", "alpha_t_deg", "alpha_t_sigma_deg"]
STATUS_TEXT = {"data": "determined by the data", "held": "held by the regularisation",
               "undetermined": "undetermined"}


def read_summary(path):
    s = read_json(path, "aerofit reconstruct writes it")
    if not isinstance(s, dict) or s.get("format") != "aerofit-reconstruct-summary":
        bad(path, "format: expected aerofit-reconstruct-summary (the reconstruct_summary.json "
                  "of aerofit reconstruct)")
    for key in ("case", "converged", "parameters", "correlation", "flights", "statistics",
                "solver", "reference", "settings", "undetermined", "held_by_regularisation"):
        field(s, path, key, what=WHAT)
    for i, p in enumerate(field(s, path, "parameters", list, what=WHAT)):
        for key in ("name", "initial", "value", "sigma", "determined"):
            field(p, path, key, where=f"parameters[{i}].", what=WHAT)
        # Runs before the summary named them: the coefficient and term from the name.
        if "coefficient" not in p or "term" not in p:
            name = p["name"]
            if "[" not in name or not name.endswith("]"):
                bad(path, f"parameters[{i}].name: expected KEY[term], got {name!r}")
            p["coefficient"], term = name[:-1].split("[", 1)
            p["term"] = int(term)
    for i, f in enumerate(field(s, path, "flights", list, what=WHAT)):
        field(f, path, "id", str, f"flights[{i}].", what=WHAT)
    return s


def read_trajectory(path):
    rows = read_csv(path, TRAJECTORY_COLUMNS, "aerofit reconstruct writes it for every flight")
    columns = TRAJECTORY_COLUMNS + (["q_inf_sigma_pa"] if "q_inf_sigma_pa" in rows[0][1] else [])
    out = {}
    for c in columns:
        vals = []
        for line, r in rows:
            text = r[c]
            try:
                vals.append(float(text) if text != "" else math.nan)
            except ValueError:
                bad(path, f"{c}: not a number: {text!r}", line)
        out[c] = np.array(vals)
    return out


# ---------------------------------------------------------------------------
# The data that measure the trajectory's quantities.

def measured_quantities(channels, traj):
    """{quantity: (t, value, sigma or None, label)} of what the flight's data measure:
    altitude from position fixes (-Z_P) and altimeter, Mach and dynamic pressure from
    the airspeed (with the reconstruction's speed of sound and density), alpha_T from
    alpha and beta measured together (cos alpha_T = cos alpha cos beta, eqs 66-68)."""
    out = {}
    if "z_m" in channels or "h_m" in channels:
        parts = []
        if "z_m" in channels:
            s = channels["z_m"]
            parts.append((s.t, -s.measured, s.sigma, "position fix (-Z_P)"))
        if "h_m" in channels:
            s = channels["h_m"]
            parts.append((s.t, s.measured, s.sigma, "altimeter"))
        out["h"] = parts
    t_traj = traj["t_s"]
    if "airspeed_m_s" in channels:
        s = channels["airspeed_m_s"]
        v = np.interp(s.t, t_traj, traj["speed_m_s"])
        a = v / np.interp(s.t, t_traj, traj["mach"])
        q = np.interp(s.t, t_traj, traj["q_inf_pa"]) * (s.measured / v) ** 2
        out["mach"] = [(s.t, s.measured / a, s.sigma / a, "airspeed / a(h)")]
        out["q"] = [(s.t, q, 2 * q * s.sigma / s.measured, "rho(h) airspeed^2 / 2")]
    if "alpha_rad" in channels and "beta_rad" in channels:
        a, b = channels["alpha_rad"], channels["beta_rad"]
        beta_at = dict(zip(b.line.tolist(), b.measured.tolist()))
        pick = [k for k, ln in enumerate(a.line.tolist()) if ln in beta_at]
        if pick:
            al = a.measured[pick]
            be = np.array([beta_at[a.line[k]] for k in pick])
            at = np.degrees(np.arccos(np.clip(np.cos(al) * np.cos(be), -1.0, 1.0)))
            out["alpha_t"] = [(a.t[pick], at, None, "from alpha and beta")]
    return out


def trajectory_figure(flight, traj, measured, segment_starts):
    """Altitude, Mach, dynamic pressure and alpha_T against time (left: the
    reconstruction with its 1-sigma band and the data; right: the 1-sigma alone)."""
    # (key, label, value shown, its 1-sigma in SI, SI per unit shown, SI unit)
    rows = [("h", "altitude h (km)", traj["h_m"], traj["h_sigma_m"], 1000.0, "m"),
            ("mach", "Mach", traj["mach"], traj["mach_sigma"], 1.0, ""),
            ("q", "dynamic pressure (kPa)", traj["q_inf_pa"], traj.get("q_inf_sigma_pa"), 1000.0,
             "Pa"),
            ("alpha_t", "alpha_T (deg)", traj["alpha_t_deg"], traj["alpha_t_sigma_deg"], 1.0,
             "deg")]
    t = traj["t_s"]
    fig, axes = plt.subplots(4, 2, figsize=(11, 10), sharex=True,
                             gridspec_kw={"width_ratios": [2.2, 1]})
    fig.subplots_adjust(left=0.08, right=0.985, bottom=0.06, top=0.93, hspace=0.3, wspace=0.25)
    for k, (key, label, v_si, sig_si, scale, si_unit) in enumerate(rows):
        ax, axs = axes[k]
        v = v_si / scale
        have_sigma = sig_si is not None and np.isfinite(sig_si).any()
        if have_sigma:
            sig = sig_si / scale
            ax.fill_between(t, v - sig, v + sig, color="tab:blue", alpha=0.3, lw=0,
                            label="±1 sigma")
        ax.plot(t, v, "-", color="tab:blue", lw=1.0, label="reconstructed")
        for tm, vm, sm, what in measured.get(key, []):
            ax.errorbar(tm, vm / scale, yerr=None if sm is None else sm / scale, fmt="o", ms=2.5,
                        mfc="none", mec="black", ecolor="0.55", elinewidth=0.6, mew=0.7,
                        label=f"data: {what}")
        ax.set_ylabel(label)
        if key == "alpha_t":
            ax.set_ylim(bottom=0)
        if have_sigma:
            axs.plot(t, sig_si, "-", color="tab:blue", lw=1.0)
            axs.set_ylim(bottom=0)
        else:
            axs.text(0.5, 0.5, "no 1-sigma (covariance not computed)", transform=axs.transAxes,
                     ha="center", va="center", fontsize=8, color="0.3")
        axs.set_ylabel(f"1-sigma ({si_unit})" if si_unit else "1-sigma")
        for a in (ax, axs):
            for ts in segment_starts[1:]:
                a.axvline(ts, color="0.85", lw=0.6, zorder=0)
            a.grid(True, color="0.93")
        ax.legend(fontsize=7, loc="best")
    for a in axes[-1]:
        a.set_xlabel("t (s)")
    fig.suptitle(f"{flight}: reconstructed trajectory (grey lines: segment starts)", x=0.08,
                 y=0.985, ha="left")
    return fig


# ---------------------------------------------------------------------------
# Tables.

def run_table(s):
    st, solver, settings = s["statistics"], s["solver"], s["settings"]
    scaled = s.get("sigmas_scaled_by_reduced_chi_square")
    chi2_red = num_or_none(st.get("reduced_chi_square"))
    rows = [("case", esc(s.get("case")), None), ("description", esc(s.get("description")), None),
            ("case file", esc(s.get("case_file")), None),
            ("reconstructed", esc(s.get("time_utc")), None),
            ("starting database", esc(s.get("starting_database")), None),
            ("converged", "yes" if s["converged"] else "NO", "converged"),
            ("verdict", esc(s.get("verdict") or ("converged" if s["converged"] else
                                                 "not converged")), "verdict"),
            ("covariance computed", "yes" if s.get("covariance_computed") else
             "no" + (f": {esc(s['covariance_not_computed'])}"
                     if s.get("covariance_not_computed") else ""), None),
            ("termination", esc(solver.get("termination")), None),
            ("second start (suspect first result)", restart_text(s.get("restart")), None),
            ("iterations", None, ("solver.iterations", solver.get("iterations"), 6)),
            ("chi-square", None, ("statistics.chi_square", st.get("chi_square"), 8)),
            ("measured values", None, ("statistics.measurements", st.get("measurements"), 8)),
            ("parameters (single-shooting equivalent)", None,
             ("statistics.parameters", st.get("parameters"), 6)),
            ("dof", None, ("statistics.dof", st.get("dof"), 8)),
            ("reduced chi-square", None, ("statistics.reduced_chi_square", chi2_red, 6)),
            ("sigmas", "scaled by sqrt(reduced chi-square) = " +
             fmt(math.sqrt(chi2_red) if scaled and chi2_red else None, 5) if scaled
             else "as stated (not scaled)", None),
            ("segments per flight", esc(settings.get("segments")), None),
            ("regularisation weight", esc(fmt(settings.get("regularisation_weight"))), None),
            ("wall time (s)", esc(fmt(solver.get("wall_time_s"), 4)), None)]
    h = ['<table id="run-facts">']
    for label, text, cell in rows:
        if isinstance(cell, tuple):
            h.append(f"<tr><th>{esc(label)}</th>{num_cell(cell[0], cell[1], cell[2])}</tr>")
        elif cell == "converged":
            ok = bool(s["converged"])
            h.append(f'<tr><th>{esc(label)}</th><td class="{"pass" if ok else "fail"}" '
                     f'data-field="converged" data-value="{"true" if ok else "false"}">{text}'
                     "</td></tr>")
        elif cell == "verdict":
            # "converged" only without a warning (docs/reconstruct.md, "Verdict per
            # channel"): a suspect result is not shown as a clean success.
            v = s.get("verdict") or ("converged" if s["converged"] else "not converged")
            h.append(f'<tr><th>{esc(label)}</th><td class="{"pass" if v == "converged" else "fail"}" '
                     f'data-field="verdict" data-value="{esc(v)}">{text}</td></tr>')
        else:
            h.append(f"<tr><th>{esc(label)}</th><td>{text}</td></tr>")
    return "".join(h) + "</table>"


def restart_text(r):
    """Both costs of the second start from a perturbed point, or why there was none."""
    if not r:
        return "not tried"
    def one(which):
        text = fmt(r.get(f"{which}_chi_square"), 8)
        if not r.get(f"{which}_converged"):
            text += " (not converged)"
        return text
    return esc(f"chi-square {one('first')} first, {one('second')} second; kept the "
               f"{r.get('kept')}")


def warning_list(s):
    """The summary's warnings (a misfit or coloured channel, a corrected 1-sigma far
    beyond the white-noise one, a wind profile too coarse), one item each."""
    warnings = s.get("warnings") or []
    if not warnings:
        return '<p id="warnings">No warning: every fitted channel\'s residuals look like white ' \
               "noise of their sigma.</p>"
    return ('<ul id="warnings">' + "".join(f'<li class="fail">{esc(w)}</li>' for w in warnings)
            + "</ul>")


def bias_table(flights, settings):
    """Per flight: gyro and accelerometer biases and the density scale with 1-sigma.
    Rows carry data-param="FLIGHT.KEY[i]" and the exact SI numbers of the summary."""
    axes = ["x", "y", "z"]
    h = ['<table id="bias-table"><tr><th>flight</th><th>estimate</th><th>value</th>'
         "<th>1-sigma</th><th>unit</th><th>1-sigma, coloured residuals</th></tr>"]
    for f in flights:
        fid = f["id"]
        groups = [("gyro_bias_rad_s", "gyro_bias_sigma_rad_s", "gyro bias", ["p", "q", "r"],
                   DEG_PER_RAD, "deg/s", "gyro_bias_sigma_coloured_rad_s"),
                  ("accelerometer_bias_m_s2", "accelerometer_bias_sigma_m_s2",
                   "accelerometer bias", ["ax", "ay", "az"], 1.0, "m/s^2",
                   "accelerometer_bias_sigma_coloured_m_s2")]
        for key, sigma_key, label, names, factor, unit, coloured_key in groups:
            if key not in f:
                h.append(f"<tr><td>{esc(fid)}</td><td>{esc(label)}</td>"
                         '<td colspan="4" class="na">not estimated</td></tr>')
                continue
            for i, name in enumerate(names):
                v = f[key][i]
                sg = (f.get(sigma_key) or [None] * 3)[i]
                sc = (f.get(coloured_key) or [None] * 3)[i]
                h.append(f'<tr data-param="{esc(fid)}.{esc(key)}[{i}]"><td>{esc(fid)}</td>'
                         f"<td>{esc(label)} {esc(name)} ({axes[i]} body axis)</td>"
                         + shown_cell("value", v, factor, 6) + shown_cell("sigma", sg, factor, 3)
                         + f"<td>{esc(unit)}</td>"
                         + shown_cell("sigma_coloured", sc, factor, 3) + "</tr>")
        free = bool(settings.get("density_scale_free"))
        h.append(f'<tr data-param="{esc(fid)}.density_scale"><td>{esc(fid)}</td>'
                 f"<td>density scale k (rho = k rho_model){'' if free else ', held'}</td>"
                 + shown_cell("value", f.get("density_scale"), 1.0, 6)
                 + (shown_cell("sigma", f.get("density_scale_sigma"), 1.0, 3) if free else
                    '<td class="na" data-field="sigma" data-value="null">held</td>')
                 + "<td>1</td>"
                 + (shown_cell("sigma_coloured", f.get("density_scale_sigma_coloured"), 1.0, 3)
                    if free else "<td></td>") + "</tr>")
    return "".join(h) + "</table>"


def shown_cell(field_name, v, factor, digits):
    """A number cell shown in another unit (v * factor); data-value the exact SI
    number of the summary."""
    x = num_or_none(v)
    text = "—" if x is None else f"{x * factor:.{digits}g}"
    exact = "null" if x is None else repr(x)
    return (f'<td class="num" data-field="{esc(field_name)}" data-value="{esc(exact)}">'
            f"{esc(text)}</td>")


def parameter_table(params):
    h = ['<table id="parameter-table"><tr><th>parameter</th><th>value</th><th>1-sigma</th>'
         "<th>sigma / |value|</th><th>determined by</th><th>unit</th><th>start</th>"
         "<th>1-sigma, coloured residuals</th><th>flown range</th></tr>"]
    for p in params:
        val, sig = num_or_none(p["value"]), num_or_none(p["sigma"])
        status = node_status(p)
        rel = "—" if val in (None, 0.0) or sig is None else f"{100 * sig / abs(val):.3g} %"
        sigma_cell = (num_cell("sigma", sig, 3) if status != "undetermined" else
                      '<td class="num note" data-field="sigma" data-value="null">undetermined'
                      "</td>")
        h.append(f'<tr data-param="{esc(p["name"])}"><td>{esc(p["name"])}</td>'
                 + num_cell("value", p["value"], 8) + sigma_cell + f"<td>{esc(rel)}</td>"
                 + f'<td class="status-{status}" data-field="status" data-value="{status}">'
                 f"{esc(STATUS_TEXT[status])}</td><td>{esc(unit_of(p))}</td>"
                 + num_cell("initial", p["initial"], 6)
                 + num_cell("sigma_coloured", p.get("sigma_coloured"), 3)
                 + (f'<td class="note" data-field="outside_flown_range" data-value="true">'
                    f'{esc(p.get("outside_flown_range_reason") or "outside")}</td>'
                    if p.get("outside_flown_range") else
                    '<td data-field="outside_flown_range" data-value="false">inside</td>')
                 + "</tr>")
    return "".join(h) + "</table>"


def channel_table(flights):
    """Per flight and channel: count, RMS (shown unit), RMS / sigma, max |residual|,
    the time and data line of the worst sample."""
    h = ['<table id="channel-table"><tr><th>flight</th><th>channel</th><th>values</th>'
         "<th>RMS</th><th>RMS / sigma</th><th>max |residual|</th><th>unit</th>"
         "<th>worst at t (s)</th><th>line</th><th>lag-1 autocorrelation</th>"
         "<th>colour: 1-sigma ratio of the mean</th><th>verdict</th></tr>"]
    for f in flights:
        chans = f.get("channels") or {}
        for ch in [c for c in FLIGHT_CHANNELS if c in chans]:
            c = chans[ch]
            factor, unit, short = channel_unit(ch)
            h.append(f'<tr data-param="{esc(f["id"])}.{esc(ch)}"><td>{esc(f["id"])}</td>'
                     f"<td>{esc(short)}</td>" + num_cell("count", c.get("count"), 8)
                     + shown_cell("rms", c.get("rms"), factor, 4)
                     + num_cell("rms_normalised", c.get("rms_normalised"), 4)
                     + shown_cell("max_abs", c.get("max_abs"), factor, 4)
                     + f"<td>{esc(unit)}</td>" + num_cell("worst_t_s", c.get("worst_t_s"), 6)
                     + num_cell("worst_line", c.get("worst_line"), 8)
                     + num_cell("lag1_autocorrelation", c.get("lag1_autocorrelation"), 3)
                     + num_cell("colour_sigma_ratio", c.get("colour_sigma_ratio"), 3)
                     + verdict_cell(c.get("verdict")) + "</tr>")
    return "".join(h) + "</table>"


def verdict_cell(v):
    """A channel's verdict: ok (pass), misfit or coloured (fail), or none."""
    if not v:
        return '<td class="na" data-field="verdict" data-value="null">—</td>'
    return (f'<td class="{"pass" if v == "ok" else "fail"}" data-field="verdict" '
            f'data-value="{esc(v)}">{esc(v)}</td>')


# ---------------------------------------------------------------------------

def reconstruct_report(args, curves_path):
    run = args.run_dir
    summary_path = os.path.join(run, SUMMARY)
    s = read_summary(summary_path)
    res_path = os.path.join(run, "residuals.csv")
    residuals = read_flight_residuals(res_path, "aerofit reconstruct writes it beside "
                                                "reconstruct_summary.json")
    flights = s["flights"]
    trajectories = {}
    for f in flights:
        fid = f["id"]
        if fid not in residuals:
            bad(res_path, f"no rows of flight {fid} of {summary_path}")
        name = f.get("trajectory") or f"trajectory_{fid}.csv"
        trajectories[fid] = read_trajectory(os.path.join(run, os.path.basename(name)))
    converged = bool(s["converged"])
    curves = None
    if converged:
        if curves_path is None:
            need_file(os.path.join(run, "reconstructed.aero.yaml"),
                      "aerofit reconstruct writes it when the reconstruction converges")
        curves = read_json(curves_path, "made by aerofit report")

    params = s["parameters"]
    names = s["correlation"].get("names") or []
    corr = s["correlation"].get("matrix") or []
    corr_index = {n: i for i, n in enumerate(names)}
    body = [run_table(s), warning_list(s)]
    if not converged:
        body.append('<p class="note">The reconstruction did not converge: there is no '
                    "reconstructed database, and the trajectory and residuals are those of its "
                    "last iterate.</p>")
    table, k = reference_table(s["reference"])
    body.append("<h2 id=\"reference\">Vehicle reference</h2>")
    body.append(table)

    body.append("<h2 id=\"trajectory\">Reconstructed trajectory</h2>")
    body.append("<p>Altitude, Mach, dynamic pressure and alpha_T of the reconstruction against "
                "time, with their 1-sigma from the covariance of the segment states, the aero "
                "terms and the density scale (shaded on the left, alone on the right: it is "
                "often too narrow to see beside the value), and the data where the data measure "
                "the quantity. The dynamic pressure's 1-sigma combines those of the speed, the "
                "altitude and the density scale as if independent.</p>")
    for f in flights:
        fid = f["id"]
        traj = trajectories[fid]
        fig = trajectory_figure(fid, traj, measured_quantities(residuals[fid], traj),
                                f.get("segment_start_s") or [])
        body.append(figure_html(save(fig, args.out, f"trajectory_{fid}.png"),
                                f"{fid}: altitude, Mach, dynamic pressure, alpha_T against "
                                "time with 1-sigma", f"trajectory_{fid}"))

    body.append("<h2 id=\"biases\">Sensor biases and density scale</h2>")
    body.append(bias_table(flights, s["settings"]))

    body.append("<h2 id=\"parameters\">Aero parameters</h2>")
    body.append(parameter_table(params))
    held, undetermined = s["held_by_regularisation"], s["undetermined"]
    body.append('<p id="held">' + ("Held by the regularisation (the data alone cannot determine "
                                   "them; the smoothing gives their value and sigma): "
                                   + esc(", ".join(held)) if held else
                                   "No term is held by the regularisation alone.") + "</p>")
    body.append('<p id="undetermined">' + ("Undetermined (no sigma): " + esc(", ".join(
        undetermined)) if undetermined else "No term is undetermined.") + "</p>")
    body.append(f"<p>Units: table values are the coefficient itself; the dynamic coefficients "
                f"are per rad of their non-dimensional rate (q l/({k}V)).</p>")

    if curves is not None:
        body.append("<h2 id=\"coefficients\">Reconstructed coefficient tables</h2>")
        body.append("<p>Each coefficient against Mach (a (Mach, angle) table at the angle "
                    "node of its free terms) with its 1-sigma band (sqrt(g<sup>T</sup> C g)), "
                    "solid over the Mach range of the flight and dashed over the hatched "
                    "extrapolation beyond it; dotted: the starting table. The free nodes are "
                    "drawn at their value with 1-sigma: black where the data determine them, "
                    "orange where the regularisation holds them, red where nothing does (left "
                    "out of the band).</p>")
        body.append(curve_grid(curves, params, corr_index, corr, args.out, lambda c: "Mach",
                               nodes=True))
    correlation_section(names, corr, args.out, body, "reconstructed")

    body.append("<h2 id=\"residuals\">Residuals</h2>")
    body.append(channel_table(flights))
    body.append("<p>Measured minus reconstructed (with the estimated biases) at every sample, "
                "with the 1-sigma band of the measurement (shaded) and 3 sigma (dotted).</p>")
    for f in flights:
        fid = f["id"]
        fig = flight_residual_figure(fid, residuals[fid], "reconstructed")
        body.append(figure_html(save(fig, args.out, f"residuals_{fid}.png"),
                                f"{fid}: residuals per channel against time", f"residuals_{fid}"))
    return page(f"aerofit reconstruct report: {s['case']}", body)
