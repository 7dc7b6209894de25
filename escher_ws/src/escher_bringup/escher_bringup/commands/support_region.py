"""`escher support-region`: the static-equilibrium CoM region of a contact set (thesis 5.1, 5.5).

    escher support-region --contacts FILE.yaml [--friction inner|outer] [--json] [--plot out.png]
    escher support-region --table [--json] [--plot out.png]   # thesis Fig. 5.1 b-d and 5.14

The file format is in escher_core/support/spec.py. Exit status: 0 with a region (also an empty
one: an infeasible set says so and reports area 0), 2 for bad input (one line on stderr).
"""
from __future__ import annotations

import argparse
import os
import sys

from escher_bringup.commands import output

EXIT_BAD_INPUT = 2


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("support-region",
                       help="static-equilibrium CoM region of a multi-contact stance (thesis 5.1, 5.5)",
                       description="Compute the region where the CoM can be held statically by a set "
                                   "of contacts (exact to an area tolerance: iterative projection, one "
                                   "HiGHS LP per direction), or the thesis's cases with --table.")
    p.add_argument("--contacts", metavar="FILE.yaml",
                   help="contacts file: mass (kg) and contacts (name, position, rpy, half_extents, "
                        "mu, max_normal_force)")
    p.add_argument("--table", action="store_true",
                   help="the thesis's cases: Fig. 5.1 b, c, d and Fig. 5.14 at mu 0.2, 0.481, 0.5")
    p.add_argument("--friction", choices=("inner", "outer"), default=None,
                   help="friction pyramid: inner (default, the controller's, inscribed in the cone) "
                        "or outer (|f_x|, |f_y| <= mu f_n); --table shows both")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="write a figure like thesis Fig. 5.1 / 5.14")
    p.set_defaults(func=run, _parser=p)


def _bad(args, msg: str) -> int:
    """One line on stderr (and, with --json, {"success": false, "error": msg} on stdout)."""
    print(f"escher support-region: error: {msg}", file=sys.stderr)
    output.json_error(args, msg)
    return EXIT_BAD_INPUT


def _check(args) -> str | None:
    if args.table == bool(args.contacts):
        return "give exactly one of --contacts FILE.yaml or --table"
    if args.table and args.friction:
        return "--table shows both friction pyramids; do not combine it with --friction"
    if args.plot:
        folder = os.path.dirname(os.path.abspath(args.plot))
        if not os.path.isdir(folder):
            return f"--plot: folder {folder} does not exist"
        if not args.plot.lower().endswith(".png"):
            return f"--plot: the figure is a PNG; give a file name ending in .png, got {args.plot}"
    return None


def run(args: argparse.Namespace) -> int:
    problem = _check(args)
    if problem:
        return _bad(args, problem)
    return _run_table(args) if args.table else _run_contacts(args)


def _run_contacts(args) -> int:
    from escher_core.support import support_region
    from escher_core.support.spec import ContactFileError, load_contacts
    try:
        mass, contacts = load_contacts(args.contacts)
    except ContactFileError as err:
        return _bad(args, str(err))
    pyramid = args.friction or "inner"
    region = support_region(contacts, mass, pyramid)
    out = region.summary()
    out.update(contacts=[c.name for c in contacts], mass_kg=mass)
    if args.plot:
        from escher_core.support.plot import plot_contacts
        out["plot_areas_m2"] = plot_contacts(contacts, mass, args.plot, pyramid)
        out["plot"] = args.plot
    if args.json:
        print(output.dumps(out))
        return 0
    if region.status == "ok":
        print(f"static CoM region of {len(contacts)} contacts ({pyramid} pyramid, {mass:g} kg): "
              f"area {region.area_m2:.5f} m^2 (exact within {100 * region.rel_tol:g} %: "
              f"<= {region.outer_area_m2:.5f} m^2), {len(region.vertices)} vertices, "
              f"{region.n_lp} LPs, {region.solve_time_ms:.2f} ms")
        for x, y in region.vertices:
            print(f"  {x:+.4f} {y:+.4f}")
    elif region.status == "infeasible":
        print(f"infeasible: area 0 m^2: {region.message}")
    else:
        print(f"unbounded: {region.message}")
    if region.message and region.status == "ok":
        print(f"note: {region.message}")
    if args.plot:
        print(f"plot: {args.plot}")
    return 0


def _fmt(v) -> str:
    if v is None:
        return "   n/a"
    return f"{0.0 if abs(v) < 0.05 else v:+6.1f}"     # no "-0.0" for a rounding residue


def _run_table(args) -> int:
    from escher_core.support.table import thesis_table
    table = thesis_table()
    if args.plot:
        _plot_table(args.plot)
        table["plot"] = args.plot
    if args.json:
        print(output.dumps(table))
        return 0
    print("Support-region growth (%), thesis Fig. 5.1 and 5.14: the thesis's figure, its own "
          "construction (eq. 5.8, 5.9) and the exact region (inner / outer pyramid)")
    print(f"{'case':<24s}{'comparison':<48s}{'thesis':>8s}{'method':>8s}{'inner':>8s}{'outer':>8s}")
    for r in table["rows"]:
        print(f"{r['case']:<24s}{r['comparison']:<48s}{_fmt(r['thesis_percent']):>8s}"
              f"{_fmt(r['thesis_method_percent']):>8s}{_fmt(r['exact_inner_percent']):>8s}"
              f"{_fmt(r['exact_outer_percent']):>8s}")
    print("\nareas (m^2, compared / reference): method, exact inner, exact outer")
    for r in table["rows"]:
        parts = [r["thesis_method_areas_m2"], r["exact_inner_areas_m2"], r["exact_outer_areas_m2"]]
        print(f"  {r['case']:<24s}" + "   ".join("n/a" if a is None else f"{a[0]:.4f} / {a[1]:.4f}"
                                                 for a in parts))
    print("\nnotes:")
    for r in table["rows"]:
        print(f"  {r['case']}: {r['note']}")
    print(f"\nassumptions (exact areas within {100 * table['area_rel_tol']:g} %):")
    for a in table["assumptions"]:
        print(f"  - {a}")
    if args.plot:
        print(f"\nplot: {args.plot}")
    return 0


def _plot_table(path: str) -> None:
    from escher_core.support.cases import escher_mass, feet_contacts, fig_5_14_contacts
    from escher_core.support.plot import plot_panels
    from escher_core.support.thesis import thesis_region
    m = escher_mass()
    panels = [{"contacts": fig_5_14_contacts(mu), "title": title,
               "thesis": thesis_region(feet_contacts(), fig_5_14_contacts(mu)[-1], m)}
              for mu, title in ((1.0, "Fig. 5.1 pose, hand mu 1 (the thesis: infinity), 150 N"),
                                (0.2, "Fig. 5.14 a: hand mu 0.2, 150 N"),
                                (0.5, "Fig. 5.14 b: hand mu 0.5, 150 N"))]
    plot_panels(panels, m, path)
