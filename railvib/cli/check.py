"""``railvib check FILE...``: validate model files."""
from __future__ import annotations

import sys


def add_parser(sub):
    p = sub.add_parser("check", help="validate model files",
                       description="Validate model files (YAML). Prints one line per file; stops with exit "
                                   "code 2 at the first invalid file, naming the file, key, value and what is "
                                   "allowed.")
    p.add_argument("files", nargs="+", metavar="FILE", help="model files or built-in names")
    p.set_defaults(func=run)


def run(args) -> int:
    from railvib import io
    for f in args.files:
        m = io.load(f)  # InputError -> exit 2 in main()
        print(f"ok  {f}  ({type(m).__name__.lower()} {getattr(m, 'name', '')!r})")
    sys.stdout.flush()
    return 0
