# The study commands: sweep and scenarios, and the demo's studies.
"""``drake-manip sweep`` and ``scenarios``: the studies of :mod:`drake_manip.studies`."""

from __future__ import annotations

from .common import EXIT_FAILED, EXIT_OK, CommandError, Progress, writable_dir

__all__ = ['cmd_scenarios', 'cmd_sweep', 'demo_studies']

def demo_studies(out) -> bool:
    """Runs the demo's studies into ``out`` and writes their page; True if all agree."""
    import json

    from ..output.gallery import write_studies_page
    from ..studies.demo import DEMO_STUDIES, run_demo_studies

    progress = Progress(len(DEMO_STUDIES))
    names = list(DEMO_STUDIES)
    paths = run_demo_studies(out, progress=lambda name: progress.show(names.index(name),
                                                                       f"study {name}"))
    progress.finish()
    ok = True
    for path in paths:
        summary = json.loads(path.read_text())
        comps = summary["comparisons"]
        met = sum(bool(c["agrees"]) for c in comps)
        ok = ok and met == len(comps)
        print(f"study {summary['name']}: {summary['runs']} runs, {met} of {len(comps)} "
              f"comparisons with the chapter met")
    print(f"studies: {write_studies_page(out)}")
    return ok


def cmd_scenarios(args) -> int:
    """``drake-manip scenarios``: every scenario with its parameters."""
    from ..studies.report import scenarios_text

    print(scenarios_text())
    return EXIT_OK


def cmd_sweep(args) -> int:
    """``drake-manip sweep SCENARIO``: runs a study and writes its table and plots."""
    from ..studies import Study
    from ..studies.report import summary_lines, write_plots

    params = {}
    for item in args.param:
        name, sep, values = item.partition("=")
        if not sep or not name or not values:
            raise CommandError(f"--param expects NAME=VALUES, got {item!r}")
        if name in params:
            raise CommandError(f"--param {name} is given twice")
        params[name] = values
    if args.workers is not None and args.workers < 1:
        raise CommandError(f"--workers must be a positive integer, got {args.workers}")
    executor = args.executor or ("dask" if args.scheduler or (args.workers or 1) > 1 else "serial")
    study = Study(args.scenario, params, duration=args.duration, samples=args.samples,
                  seed=args.seed)
    out = writable_dir(args.out)
    progress = Progress(len(study))
    table = study.run(executor=executor, workers=args.workers, scheduler=args.scheduler, out=out,
                      resume=args.resume,
                      progress=lambda done, total: progress.show(done, f"runs of {study.scenario.name}"))
    progress.finish()
    for line in summary_lines(study, table):
        print(line)
    plots = write_plots(study, table, out)
    print(f"wrote {out}/: results.parquet study.json " + " ".join(p.name for p in plots))
    return EXIT_OK if not table["error"].astype(bool).any() else EXIT_FAILED
