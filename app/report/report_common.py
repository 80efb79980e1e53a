"""What every report of `aerofit report` shares (docs/report.md): reading the run's
files with one-line errors (FILE[:LINE]: message), saving figures, and the page.

matplotlib is imported by aerofit_report.py first (a missing one is a clear error
there); this module and the report modules below it use it freely.
"""

import csv
import datetime
import html
import json
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402,F401  (the report modules take np from here)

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


def read_csv(path, columns, hint, allow_empty=False):
    """Rows as (line, dict), every column of `columns` required; no rows at all is
    bad input unless `allow_empty` (a run that evaluated nothing writes only the
    header)."""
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
    if not out and not allow_empty:
        bad(path, "no data rows", 1)
    return out


def read_columns(path, columns, hint):
    """{column: list of floats (NaN for empty cells)}."""
    rows = read_csv(path, columns, hint)
    return {c: [number(path, line, c, r[c], optional=True) for line, r in rows] for c in columns}


def _non_finite(obj, where=""):
    """The key path of the first number in `obj` that is not finite, or None."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return where or "(the top value)"
    items = obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, list) else ()
    for k, v in items:
        sub = f"{where}[{k}]" if isinstance(k, int) else (f"{where}.{k}" if where else k)
        found = _non_finite(v, sub)
        if found:
            return found
    return None


def _non_finite_line(text):
    """The line of the first number token that is not finite (1e999, NaN, Infinity)."""
    token = re.compile(r"-?(?:Infinity|NaN)|-?\d+(?:\.\d*)?(?:[eE][+-]?\d+)?")
    for n, line in enumerate(text.splitlines(), start=1):
        for m in token.finditer(re.sub(r'"(?:[^"\\]|\\.)*"', '""', line)):
            if not math.isfinite(float(m.group(0).replace("Infinity", "inf"))):
                return n
    return None


def read_json(path, hint):
    """The JSON file at `path`. aerofit writes a number that is not finite as null,
    so one that is (1e999 overflows to inf; NaN and Infinity are not JSON) is bad
    input, refused at its key rather than drawn as "inf"."""
    need_file(path, hint)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        value = json.loads(text)
    except json.JSONDecodeError as e:
        bad(path, f"not valid JSON: {e.msg}", e.lineno)
    except UnicodeDecodeError as e:
        bad(path, f"not UTF-8 text: {e}")
    key = _non_finite(value)
    if key:
        bad(path, f"{key}: not a finite number (aerofit writes a value it has not got as null)",
            _non_finite_line(text))
    return value


def field(obj, path, key, kind=None, where="", what="a fit_summary.json of aerofit fit"):
    name = f"{where}{key}"
    if not isinstance(obj, dict) or key not in obj:
        bad(path, f"{name}: missing (not {what}?)")
    v = obj[key]
    if kind is not None and not isinstance(v, kind):
        bad(path, f"{name}: expected {kind.__name__ if isinstance(kind, type) else 'a number'}")
    return v


def num_or_none(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def save(fig, out_dir, name):
    fig.savefig(os.path.join(out_dir, "report", name), dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    return "report/" + name


CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1150px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; }
th { background: #f2f2f2; } td.num { text-align: right; font-family: monospace; }
figure { margin: 0.8em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; } .note { color: #8a4b00; }
.grid { display: flex; flex-wrap: wrap; gap: 0 1em; } .grid figure { flex: 0 1 540px; }
td.pass { background: #d9f2d9; color: #14571a; } td.fail { background: #f8d3d0; color: #8b1a10;
  font-weight: bold; } td.na { color: #999; } .verdict-pass { color: #14571a; }
.verdict-fail { color: #8b1a10; }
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


def not_computed(v, why, digits=6):
    """A statistic, or "not computed: WHY" where it is null."""
    return fmt(v, digits) if num_or_none(v) is not None else "not computed" + (
        f": {why}" if why else "")


def fmt(v, digits=6):
    v = num_or_none(v)
    return "—" if v is None else f"{v:.{digits}g}"


def data_value(v):
    """The exact number for data-value: repr of the double (shortest round trip)."""
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    v = num_or_none(v)
    return "null" if v is None else repr(v)


def num_cell(field_name, v, digits=6):
    return (f'<td class="num" data-field="{esc(field_name)}" data-value="{esc(data_value(v))}">'
            f"{esc(fmt(v, digits))}</td>")


def figure_html(src, caption, key):
    return (f'<figure data-figure="{esc(key)}"><img src="{esc(src)}" alt="{esc(caption)}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def page(title, body):
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{esc(title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
            f"<h1>{esc(title)}</h1>\n" + "\n".join(body) + "\n" + LOAD_CHECK +
            f"\n<footer><p class=\"note\">Written by aerofit report at {now} from the run's "
            "output files (docs/report.md).</p></footer>\n</body>\n</html>\n")


def facts_table(table_id, facts):
    """A two-column table of (label, value) pairs."""
    return (f'<table id="{esc(table_id)}">' + "".join(
        f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in facts) + "</table>")


def reference_table(ref, tie_yaw_to_pitch=None):
    """The vehicle reference of a summary's `reference` block; cells carry
    data-field="reference.KEY" and the exact number."""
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
        if v is not None or not key.endswith(("roll_length_m", "pitch_length_m", "yaw_length_m")):
            h.append(f'<tr><th>{esc(label)}</th>{num_cell("reference." + key, v, 8)}</tr>')
    h.append(f'<tr><th>rate non-dimensionalisation</th><td data-field="reference.rate_nondim" '
             f'data-value="{esc(rate)}">{esc(rate)}: rates as p l/({k}V)</td></tr>')
    if ref.get("static_model") is not None:
        h.append(f'<tr><th>static model</th><td data-field="reference.static_model">'
                 f'{esc(ref.get("static_model"))}</td></tr>')
    if tie_yaw_to_pitch is not None:
        h.append(f'<tr><th>yaw tied to pitch</th><td>{esc(tie_yaw_to_pitch)}</td></tr>')
    h.append("</table>")
    return "".join(h), k


def verdict_cell(field_name, ok, text=None):
    """A pass (green) or FAIL (red) cell; data-value "true" or "false", "null" when
    not judged."""
    if ok is None:
        return f'<td class="na" data-field="{esc(field_name)}" data-value="null">—</td>'
    return (f'<td class="{"pass" if ok else "fail"}" data-field="{esc(field_name)}" '
            f'data-value="{"true" if ok else "false"}">{esc(text or ("pass" if ok else "FAIL"))}'
            "</td>")
