"""``railvib view RESULT_DIR``: replay a source-model passage, or render it to PNG frames and a GIF."""
from __future__ import annotations

import sys


def add_parser(sub):
    p = sub.add_parser(
        "view", help="replay a source result (Exudyn SolutionViewer) or render it to frames",
        description="Replay the passage stored by 'railvib source --out DIR' in Exudyn's SolutionViewer (needs a "
                    "display), or with --frames render PNG frames and an animated GIF without a display "
                    "(Exudyn's software raytracer; matplotlib if that fails).")
    p.add_argument("result", metavar="RESULT_DIR", help="folder written by 'railvib source --out'")
    p.add_argument("--frames", metavar="DIR", default=None, help="render PNG frames (and passage.gif) into DIR")
    p.add_argument("--every", type=int, default=2, help="use every n-th stored frame (default 2)")
    p.add_argument("--scale", type=float, default=300.0, help="magnification of the rail deflection (default 300)")
    p.add_argument("--no-gif", action="store_true", help="PNG frames only")
    p.add_argument("--engine", choices=("auto", "exudyn", "matplotlib"), default="auto",
                   help="frame renderer (default: Exudyn's raytracer, matplotlib as fallback)")
    p.set_defaults(func=run)


def run(args) -> int:
    from railvib.source import view
    if args.frames is None:
        msg = view.replay(args.result)
        if msg != "replayed":
            print(f"railvib view: {msg}", file=sys.stderr)
            return 1
        return 0
    info = view.render_frames(args.result, args.frames, every=args.every, gif=not args.no_gif, scale=args.scale,
                              engine=args.engine)
    print(f"railvib view: {len(info['frames'])} frames rendered with {info['engine']} into {args.frames}"
          + (f"; animation {info['gif']}" if info["gif"] else ""))
    if info.get("note"):
        print(f"railvib view: note: {info['note']}")
    return 0
