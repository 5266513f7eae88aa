"""``python -m gear_core.report --latest`` prints the path of the latest stored report;
``--build OUT [--experiment FILE]`` writes a report from the latest stored artefacts."""

from __future__ import annotations

import argparse
import sys


def main(argv=None) -> int:
    from . import ReportError, build_from_store, latest_report

    ap = argparse.ArgumentParser(prog="python -m gear_core.report", description=__doc__)
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--latest", action="store_true", help="print the path of the latest report.html in the store")
    g.add_argument("--build", metavar="OUT", help="write report.html into OUT from the latest stored artefacts")
    ap.add_argument("--store", default=None, help="store root (default: env GEARCORE_STORE or data/store)")
    ap.add_argument("--experiment", default=None, help="experiment TOML for the gear data (with --build)")
    args = ap.parse_args(argv)
    try:
        if args.latest:
            print(latest_report(store_root=args.store))
        else:
            exp = None
            if args.experiment:
                from gear_core.config import load_experiment

                exp = load_experiment(args.experiment)
            print(build_from_store(args.build, exp, store_root=args.store))
    except (ReportError, ValueError) as err:
        print(f"gear_core.report: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
