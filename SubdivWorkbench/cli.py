"""Command line: ``/usr/bin/python3 -m SubdivWorkbench COMMAND ...``.

    python -m SubdivWorkbench subdivide IN OUT --scheme catmull-clark --levels 3 [--limit]
    python -m SubdivWorkbench info IN [--json]

Exit codes: 0 ok, 1 bad input (an unreadable file, an invalid cage: :class:`CageError`, a request
above the output limits, too little memory: one line on stderr), 2 usage; 0 quietly when the
output pipe is closed early (``info ... | head``). Output files are written atomically.

Commands live in :data:`COMMANDS` (name -> :class:`Command`). To add one, either call
:func:`register` before :func:`main`, or name a module in :data:`OPTIONAL_COMMANDS`: it is imported
only when the parser is built and only if it exists, and must define
``cli_add_arguments(parser)`` and ``cli_run(args) -> int`` (``cli_help``, a string, is optional).
"""

import argparse
import importlib
import importlib.util
import json
import os
import sys
import time
import warnings
from collections import Counter
from typing import Callable, NamedTuple

EXIT_OK, EXIT_BAD_INPUT, EXIT_USAGE = 0, 1, 2
PROG = "python -m SubdivWorkbench"
#: print per-level progress on stderr when the output has at least this many points
PROGRESS_POINTS = 50_000


class Command(NamedTuple):
    help: str
    add_arguments: Callable
    run: Callable


COMMANDS = {}

#: command name -> module providing ``cli_add_arguments`` / ``cli_run`` (loaded if it exists)
OPTIONAL_COMMANDS = {"analyse": "SubdivWorkbench.core.analysis"}


def register(name, help, add_arguments, run):
    """Add (or replace) the command ``name``: ``add_arguments(parser)``, ``run(args) -> int``."""
    COMMANDS[name] = Command(help, add_arguments, run)


# ---- subdivide ------------------------------------------------------------------------------
def _levels(text):
    from .core.schemes.base import MAX_LEVELS
    text = text.strip()
    if len(text) > 20 or not text.lstrip("+-").isdecimal():
        raise argparse.ArgumentTypeError(f"not a whole number of levels: {text[:24]!r}")
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"levels must be >= 0, got {value}")
    if value > MAX_LEVELS:
        raise argparse.ArgumentTypeError(f"levels must be at most {MAX_LEVELS}, got {value}")
    return value


def _cage_arguments(parser):
    from .core import BOUNDARY_MODES, CREASE_METHODS
    parser.add_argument("--boundary", choices=BOUNDARY_MODES,
                        help="boundary interpolation (default: the file's tag, else edge-only)")
    parser.add_argument("--crease-method", choices=CREASE_METHODS,
                        help="semi-sharp crease decay (default: the file's tag, else uniform)")


def _cage_options(args):
    options = {}
    if getattr(args, "boundary", None):
        options["boundary"] = args.boundary
    if getattr(args, "crease_method", None):
        options["crease_method"] = args.crease_method
    return options


def _subdivide_arguments(parser):
    from .core import available_schemes
    parser.add_argument("input", metavar="IN", help="cage file (.obj, .off, .ply, .stl)")
    parser.add_argument("output", metavar="OUT", help="output file (.obj, .off, .ply, .stl)")
    parser.add_argument("--scheme", default="catmull-clark", choices=available_schemes(),
                        help="subdivision scheme (default: catmull-clark)")
    parser.add_argument("--levels", type=_levels, default=3, help="refinement levels (default 3)")
    parser.add_argument("--limit", action="store_true",
                        help="push the points onto the limit surface and write normals")
    _cage_arguments(parser)
    noise = parser.add_mutually_exclusive_group()
    noise.add_argument("-q", "--quiet", action="store_true", help="no progress, no summary")
    noise.add_argument("-v", "--verbose", action="store_true", help="progress for every run")


def _subdivide_run(args):
    from .core import Cage, io, make_subdivider
    start = time.perf_counter()
    io.writable_format(args.output)             # an unknown output format fails before any work
    from .core.files import check_target
    check_target(args.output)                   # and so does a missing output folder
    cage = Cage.from_file(args.input, **_cage_options(args))
    subdivider = make_subdivider(args.scheme)
    subdivider.guard(cage, args.levels, args.limit)      # limits first: one line, no progress
    expected = subdivider.estimate(cage, args.levels)
    show = not args.quiet and (args.verbose or expected >= PROGRESS_POINTS)

    def progress(k, n):
        if show:
            print(f"{args.scheme}: level {k}/{n} ({time.perf_counter() - start:.2f} s)",
                  file=sys.stderr, flush=True)

    if show:
        print(f"{args.scheme}: {args.input}: {cage.n_vertices} points -> {expected:,} points "
              f"in {args.levels} levels{' (limit)' if args.limit else ''}", file=sys.stderr)
    result = subdivider.refine(cage, args.levels, limit=args.limit, progress=progress)
    result.write(args.output)
    if not args.quiet:
        print(f"wrote {args.output}: {result.n_vertices} vertices, {result.n_faces} faces "
              f"({args.scheme}, {args.levels} levels{', limit' if args.limit else ''}, "
              f"{time.perf_counter() - start:.2f} s)")
    return EXIT_OK


# ---- info -----------------------------------------------------------------------------------
def cage_info(cage):
    """Counts and invariants of ``cage`` as a JSON-safe dict (what ``info`` prints)."""
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    t = cage.topology
    nv, ne, nf = cage.n_vertices, cage.n_edges, cage.n_faces
    ev = cage.edges
    bd_mask = t.boundary_edge_mask
    bd = ev[bd_mask]

    def components(pairs):
        graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(nv, nv))
        return connected_components(graph, directed=False)[0]

    n_components = components(ev)
    bd_vertices = np.zeros(nv, dtype=bool)
    bd_vertices[bd.ravel()] = True
    # every boundary vertex of a manifold cage has two boundary edges: one loop per component
    loops = components(bd) - int((~bd_vertices).sum()) if len(bd) else 0
    chi = nv - ne + nf
    valence = cage.valence
    extraordinary = np.where(bd_vertices, valence != 3, valence != 4)
    s = cage.edge_sharpness
    knots = cage.knots
    pts = cage.points

    def histogram(values):
        return {int(k): int(v) for k, v in sorted(Counter(values.tolist()).items())}

    return {
        "vertices": int(nv), "edges": int(ne), "faces": int(nf),
        "half_edges": int(t.n_halfedges),
        "face_sizes": histogram(cage.face_sizes),
        "valences": histogram(valence),
        "extraordinary_vertices": int(extraordinary.sum()),
        "boundary_edges": int(bd_mask.sum()),
        "boundary_loops": int(loops),
        "components": int(n_components),
        "euler_characteristic": int(chi),
        "genus": int((2 * n_components - chi - loops) // 2),
        "sharp_edges": int((s > 0).sum()),
        "infinitely_sharp_edges": int((s >= 10).sum()),
        "semi_sharp_edges": int(((s > 0) & (s < 10)).sum()),
        "sharp_corners": int((cage.vertex_sharpness > 0).sum()),
        "knot_intervals": len(knots),
        "knot_range": ([min(knots.values()), max(knots.values())] if knots else None),
        "default_knot": cage.default_knot,
        "holes": int(cage.face_holes.sum()),
        "boundary_mode": cage.boundary,
        "crease_method": cage.crease_method,
        "bounding_box": [pts.min(axis=0).tolist(), pts.max(axis=0).tolist()],
    }


def _histogram_text(h):
    return "  ".join(f"{k}:{v}" for k, v in h.items()) or "-"


def format_info(path, info):
    """``info`` (from :func:`cage_info`) as aligned text lines."""
    lo, hi = info["bounding_box"]
    knots = f"{info['knot_intervals']} set (default {info['default_knot']:g})"
    if info["knot_range"]:
        knots += f", from {info['knot_range'][0]:g} to {info['knot_range'][1]:g}"
    rows = [
        ("file", path),
        ("vertices", info["vertices"]), ("edges", info["edges"]), ("faces", info["faces"]),
        ("half-edges", info["half_edges"]),
        ("face sizes", _histogram_text(info["face_sizes"])),
        ("valences", _histogram_text(info["valences"])),
        ("extraordinary vertices", info["extraordinary_vertices"]),
        ("boundary edges", info["boundary_edges"]), ("boundary loops", info["boundary_loops"]),
        ("components", info["components"]),
        ("euler characteristic", info["euler_characteristic"]), ("genus", info["genus"]),
        ("sharp edges", f"{info['sharp_edges']} (infinitely sharp {info['infinitely_sharp_edges']}"
                        f", semi-sharp {info['semi_sharp_edges']})"),
        ("sharp corners", info["sharp_corners"]),
        ("knot intervals", knots),
        ("holes", info["holes"]),
        ("boundary mode", info["boundary_mode"]), ("crease method", info["crease_method"]),
        ("bounding box", "(" + ", ".join(f"{v:g}" for v in lo) + ") - ("
         + ", ".join(f"{v:g}" for v in hi) + ")"),
    ]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k + ':':<{width + 1}} {v}" for k, v in rows)


def _info_arguments(parser):
    parser.add_argument("input", metavar="IN", help="cage file (.obj, .off, .ply, .stl)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    _cage_arguments(parser)


def _info_run(args):
    from .core import Cage
    cage = Cage.from_file(args.input, **_cage_options(args))
    info = cage_info(cage)
    if args.json:
        print(json.dumps(dict(file=args.input, **info), indent=1))
    else:
        print(format_info(args.input, info))
    return EXIT_OK


register("subdivide", "refine a cage file and write the result", _subdivide_arguments,
         _subdivide_run)
register("info", "counts, histograms and invariants of a cage file", _info_arguments, _info_run)


# ---- optional commands ----------------------------------------------------------------------
def _load_optional():
    """Commands from :data:`OPTIONAL_COMMANDS` whose module exists (imported here, not before)."""
    out = dict(COMMANDS)
    for name, module in OPTIONAL_COMMANDS.items():
        if name in out:
            continue
        try:
            found = importlib.util.find_spec(module) is not None
        except ModuleNotFoundError:
            found = False
        if not found:
            continue
        try:
            mod = importlib.import_module(module)
        except Exception as exc:                # a broken module must not break other commands
            error = f"{module} failed to import: {type(exc).__name__}: {exc}"

            def broken(args, error=error):
                print(f"{PROG} {args.command}: error: {error}", file=sys.stderr)
                return EXIT_BAD_INPUT

            out[name] = Command(f"(unavailable: {error})", lambda p: None, broken)
            continue
        if hasattr(mod, "cli_add_arguments") and hasattr(mod, "cli_run"):
            out[name] = Command(getattr(mod, "cli_help", (mod.__doc__ or name).splitlines()[0]),
                                mod.cli_add_arguments, mod.cli_run)
    return out


def build_parser():
    from . import __version__
    parser = argparse.ArgumentParser(
        prog=PROG, description="Subdivision surfaces from the command line (SubdivWorkbench).")
    parser.add_argument("--version", action="version", version=f"SubdivWorkbench {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, cmd in _load_optional().items():
        p = sub.add_parser(name, help=cmd.help, description=cmd.help)
        cmd.add_arguments(p)
        p.set_defaults(run=cmd.run)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"warning: {message}", file=sys.stderr)


def main(argv=None):
    """Run the command line; returns the exit code."""
    from .core import CageError
    parser = build_parser()
    args = parser.parse_args(argv)              # usage errors: SystemExit(2)
    if not getattr(args, "command", None):
        parser.print_usage(sys.stderr)
        print(f"{PROG}: error: a command is required ({', '.join(_load_optional())})",
              file=sys.stderr)
        return EXIT_USAGE
    with warnings.catch_warnings():
        warnings.simplefilter("default")
        warnings.showwarning = _show_warning
        try:
            code = int(args.run(args) or EXIT_OK)
            sys.stdout.flush()                  # a closed pipe shows here, not at exit
            return code
        except BrokenPipeError:                 # output piped into `head`: not an error
            _silence_stdout()
            return EXIT_OK
        except CageError as exc:
            _error(args, exc)
            return EXIT_BAD_INPUT
        except OSError as exc:
            _error(args, exc.strerror and f"{exc.filename or ''}: {exc.strerror}" or exc)
            return EXIT_BAD_INPUT
        except MemoryError:
            _error(args, "not enough memory for this request (lower --levels, or drop --limit)")
            return EXIT_BAD_INPUT
        except RecursionError:
            _error(args, "the input nests too deeply")
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            print(f"{PROG} {args.command}: interrupted", file=sys.stderr)
            return 130
        except Exception as exc:                # a bug, but still one line and exit 1
            if os.environ.get("SUBDIV_DEBUG"):
                raise
            _error(args, f"internal error: {type(exc).__name__}: {exc} (SUBDIV_DEBUG=1 shows "
                         f"the traceback)")
            return EXIT_BAD_INPUT


def _error(args, message):
    """One line on stderr (newlines of a message folded)."""
    text = " ".join(str(message).split())
    try:
        print(f"{PROG} {args.command}: error: {text}", file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _silence_stdout():
    """After a closed pipe: point stdout at /dev/null so the interpreter's final flush is quiet."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass
