"""`gearcore optimize FILE`: tip-relief optimisation, paper eq. (1) (DESIGN.md section 5)."""

from __future__ import annotations

import sys

from . import common


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "optimize", help="tip-relief optimisation (weighted PPLTE, NSGA-II / TPE, Pareto front)",
        description="Optimise the tip relief (amount C_a, length L_a) of the [optimization] table "
                    "of FILE: weighted-sum objective of paper eq. (1) (the base design scores the "
                    "sum of the weights), NSGA-II multi-objective Pareto front over the "
                    "conditions' PPLTEs. The study is resumable: the same command continues it.",
    )
    common.add_experiment(p)
    p.add_argument("--trials", type=int, default=None, help="trials per study (default: optimization.trials)")
    p.add_argument("--seed", type=int, default=None, help="sampler seed (default: optimization.seed)")
    p.add_argument("--storage", default=None, metavar="URL",
                   help="Optuna storage: sqlite:///study.db, postgresql://user@host/db, journal:PATH "
                        "(default: a journal file under the store, <store>/optuna/<study>.log)")
    p.add_argument("--workers", type=int, default=1, help="worker processes sharing the study (default 1)")
    p.add_argument("--sampler", choices=("nsga2", "tpe"), default="nsga2",
                   help="sampler of the weighted-sum study (default nsga2, a genetic algorithm)")
    p.add_argument("--evaluator", choices=("ltca", "analytic"), default="ltca",
                   help="objective model: the LTCA (default) or a cheap analytic stand-in (demo)")
    p.add_argument("--grid", action="store_true",
                   help="also evaluate the whole (C_a, L_a) grid and report the distance to its best")
    p.add_argument("--no-pareto", action="store_true", help="skip the multi-objective NSGA-II study")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    common.add_json(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ..optimize import evaluator_for_experiment, normalise_storage_url, optimize_experiment

    exp = common.load(args)
    normalise_storage_url(args.storage, "check")     # a bad URL fails before the model is built
    if args.trials is not None and args.trials < 1:
        raise ValueError(f"--trials must be >= 1, got {args.trials}")
    if args.workers < 1:
        raise ValueError(f"--workers must be >= 1, got {args.workers}")
    evaluator = evaluator_for_experiment(exp, args.evaluator)
    res = optimize_experiment(
        exp, evaluator=evaluator, trials=args.trials, seed=args.seed, storage=args.storage,
        workers=args.workers, sampler=args.sampler, multi=not args.no_pareto, grid=args.grid,
        show_progress=not args.no_progress and sys.stderr.isatty())
    payload = {"experiment": exp.meta.name, "file": str(args.file), **res.summary()}
    return common.emit(args, payload, human)


def human(payload: dict) -> str:
    b = payload["best"]
    lines = [
        f"{payload['experiment']} ({payload['file']}): tip-relief optimisation, "
        f"{payload['sampler']} on eq. (1), evaluator {payload['evaluator']}",
        f"study {payload['study']}: {payload['n_trials']} trials ({payload['n_failed']} failed), "
        f"Pareto front {payload['pareto_size']} designs",
        "",
        f"best: C_a = {b['tip_relief_amount_um']} um, L_a = {b['tip_relief_length_mm']:.2f} mm "
        f"on {' + '.join(b['apply_to'])} ({b['kind']}), objective {b['objective']:.4f} "
        f"(base design {payload['base']['objective']:.1f})",
        "",
        common.table([(c, payload["base"]["pplte_um"][c], v, payload["improvement_percent"][c])
                      for c, v in b["pplte_um"].items()],
                     header=("condition", f"{payload['base']['design']} PPLTE um", "optimum PPLTE um",
                             "improvement %")),
    ]
    if "grid" in payload:
        lines.append("")
        rows = [(k, v.get("best_objective"), v["grid_objective"], v.get("gap_percent"),
                 v.get("trials_to_within_1_percent")) for k, v in payload["grid"].items()]
        lines.append(common.table(rows, header=("optimiser", "best", "grid best", "gap %", "trials to 1 %")))
    lines += ["", "design to add to the experiment file:", "", payload["optimum_toml"]]
    return "\n".join(lines)
