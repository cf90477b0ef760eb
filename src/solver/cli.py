"""Command line: `python -m solver jcurve --config case.yaml --out DIR` (or `solver jcurve`).

Options given on the command line as --set section.key=value override the YAML file.
Exit codes: 0 ok, 1 the solve failed (its status and rows are written), 2 invalid input.
"""

import argparse
import sys

import yaml

from .errors import InputError


def _parse_set(items):
    out = {}
    for item in items or []:
        if "=" not in item:
            raise InputError("--set", item, "expected section.key=value, e.g. material.nu=0.45")
        key, value = item.split("=", 1)
        node = out
        parts = key.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = yaml.safe_load(value)
    return out


def _deep_update(base, extra):
    for k, v in extra.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _deep_update(base[k], v)
        else:
            base[k] = v
    return base


def load_case(path, sets):
    case = {}
    if path:
        with open(path) as f:
            case = yaml.safe_load(f) or {}
        if not isinstance(case, dict):
            raise InputError("config", path, "the YAML file must hold a mapping")
    return _deep_update(case, _parse_set(sets))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="solver", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    for name, helptext in (("jcurve", "G^H(λ), G^V(λ) and force of one layer case"),
                           ("phasefield", "phase-field fracture of one layer case"),
                           ("mesh", "only mesh the case's geometry (.msh)")):
        p = sub.add_parser(name, help=helptext)
        p.add_argument("--config", help="YAML case file")
        p.add_argument("--set", action="append", metavar="KEY=VALUE",
                       help="override, e.g. --set material.nu=0.45 (repeatable)")
        p.add_argument("--out", required=True, help="output directory (jcurve) or .msh file (mesh)")
        if name in ("jcurve", "phasefield"):
            p.add_argument("--mesh", help="use this .msh instead of meshing (must match geometry)")
            p.add_argument("--quiet", action="store_true", help="no progress lines")
            p.add_argument("--debug", action="store_true", help="solver details (staggered passes)")
    args = ap.parse_args(argv)
    if getattr(args, "debug", False):
        import logging

        logging.basicConfig(level=logging.WARNING, format="%(message)s")
        logging.getLogger("solver").setLevel(logging.DEBUG)
    try:
        case = load_case(args.config, args.set)
        if args.command == "mesh":
            from . import config as cfgmod
            from .geometry import build_mesh

            cfg = cfgmod.resolve_jcurve(case)
            stats = build_mesh(cfgmod.geometry(cfg), args.out)
            print(f"wrote {args.out}: {stats}")
            return 0
        if args.command == "phasefield":
            from .pfrun import run_phasefield as run
        else:
            from .jcurve import run_jcurve as run
        side = run(case, args.out, mesh_path=args.mesh,
                   progress=None if args.quiet else (lambda s: print(s, flush=True)))
    except InputError as err:
        print(f"solver: error: {err}", file=sys.stderr)
        return 2
    except FileNotFoundError as err:
        print(f"solver: error: {err}", file=sys.stderr)
        return 2
    if side["status"] != "ok":
        failure = side.get("failure") or {"reason": side.get("stopped"), "last_stretch": side.get("last_stretch")}
        print(f"solver: case {side['status']}: {failure['reason']} "
              f"(last converged λ = {failure['last_stretch']:.5g})", file=sys.stderr)
        return 1
    from mpi4py import MPI

    if MPI.COMM_WORLD.rank == 0:
        print(f"wrote {args.out} ({side['wall_time']:.1f} s)")
    return 0
