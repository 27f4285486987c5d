# The figure gallery: a static out/index.html built from the figures' summary.json files.
"""A static HTML gallery of the chapter's figures.

:func:`write_gallery` reads every ``<out>/<figure>/summary.json`` written by
:func:`drake_manip.figures.runner.run_figure` and writes ``<out>/index.html``:
an overview table, then one section per figure with its block diagram (the
SVG), its response plot, the chapter's predictions against the measurements,
the loop analysis when one was written beside the summary (the closed-loop
poles against the design, the margins, ``bode.png`` and ``poles.png``), the settings used, and links to the logged signals (``.npz``) and to any
Meshcat replay (``.html``) beside the summary.  The page links only to files
in the output folder by relative paths and carries its own CSS, so it opens
from disk with no network.
"""

from __future__ import annotations

import html
import json
import math
import re
from pathlib import Path
from urllib.parse import quote

__all__ = ["GALLERY_FILE", "STUDIES_FILE", "gallery_html", "load_summaries", "studies_html",
           "write_gallery", "write_studies_page"]

GALLERY_FILE = "index.html"
STUDIES_FILE = "studies.html"

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 0 auto;
       max-width: 78rem; padding: 1rem 2rem 3rem; color: #1d2228; line-height: 1.45; }
h1 { font-size: 1.6rem; margin-bottom: .2rem; }
h2 { font-size: 1.3rem; margin: 0 0 .2rem; }
h2 .title { font-weight: normal; }
section.figure { border-top: 1px solid #c9ced6; padding-top: 1.2rem; margin-top: 2rem; }
.meta { color: #59606b; margin: 0 0 .8rem; }
.pictures { display: flex; flex-wrap: wrap; gap: 1.2rem; align-items: flex-start; }
.pictures figure { margin: 0; flex: 1 1 30rem; min-width: 18rem; }
.pictures img { max-width: 100%; height: auto; border: 1px solid #e1e4e8; background: #fff; }
figcaption { font-size: .85rem; color: #59606b; }
table { border-collapse: collapse; margin: .8rem 0; font-size: .92rem; }
th, td { border: 1px solid #d5d9df; padding: .25rem .55rem; text-align: left; vertical-align: top; }
th { background: #f3f5f7; }
td.num { text-align: right; font-variant-numeric: tabular-nums; font-family: ui-monospace, monospace; }
.yes { color: #17663a; font-weight: bold; }
.no { color: #b3261e; font-weight: bold; }
dl.notes { display: grid; grid-template-columns: max-content auto; gap: .1rem 1rem; font-size: .9rem; }
dl.notes dt { color: #59606b; }
dl.notes dd { margin: 0; font-family: ui-monospace, monospace; }
.files a { margin-right: .8rem; }
"""


def _figure_key(summary: dict):
    digits = tuple(int(x) for x in re.findall(r"\d+", str(summary.get("number", "")))[:3])
    return digits, str(summary.get("name", ""))


def load_summaries(out_dir, *, names=None) -> list[dict]:
    """Reads the figures' summaries under ``out_dir``, in chapter order.

    Args:
        out_dir: The output folder holding one folder per figure.
        names: Figure names to include (default: every folder with a
            ``summary.json``).

    Returns:
        The summaries as dicts, each with its folder under the key ``"folder"``.

    Raises:
        ValueError: ``out_dir`` is not a folder, a named figure has no
            summary, or a summary is not valid JSON.
    """
    out = Path(out_dir)
    if not out.is_dir():
        raise ValueError(f"out_dir must be an existing folder, got {str(out)!r}")
    if names is None:
        paths = sorted(out.glob("*/summary.json"))
    else:
        paths = [out / name / "summary.json" for name in names]
        missing = [str(p) for p in paths if not p.is_file()]
        if missing:
            raise ValueError(f"no summary for figure(s): {', '.join(missing)}")
    summaries = []
    for path in paths:
        try:
            summary = json.loads(path.read_text())
        except json.JSONDecodeError as err:
            raise ValueError(f"{path} is not valid JSON: {err}") from None
        summary.setdefault("name", path.parent.name)
        summary["folder"] = path.parent
        summaries.append(summary)
    return sorted(summaries, key=_figure_key)


def _e(text) -> str:
    return html.escape(str(text), quote=True)


def _href(out: Path, path: Path) -> str:
    return quote(path.relative_to(out).as_posix())


def _number(x) -> str:
    try:
        value = float(x)
    except (TypeError, ValueError):
        return _e(x)
    return "nan" if math.isnan(value) else f"{value:.6g}"


def _criterion(c: dict) -> str:
    relation = c.get("relation", "=")
    if relation == "<":
        return "measured &lt; predicted"
    if relation == ">":
        return "measured &gt; predicted"
    return f"|measured &minus; predicted| &le; {_number(c.get('tolerance', 0.0))}"


def _verdict(ok: bool) -> str:
    return '<span class="yes">yes</span>' if ok else '<span class="no">no</span>'


def _equations(summary: dict) -> str:
    eqs = summary.get("equations") or []
    return ", ".join(f"({_e(eq)})" for eq in eqs) if eqs else "none"


def _picture(out, folder, files, key, fallback, alt, caption) -> str:
    name = files.get(key, fallback)
    path = folder / name
    if not path.is_file():
        return f'<figure><figcaption>{_e(caption)}: not written</figcaption></figure>'
    href = _href(out, path)
    return (f'<figure><a href="{href}"><img src="{href}" alt="{_e(alt)}" loading="lazy"></a>'
            f"<figcaption>{_e(caption)}</figcaption></figure>")


def _comparison_table(comparisons) -> str:
    if not comparisons:
        return "<p>No prediction to compare with.</p>"
    rows = []
    for c in comparisons:
        eq = f"({_e(c['equation'])})" if c.get("equation") else ""
        rows.append(
            f"<tr><td>{_e(c.get('quantity', ''))}</td><td>{eq}</td>"
            f'<td class="num">{_number(c.get("predicted"))}</td>'
            f'<td class="num">{_number(c.get("measured"))}</td>'
            f"<td>{_criterion(c)}</td><td>{_verdict(bool(c.get('agrees')))}</td></tr>")
    return ('<table class="comparisons"><thead><tr><th>Quantity</th><th>Equation</th>'
            "<th>Chapter's prediction</th><th>Measured in simulation</th><th>Criterion</th>"
            "<th>Agrees</th></tr></thead><tbody>" + "".join(rows) + "</tbody></table>")


def _notes(notes) -> str:
    if not notes:
        return ""
    items = []
    for key, value in notes.items():
        text = value if isinstance(value, str) else json.dumps(value, default=str)
        items.append(f"<dt>{_e(key)}</dt><dd>{_e(text)}</dd>")
    return '<h3>Settings</h3><dl class="notes">' + "".join(items) + "</dl>"


def _links(out, folder) -> str:
    parts = []
    logs = sorted(folder.glob("*.npz"))
    replays = sorted(folder.glob("*.html"))
    if logs:
        parts.append("Logs: " + " ".join(
            f'<a href="{_href(out, p)}">{_e(p.name)}</a>' for p in logs))
    if replays:
        parts.append("Meshcat replays: " + " ".join(
            f'<a href="{_href(out, p)}">{_e(p.name)}</a>' for p in replays))
    extra = [p for p in (folder / "diagram.dot", folder / "summary.json") if p.is_file()]
    if extra:
        parts.append("Files: " + " ".join(
            f'<a href="{_href(out, p)}">{_e(p.name)}</a>' for p in extra))
    return '<p class="files">' + "<br>".join(parts) + "</p>" if parts else ""


def _loop_analysis(out: Path, folder: Path) -> str:
    """The pole table and the Bode plot of ``analysis.json`` (written by the loop report), if any."""
    path = folder / "analysis.json"
    if not path.is_file():
        return ""
    try:
        report = json.loads(path.read_text())
    except json.JSONDecodeError:
        return ""
    design = report.get("design") or {}
    rows = []
    for m in report.get("modes") or []:
        rows.append(f'<tr><td class="num">{_number(m.get("omega_n"))}</td>'
                    f'<td class="num">{_number(m.get("zeta"))}</td>'
                    f'<td class="num">{_number(m.get("design_omega"))}</td>'
                    f'<td class="num">{_number(m.get("design_zeta"))}</td></tr>')
    table = ('<table class="poles"><thead><tr><th>omega_n [rad/s]</th><th>zeta</th>'
             "<th>design omega</th><th>design zeta</th></tr></thead><tbody>" + "".join(rows)
             + "</tbody></table>")
    mg = report.get("margins") or {}
    margins = (f"<p>Margins at the plant's actuation: gain {_number(mg.get('gain_margin'))}, "
               f"phase {_number(mg.get('phase_margin_deg'))} deg at "
               f"{_number(mg.get('gain_crossover_rad_s'))} rad/s, delay "
               f"{_number(mg.get('delay_margin_s'))} s"
               + (f"; discrete, T = {_number(report.get('dt'))} s" if report.get("dt") else "")
               + (f"; design {_e(', '.join(f'{k} = {v}' for k, v in design.items()))}" if design else "")
               + ".</p>")
    bode = _picture(out, folder, {}, "bode", "bode.png", "Bode plot of the loop transfer",
                    "Bode plot of the loop transfer at the plant's actuation, margins marked")
    poles = _picture(out, folder, {}, "poles", "poles.png", "Closed-loop poles",
                     "Closed-loop poles of the linearized Diagram (x) and the design (o)")
    return (f"<h3>Loop analysis <code>drake-manip analyze {_e(folder.name)}</code></h3>"
            f'{margins}{table}<div class="pictures">{bode}{poles}</div>')


def _section(out: Path, s: dict) -> str:
    folder = s["folder"]
    files = s.get("files") or {}
    name, number, title = s.get("name", folder.name), s.get("number", ""), s.get("title", "")
    diagram = _picture(out, folder, files, "svg", "diagram.svg", f"Block diagram of Fig {number}",
                       "Block diagram: the control structure, with the feedback drawn back")
    plot = _picture(out, folder, files, "plot", "response.png", f"Response of Fig {number}",
                    "Response: the simulation against the chapter's prediction")
    return (f'<section class="figure" id="{_e(name)}">'
            f'<h2>Fig {_e(number)} <span class="title">{_e(title)}</span></h2>'
            f'<p class="meta">Section {_e(s.get("section", ""))} &middot; '
            f"equations {_equations(s)} &middot; <code>drake-manip run {_e(name)}</code></p>"
            f'<div class="pictures">{diagram}{plot}</div>'
            f"{_comparison_table(s.get('comparisons') or [])}{_loop_analysis(out, folder)}"
            f"{_notes(s.get('notes'))}{_links(out, folder)}</section>")


def _overview(summaries) -> str:
    rows = []
    for s in summaries:
        comps = s.get("comparisons") or []
        agree = sum(bool(c.get("agrees")) for c in comps)
        ok = agree == len(comps)
        verdict = f'<span class="{"yes" if ok else "no"}">{agree}/{len(comps)}</span>'
        rows.append(f'<tr><td><a href="#{_e(s["name"])}">Fig {_e(s.get("number", ""))}</a></td>'
                    f"<td>{_e(s.get('title', ''))}</td><td>{_e(s.get('section', ''))}</td>"
                    f"<td>{verdict}</td></tr>")
    return ('<table class="overview"><thead><tr><th>Figure</th><th>Title</th><th>Section</th>'
            "<th>Predictions met</th></tr></thead><tbody>" + "".join(rows) + "</tbody></table>")


def gallery_html(out_dir, *, names=None,
                 title: str = "Manipulator Control (CS223A chapter 7) in Drake") -> str:
    """The gallery page (HTML) for the figures under ``out_dir``.

    Args:
        out_dir: The directory the figures were written to (see :func:`load_summaries`).
        names: The figures to show, in order (default: every figure found).
        title: The page's title.
    """
    from .._version import __version__

    out = Path(out_dir)
    summaries = load_summaries(out, names=names)
    comps = [c for s in summaries for c in (s.get("comparisons") or [])]
    agree = sum(bool(c.get("agrees")) for c in comps)
    intro = (f"{len(summaries)} figure{'s' if len(summaries) != 1 else ''}; "
             f"{agree} of {len(comps)} predictions of the chapter met by the simulation. "
             f"drake_manip {_e(__version__)}.")
    body = "".join(_section(out, s) for s in summaries)
    if (out / STUDIES_FILE).is_file():
        intro += f' <a href="{STUDIES_FILE}">Studies: sweeps and Monte Carlo of the loops</a>.'
    return ("<!DOCTYPE html>\n"
            f'<html lang="en"><head><meta charset="utf-8"><title>{_e(title)}</title>'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<style>{_CSS}</style></head><body>"
            f"<header><h1>{_e(title)}</h1><p>{intro}</p></header>"
            f"<nav>{_overview(summaries)}</nav><main>{body}</main></body></html>\n")


def write_gallery(out_dir, *, names=None,
                  title: str = "Manipulator Control (CS223A chapter 7) in Drake") -> Path:
    """Writes ``<out_dir>/index.html`` and returns its path.

    Args:
        out_dir: The output folder of :func:`~drake_manip.figures.runner.run_figure`.
        names: Figure names to include (default: every figure with a summary).
        title: The page's title.

    Raises:
        ValueError: As :func:`load_summaries`.
    """
    path = Path(out_dir) / GALLERY_FILE
    path.write_text(gallery_html(out_dir, names=names, title=title), encoding="utf-8")
    return path


def _study_section(out: Path, s: dict) -> str:
    folder = s["folder"]
    pictures = "".join(
        _picture(out, folder, {}, "plot", name, name, name.rsplit(".", 1)[0].replace("_", " "))
        for name in s.get("plots") or [])
    spec = s.get("spec") or {}
    params = " ".join(f"--param {k}={v}" for k, v in (spec.get("params") or {}).items())
    samples = f" --samples {spec['samples']} --seed {spec['seed']}" if spec.get("samples", 1) > 1 else ""
    command = (f"drake-manip sweep {s.get('scenario', '')} {params}{samples} "
               f"--duration {spec.get('duration', '')} --out DIR")
    files = [p for p in (folder / "results.parquet", folder / "study.json") if p.is_file()]
    links = " ".join(f'<a href="{_href(out, p)}">{_e(p.name)}</a>' for p in files)
    return (f'<section class="figure" id="{_e(s.get("name", folder.name))}">'
            f'<h2>{_e(s.get("name", folder.name))} <span class="title">{_e(s.get("doc", ""))}</span></h2>'
            f'<p class="meta">{_e(s.get("runs", ""))} runs in {_number(s.get("seconds", 0))} s; '
            f'{_e(s.get("stable", ""))} stable, {_e(s.get("diverged", ""))} diverged &middot; '
            f"<code>{_e(command)}</code></p>"
            f'<div class="pictures">{pictures}</div>'
            f"{_comparison_table(s.get('comparisons') or [])}"
            f'<p class="files">Files: {links}</p></section>')


def studies_html(out_dir, *, title: str = "Studies: sweeps and Monte Carlo of the chapter's loops") -> str:
    """The studies page for ``<out_dir>/studies/*/summary.json``
    (written by :func:`drake_manip.studies.demo.run_demo_studies`)."""
    out = Path(out_dir)
    summaries = []
    for path in sorted(out.glob("studies/*/summary.json")):
        summary = json.loads(path.read_text())
        summary["folder"] = path.parent
        summaries.append(summary)
    comps = [c for s in summaries for c in (s.get("comparisons") or [])]
    agree = sum(bool(c.get("agrees")) for c in comps)
    intro = (f"{len(summaries)} studies; {agree} of {len(comps)} comparisons with the chapter met. "
             f'<a href="{GALLERY_FILE}">The figures</a>.')
    body = "".join(_study_section(out, s) for s in summaries)
    return ("<!DOCTYPE html>\n"
            f'<html lang="en"><head><meta charset="utf-8"><title>{_e(title)}</title>'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<style>{_CSS}</style></head><body>"
            f"<header><h1>{_e(title)}</h1><p>{intro}</p></header><main>{body}</main></body></html>\n")


def write_studies_page(out_dir) -> Path:
    """Writes ``<out_dir>/studies.html`` (see :func:`studies_html`) and returns its path."""
    path = Path(out_dir) / STUDIES_FILE
    path.write_text(studies_html(out_dir), encoding="utf-8")
    return path
