"""`gearcore geometry FILE [--json]`: pair and member geometry (ISO 21771 quantities)."""

from __future__ import annotations

from . import common


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "geometry", help="gear pair geometry: diameters, contact ratio, path of contact",
        description="Rack-cutter geometry of the pair in FILE (checked: undercut, interference, "
                    "contact ratio, pointed teeth, centre distance).",
    )
    common.add_experiment(p)
    common.add_json(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ..geometry import pair_from_experiment

    exp = common.load(args)
    summary = pair_from_experiment(exp).summary()
    payload = {"experiment": exp.meta.name, "file": str(args.file), **summary}
    return common.emit(args, payload, human)


def human(payload: dict) -> str:
    pair = payload["pair"]
    lines = [f"{payload['experiment']} ({payload['file']})", "", "pair"]
    lines += ["  " + line for line in common.table([(k, v) for k, v in pair.items()]).splitlines()]
    keys = [k for k in payload["pinion"] if k in payload["gear"]]
    lines += ["", common.table([(k, payload["pinion"][k], payload["gear"][k]) for k in keys],
                               header=("", "pinion", "gear"))]
    return "\n".join(lines)
