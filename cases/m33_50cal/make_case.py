#!/usr/bin/env python3
"""Writes the .50 calibre Ball M33 range case (cases/m33_50cal/README.md): the rounds
of McCoy's Table 2 (BRL-MR-3810) as range shots, one truth database per round at the
table's coefficients, one truth shot file per round, the fit case (each round its own
group, as the source reduces each round on its own; ordered by Mach) and
make_data.sh, which makes the range data with `aerofit simulate`.

Source of every number: McCoy, R. L., "The Aerodynamic Characteristics of .50 Ball,
M33, API, M8, and APIT, M20 Ammunition", BRL-MR-3810, January 1990, Table 2, Fig. 4
and Table 1 (DTIC ADA219106, approved for public release), transcribed in
mccoy_table2.csv beside this script. Stated here, not in the table:
  - the spin: from the .50 M2 barrel's twist, one turn in 15 in = 29.4 calibres;
  - C_lp = -0.025 per p d/V (a .50 ball round's roll damping; the data carry no
    roll, so the fit never sees it: it only sets the spin's slow decay);
  - the Magnus force C_Y_p_alpha = 0; sea-level air (1.225 kg/m^3, 340.29 m/s).
Rule for empty cells: a round without CLA (18899, 18909, 18911) is left out: its
normal force, and with it the swerve and the yaw-drag conversion, are not given.
McCoy's CD is the drag at the round's yaw: the zero-yaw axial force simulated is
C_A = CD - (C_N_alpha - C_A/2) delta^2 (first order, delta = AT, C_A/2 ~ CD/2),
C_N_alpha = CLA + CD. Rates: McCoy's CMQ and CMPA are per q d/V and p d/V, the
database's rate_nondim D/V, so they are copied as printed.
    python3 cases/m33_50cal/make_case.py
"""
import cmath
import csv
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
A_SOUND = 340.29
RHO = 1.225
D = 0.01295
MASS = 0.04202
IX = 7.85e-7   # 7.85 g cm^2
IY = 7.45e-6   # 74.5 g cm^2
CG_FROM_NOSE_CAL = 2.68
TWIST_CAL = 29.4
C_LP = -0.025
ARC_M = 200.0
STATION_STEP_M = 1.25   # 161 stations: the fast arm (~1.5 rad/m) well under Nyquist
SIGMA_POS_M = 0.0005    # a spark range's position and angle noise
SIGMA_ANGLE_DEG = 0.1


def rounds():
    with open(os.path.join(HERE, "mccoy_table2.csv")) as f:
        rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
    head, body = rows[0], rows[1:]
    out = []
    for r in body:
        row = dict(zip(head, r))
        if any(row[k] == "" for k in ("MACH", "AT", "CD", "CMA", "CLA", "CMPA", "CMQ")):
            continue  # the stated rule: a round with an empty cell is left out
        out.append({k: (row[k] if k == "RD" else float(row[k])) for k in head if row[k] != ""})
    return sorted(out, key=lambda r: r["MACH"])


def arms(r):
    """The body-axis exponents (1/m) of linear theory for round r at its twist's spin
    (docs/linear-theory.md, "The linear system"; estimation/linear/epicyclic.cpp), and the
    arms' amplitudes for a launch at unit yaw with no transverse rate."""
    c_a, c_n_alpha = truth_coefficients(r)
    rs = RHO * math.pi * D * D / 4.0
    nu = 2.0 * math.pi / (TWIST_CAL * D)
    k_a = rs * c_a / (2 * MASS)
    k_n = rs * (c_n_alpha - c_a) / (2 * MASS)
    k_m = rs * D / (2 * IY) * r["CMA"]
    k_q = rs * D * D / (4 * IY) * r["CMQ"]
    k_p = rs * D * D / (2 * IY) * r["CMPA"]
    a11 = -1j * nu - k_n
    b1 = -1j * k_m + k_q * nu + k_p * nu
    b2 = k_q - 1j * (1 - IX / IY) * nu + k_a
    b3 = -1j * k_q
    a = [[a11, 1j], [b1 + b3 * a11, b2 + 1j * b3]]
    tr, det = a[0][0] + a[1][1], a[0][0] * a[1][1] - a[0][1] * a[1][0]
    root = cmath.sqrt(tr * tr / 4 - det)
    l1, l2 = tr / 2 + root, tr / 2 - root
    # [1, 0] = K1 [1, (l1 - a11)/i] + K2 [1, (l2 - a11)/i]
    y1, y2 = (l1 - a11) / 1j, (l2 - a11) / 1j
    k1 = -y2 / (y1 - y2)
    return (l1, k1), (l2, 1 - k1)


def arc_and_start_yaw(r):
    """The stated arc: 200 m, or where a growing arm (McCoy's CMQ > 0 or CMPA < 0
    subsonic) has grown e^1.5 if sooner; and the starting yaw that makes the arc's
    root-mean-square yaw McCoy's AT (his yaw level), by linear theory."""
    (l1, k1), (l2, k2) = arms(r)
    growth = max(l1.real, l2.real)
    arc = ARC_M if growth * ARC_M <= 1.5 else STATION_STEP_M * math.floor(1.5 / growth / STATION_STEP_M)
    n = 400
    ms = sum(abs(k1 * cmath.exp(l1 * arc * i / n) + k2 * cmath.exp(l2 * arc * i / n)) ** 2
             for i in range(n + 1)) / (n + 1)
    return arc, r["AT"] / math.sqrt(ms), growth


def truth_coefficients(r):
    delta = math.radians(r["AT"])
    c_n_alpha = r["CLA"] + r["CD"]
    c_a = r["CD"] - (c_n_alpha - r["CD"] / 2.0) * delta * delta
    return c_a, c_n_alpha


REFERENCE = f"""reference:
  length_m: {D}                   # d
  area_m2: {math.pi * D * D / 4.0!r}   # pi d^2 / 4
  rate_nondim: D/V                # McCoy's CMQ and CMPA as printed
  damping_rates: aeroballistic   # McCoy's complex-yaw rates (docs/model.md, "The non-rolling frame")
  centre_of_mass_m: {{xi_m: 0, eta_m: 0, zeta_m: 0}}
"""

VEHICLE = f"""vehicle:
  mass_kg: {MASS}
  ixx_kg_m2: {IX}
  iyy_kg_m2: {IY}
  izz_kg_m2: {IY}
  ixy_kg_m2: 0
  ixz_kg_m2: 0
  iyz_kg_m2: 0
  centre_of_mass_m: {{xi_m: 0, eta_m: 0, zeta_m: 0}}   # moments about the CM, {CG_FROM_NOSE_CAL} calibres from the nose
"""

ENVIRONMENT = f"""environment:
  gravity: {{preset: earth}}
  atmosphere: {{model: constant, rho_kg_m3: {RHO}, speed_of_sound_m_s: {A_SOUND}}}
"""


def database(name, description, c_a, c_n_alpha, c_m_alpha, cmq, cnpa):
    return f"""# {description}
# Source: McCoy, BRL-MR-3810, Table 2 (see make_case.py).
format: aerofit-aero-database
version: 1
name: {name}
description: "{description}"
source: McCoy BRL-MR-3810 Table 2 (DTIC ADA219106)
{REFERENCE}static_model: axisymmetric
static:
  C_A_T: {{constant: {c_a:.6f}}}                                    # zero-yaw C_A
  C_N_T: {{argument: alpha_t, polynomial_rad: [0.0, {c_n_alpha:.4f}]}}   # C_N_alpha = CLA + CD
  C_m0_T: {{argument: alpha_t, polynomial_rad: [0.0, {c_m_alpha:.4f}]}}  # CMA (> 0: statically unstable)
dynamic:
  C_lp: {{constant: {C_LP}}}
  C_m_q_plus_alpha_dot: {{constant: {cmq}}}   # CMQ, per q d/V
  C_n_r_minus_beta_dot: {{constant: {cmq}}}
  C_n_p_alpha: {{constant: {cnpa}}}           # CMPA, per p d/V (McCoy's sign)
  C_Y_p_alpha: {{constant: 0.0}}
"""


def main():
    rs = rounds()
    sim_lines = []
    for n, r in enumerate(rs):
        rd = r["RD"]
        arc, start_yaw_deg, growth = arc_and_start_yaw(r)
        stations = [round(STATION_STEP_M * k, 6) for k in range(int(round(arc / STATION_STEP_M)) + 1)]
        c_a, c_n_alpha = truth_coefficients(r)
        with open(os.path.join(HERE, "truth", f"{rd}.aero.yaml"), "w") as f:
            f.write(database(f"m33-{rd}-truth", f".50 Ball M33, round {rd}, Mach {r['MACH']}: McCoy Table 2",
                             c_a, c_n_alpha, r["CMA"], r["CMQ"], r["CMPA"]))
        speed = r["MACH"] * A_SOUND
        p0 = 2.0 * math.pi * speed / (TWIST_CAL * D)
        with open(os.path.join(HERE, "truth", f"{rd}.yaml"), "w") as f:
            f.write(f"""# Truth of round {rd} of the .50 Ball M33 case (cases/m33_50cal/README.md):
# Mach {r['MACH']}, a {arc:g} m arc (its fastest arm's exponent {growth:.4g} 1/m), starting
# total yaw {start_yaw_deg:.4f} deg (the arc's rms yaw then McCoy's AT, {r['AT']} deg), zero transverse rates,
# spin from the twist (29.4 calibres a turn): p0 = 2 pi V0 / (29.4 d) = {p0:.1f} rad/s.
name: m33_{rd}
description: truth of M33 round {rd}

{VEHICLE}
{ENVIRONMENT}
aero: {rd}.aero.yaml

initial_state:
  t0_s: 0
  position_m: {{x_m: 0, y_m: 0, altitude_m: 50}}   # clear of the ground over the arc
  speed_m_s: {speed:.6f}
  alpha_t_deg: {start_yaw_deg:.6f}
  phi_alpha_t_deg: 30
  psi_deg: 0
  theta_deg: 0
  phi_deg: 0
  p_rad_s: {p0:.6f}
  q_deg_s: 0
  r_deg_s: 0

output:
  t_end_s: {3.0 * arc / speed:.4f}
  stations_x_m: [{", ".join(repr(s) for s in stations)}]
  stop_after_last_station: true
  stop_at_ground: true

settings:
  attitude: quaternion
  formulation: exact
  integrator: vern9
  relative_tolerance: 1.0e-11
  absolute_tolerance: 1.0e-13
""")
        sim_lines.append(
            f'"$AEROFIT" simulate truth/{rd}.yaml -o "$sim/{rd}" --range-data R{rd}.csv '
            f'--shot-id R{rd} --noise-seed {501 + n} --sigma-position-m {SIGMA_POS_M} '
            f'--sigma-angle-deg {SIGMA_ANGLE_DEG} --no-roll')
    # The S_g < 1 variant: round 18892 (Mach 2.65, S_g 1.8 at the M2's twist) from a
    # barrel of twice the twist length, half the spin: S_g 0.45. Gyroscopically
    # unstable, its yaw must diverge in `aerofit simulate` (m33_case_long_test).
    top = max(rs, key=lambda r: r["MACH"])
    with open(os.path.join(HERE, "truth", f"{top['RD']}.yaml")) as f:
        text = f.read()
    speed = top["MACH"] * A_SOUND
    p_slow = 2.0 * math.pi * speed / (2 * TWIST_CAL * D)
    text = text.replace(f"name: m33_{top['RD']}", f"name: m33_{top['RD']}_sg_below_1")
    text = text.replace(f"description: truth of M33 round {top['RD']}",
                        f"description: round {top['RD']} at half its spin, S_g about 0.45 below 1, its yaw diverges")
    import re
    text = re.sub(r"  p_rad_s: .*", f"  p_rad_s: {p_slow:.6f}   # a {2 * TWIST_CAL:g}-calibre twist: half the spin", text)
    with open(os.path.join(HERE, "truth", f"{top['RD']}_sg_below_1.yaml"), "w") as f:
        f.write("# The S_g < 1 variant (make_case.py): not range data, a check that the model diverges.\n" + text)
    with open(os.path.join(HERE, "make_data.sh"), "w") as f:
        f.write(f"""#!/bin/sh
# Regenerates the range data of the .50 Ball M33 case from truth/ (written by
# make_case.py): a station every {STATION_STEP_M} m over each round's arc (200 m, or
# shorter where an arm grows; README.md), noise {SIGMA_POS_M * 1000:g} mm and
# {SIGMA_ANGLE_DEG} deg, roll not measured.
#   sh cases/m33_50cal/make_data.sh [path/to/aerofit]
set -e
AEROFIT=$(realpath "${{1:-build/app/aerofit}}")
cd "$(dirname "$0")"
sim=$(mktemp -d)   # the trajectories, not kept
""" + "\n".join(sim_lines) + '\nrm -rf "$sim"\n')
    # A start database: the rounds' medians (every free term then starts from its
    # round's linear theory where 50 % off).
    mid = rs[len(rs) // 2]
    c_a, c_n_alpha = truth_coefficients(mid)
    with open(os.path.join(HERE, "start.aero.yaml"), "w") as f:
        f.write(database("m33-start", ".50 Ball M33: a start, round " + mid["RD"] + "'s values",
                         c_a, c_n_alpha, mid["CMA"], mid["CMQ"], mid["CMPA"]))
    shots = "\n".join(
        f"  - {{id: R{r['RD']}, data: R{r['RD']}.csv, group: R{r['RD']}}}   # M {r['MACH']}, AT {r['AT']} deg"
        for r in rs)
    with open(os.path.join(HERE, "m33_50cal.yaml"), "w") as f:
        f.write(f"""# .50 calibre Ball M33 (cases/m33_50cal/README.md): the {len(rs)} rounds of McCoy's
# BRL-MR-3810 Table 2 that have every cell, made with `aerofit simulate` at the
# table's coefficients (truth/), roll not measured: the spin comes from the
# barrel's twist. Each round is its own group, as the source reduces each on its
# own. Written by make_case.py.
name: m33_50cal
description: .50 Ball M33, {len(rs)} rounds of McCoy BRL-MR-3810 Table 2, spin from the twist

{VEHICLE}
{ENVIRONMENT}
aero: start.aero.yaml

spin:
  direction: right
  twist_calibres_per_turn: {TWIST_CAL}   # the M2 barrel: one turn in 15 in; held

free:
  - coefficient: C_A_T                  # zero-yaw C_A
    terms: [0]
  - coefficient: C_N_T                  # C_N_alpha
    terms: [1]
  - coefficient: C_m0_T                 # C_m_alpha (CMA)
    terms: [1]
  - coefficient: C_m_q_plus_alpha_dot   # CMQ, per q d/V
    terms: [0]
  - coefficient: C_n_p_alpha            # CMPA, per p d/V
    terms: [0]
tie_yaw_to_pitch: true

sigmas:
  position_m: {SIGMA_POS_M}
  theta_deg: {SIGMA_ANGLE_DEG}
  psi_deg: {SIGMA_ANGLE_DEG}
sigmas_nominal: true

settings:
  integrator: dop853
  relative_tolerance: 1.0e-9
  absolute_tolerance: 1.0e-12
  start_from_linear_theory: true

shots:
{shots}
""")


if __name__ == "__main__":
    main()
