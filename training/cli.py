"""The ``resgait`` command line: one tool, one subcommand per job.

Heavy libraries (MuJoCo, torch) are imported inside each subcommand, so
``resgait replicate`` stays quick.
"""

from __future__ import annotations

import argparse
import sys


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(prog="resgait", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)

    rep = sub.add_parser("replicate", help="recompute the paper's Tables 2-5 and Figs. 5-9 (kinematic, no physics)")
    rep.add_argument("--out", help="folder for the PNG figures")
    rep.add_argument("--json", dest="json_path", help="write the results as JSON to this file")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``resgait`` console script."""
    args = build_parser().parse_args(argv)
    if args.command == "replicate":
        from training.replicate import main as replicate

        return replicate(args.out, args.json_path)
    raise AssertionError(args.command)  # argparse rejects unknown commands first


if __name__ == "__main__":
    sys.exit(main())
