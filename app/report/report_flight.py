"""Flight residuals for the reports of `aerofit reconstruct` and of `aerofit validate`
on a flight case (docs/report.md): reading residuals.csv / validate_residuals.csv,
the units channels are shown in, and the residual figure of a flight.

The files hold SI (x_m, p_rad_s, ax_m_s2, alpha_rad); the figures and tables show
angles in deg and rates in deg/s, with the unit in the label.
"""

import math

from report_common import bad, np, number, plt, read_csv

FLIGHT_RESIDUAL_COLUMNS = ["flight", "line", "t_s", "channel", "measured", "simulated",
                           "residual", "sigma", "normalized_residual"]
# The channels of aerofit/estimation/flight/flight_measurements.hpp, in their order.
FLIGHT_CHANNELS = ["x_m", "y_m", "z_m", "h_m", "vx_m_s", "vy_m_s", "vz_m_s", "phi_rad",
                   "theta_rad", "psi_rad", "p_rad_s", "q_rad_s", "r_rad_s", "ax_m_s2",
                   "ay_m_s2", "az_m_s2", "airspeed_m_s", "alpha_rad", "beta_rad", "p_pa",
                   "gnss_n_m", "gnss_e_m", "gnss_d_m"]
DEG_PER_RAD = 180.0 / math.pi


def channel_unit(ch):
    """(factor from SI, unit shown, name without the unit) of a flight channel."""
    for suffix, factor, unit in (("_rad_s", DEG_PER_RAD, "deg/s"), ("_rad", DEG_PER_RAD, "deg"),
                                 ("_m_s2", 1.0, "m/s^2"), ("_m_s", 1.0, "m/s"),
                                 ("_pa", 1.0, "Pa"), ("_m", 1.0, "m")):
        if ch.endswith(suffix):
            return factor, unit, ch[:-len(suffix)]
    return 1.0, "", ch


class ChannelSeries:
    """One flight's samples of one channel, as numpy arrays (SI)."""

    def __init__(self, rows):
        cols = list(zip(*rows)) if rows else [[]] * 7
        self.line = np.array(cols[0], dtype=int)
        self.t = np.array(cols[1], dtype=float)
        self.measured = np.array(cols[2], dtype=float)
        self.simulated = np.array(cols[3], dtype=float)
        self.residual = np.array(cols[4], dtype=float)
        self.sigma = np.array(cols[5], dtype=float)
        self.z = np.array(cols[6], dtype=float)

    def __len__(self):
        return len(self.t)


def read_flight_residuals(path, hint):
    """{flight: {channel: ChannelSeries}}, flights and channels in file order."""
    raw = {}
    for line, r in read_csv(path, FLIGHT_RESIDUAL_COLUMNS, hint):
        ch = r["channel"]
        if ch not in FLIGHT_CHANNELS:
            bad(path, f"channel: unknown channel {ch!r} (one of {', '.join(FLIGHT_CHANNELS)})",
                line)
        try:
            data_line = int(r["line"])
        except ValueError:
            bad(path, f"line: not a line number: {r['line']!r}", line)
        values = [number(path, line, c, r[c], optional=(c != "t_s"))
                  for c in ("t_s", "measured", "simulated", "residual", "sigma",
                            "normalized_residual")]
        if math.isfinite(values[3]) and not (values[4] > 0):
            bad(path, "sigma: a measured value needs a positive sigma", line)
        raw.setdefault(r["flight"], {}).setdefault(ch, []).append([data_line] + values)
    return {f: {ch: ChannelSeries(rows) for ch, rows in chans.items()}
            for f, chans in raw.items()}


def channel_grid(n, width=11.0, row_height=2.3):
    ncols = 3 if n > 4 else min(n, 2) or 1
    nrows = max(1, math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, row_height * nrows + 1.0),
                             sharex=True, squeeze=False)
    fig.subplots_adjust(left=0.08, right=0.985, bottom=0.08 if nrows > 2 else 0.14, top=0.86
                        if nrows < 3 else 0.9, hspace=0.45, wspace=0.3)
    flat = [axes[k // ncols][k % ncols] for k in range(nrows * ncols)]
    for ax in flat[n:]:
        ax.set_visible(False)
    for k in range(max(0, n - ncols), n):
        flat[k].set_xlabel("t (s)")
        flat[k].xaxis.set_tick_params(labelbottom=True)
    return fig, flat[:n]


def small_markers(n):
    return 1.2 if n > 1000 else 2.6


def flight_residual_figure(flight, channels, what):
    """Residual (measured - `what`) against time per channel, in the shown unit, with
    the 1-sigma band of the measurement shaded and 3 sigma dotted."""
    names = [c for c in FLIGHT_CHANNELS if c in channels and len(channels[c])]
    fig, axes = channel_grid(len(names))
    legend = {}
    for ax, ch in zip(axes, names):
        s = channels[ch]
        factor, unit, short = channel_unit(ch)
        order = np.argsort(s.t, kind="stable")
        t, res, sig = s.t[order], s.residual[order] * factor, s.sigma[order] * factor
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.fill_between(t, -sig, sig, color="tab:blue", alpha=0.18, lw=0, label="±1 sigma")
        ax.plot(t, 3 * sig, ":", color="tab:blue", lw=0.8, label="±3 sigma")
        ax.plot(t, -3 * sig, ":", color="tab:blue", lw=0.8)
        ax.plot(t, res, "o", ms=small_markers(len(t)), color="black", mew=0, label="residual")
        rms = math.sqrt(float(np.mean(res ** 2)))
        rms_z = math.sqrt(float(np.mean(s.z ** 2)))
        ax.set_title(f"{short}: RMS {rms:.3g} {unit} ({rms_z:.2f} sigma), {len(t)} values",
                     fontsize=8.5)
        ax.set_ylabel(f"{short} ({unit})")
        for h, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, h)
    if legend:
        fig.legend(list(legend.values()), list(legend), loc="upper right", ncol=3, fontsize=8,
                   frameon=False, bbox_to_anchor=(0.99, 0.995))
    fig.suptitle(f"{flight}: residuals (measured - {what}) per channel", x=0.08, y=0.985,
                 ha="left")
    return fig
