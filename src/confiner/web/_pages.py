"""The page and its fragments, as HTML text; every value from a file is escaped.

The page loads only ``/static/`` files (its style sheet, htmx and a few lines of
script for the tabs); htmx posts the forms and swaps in the fragments made here.
The charts, the comparison and the adaptation check are the HTML report's own
sections (:func:`confiner.report._build.analysis_sections`).
"""

from __future__ import annotations

import base64
import math
from typing import Any

from confiner.report import _html as h

STATUS_MEANING = {
    "ok": "identified",
    "implausible": "computed, an input is outside what a lab measures (units?)",
    "extrapolated": "computed beyond the master curve (on request): not verified",
    "out_of_range": "outside the master curve: no number",
    "invalid_input": "a value is missing or impossible: no number",
}

HTMX_CONFIG = (
    '{"responseHandling": [{"code": "204", "swap": false}, {"code": ".*", "swap": true}],'
    ' "includeIndicatorStyles": false, "allowEval": false, "allowScriptTags": false}'
)
"""htmx settings: error responses are shown (they hold the message in plain words); no
``eval`` and no script from a response is ever run."""

SHAPES = (
    ("attached_hemisphere", "attached hemisphere (a cell spread on the glass)"),
    ("suspended_sphere", "suspended sphere (a round cell)"),
)
KINEMATICS = (
    ("axisymmetric", "axisymmetric (a round cell)"),
    ("plane_strain", "plane strain (a long cell, cross-section)"),
)


def _options(name: str, choices: tuple[tuple[str, str], ...], prefix: str = "") -> str:
    items = "".join(
        f'<option value="{h.text(prefix + value)}">{h.text(label)}</option>'
        for value, label in choices
    )
    return f'<select name="{h.text(name)}">{items}</select>'


def error(message: str) -> str:
    """A message in plain words, shown where the result would be."""
    return f'<p class="error" role="alert">{h.text(message)}</p>'


def index(version: str) -> str:
    """The whole page: the Identify and Simulate tabs."""
    identify_form = f"""
<form id="identify-form" hx-post="/identify" hx-encoding="multipart/form-data"
      hx-target="#identify-result" hx-indicator="#identify-busy" hx-disabled-elt="find button">
  <fieldset><legend>Measurements</legend>
    <label>Table (CSV, TSV, Excel .xlsx or a Fiji Results export)
      <input type="file" name="file" accept=".csv,.tsv,.txt,.tab,.xlsx,.xlsm" required></label>
    <label>Gel modulus for every row, kPa (if the table has no e_gel_kpa column)
      <input type="text" inputmode="decimal" name="e_gel_kpa" placeholder="e.g. 5"></label>
    <label>Diameter uncertainty, µm (if no sigma_d_um column)
      <input type="text" inputmode="decimal" name="sigma_d_um" placeholder="0"></label>
    <label>Relative gel-modulus uncertainty (if no sigma_e_gel_rel column)
      <input type="text" inputmode="decimal" name="sigma_e_gel_rel" placeholder="e.g. 0.1"></label>
    <label>Pixel size, µm (only if the diameters are in pixels)
      <input type="text" inputmode="decimal" name="pixel_size_um"></label>
  </fieldset>
  <fieldset><legend>Model: a shipped master curve, or your own</legend>
    <label>Cell shape {_options("set", SHAPES, "geometry.cell_shape=")}</label>
    <label>Kinematics {_options("set", KINEMATICS, "model.kinematics=")}</label>
    <label>Or your own master curve (from <code>confiner curve build</code>; for a load or
      pressure other than the shipped travel) <input type="file" name="curve" accept=".tsv"></label>
  </fieldset>
  <fieldset><legend>Interval</legend>
    <label>Method <select name="method"><option value="delta">delta (linearised)</option>
      <option value="monte_carlo">Monte Carlo (sampled)</option></select></label>
    <label>Confidence <input type="text" inputmode="decimal" name="confidence" value="0.95"></label>
    <label class="check"><input type="checkbox" name="extrapolate" value="on">
      extrapolate up to a decade beyond the curve (status extrapolated)</label>
  </fieldset>
  <button type="submit">Identify</button>
  <span id="identify-busy" class="busy">identifying…</span>
</form>
<div id="identify-result" aria-live="polite"></div>"""
    simulate_form = """
<form id="simulate-form" hx-post="/simulate" hx-target="#simulate-result"
      hx-disabled-elt="find button[type=submit]">
  <fieldset><legend>Cell and gel</legend>
    <label>Modulus ratio E_cell/E_gel
      <input type="text" inputmode="decimal" name="modulus_ratio" value="1"></label>
    <label>Cell Poisson ratio <input type="text" inputmode="decimal" name="nu" value="0.49"></label>
    <label>Cell shape <select name="cell_shape">
      <option value="attached_hemisphere">attached hemisphere</option>
      <option value="suspended_sphere">suspended sphere</option></select></label>
    <label>Kinematics <select name="kinematics">
      <option value="axisymmetric">axisymmetric</option>
      <option value="plane_strain">plane strain</option></select></label>
  </fieldset>
  <fieldset><legend>Load</legend>
    <label>Controlled by <select name="load_mode">
      <option value="displacement">piston travel</option>
      <option value="pressure">piston pressure</option></select></label>
    <label>Travel, in initial diameters D0
      <input type="text" inputmode="decimal" name="displacement" value="0.5"></label>
    <label>Pressure P/E_gel (pressure mode)
      <input type="text" inputmode="decimal" name="pressure_ratio" value="0.05"></label>
    <label>Mesh <select name="mesh_preset">
      <option value="coarse">coarse (fast)</option>
      <option value="default" selected>default</option>
      <option value="fine">fine (slow)</option></select></label>
  </fieldset>
  <button type="submit">Simulate</button>
</form>
<div id="simulate-result" aria-live="polite"></div>"""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="htmx-config" content='{HTMX_CONFIG}'>
<title>confiner</title>
<link rel="stylesheet" href="/static/confiner.css">
<script src="/static/htmx.min.js"></script>
<script src="/static/confiner.js"></script>
</head><body><main>
<h1>confiner <span class="sub">{h.text(version)}</span></h1>
<p class="sub">Cell stiffness from the dynamic cell confiner: gel modulus and diameters in,
E_cell out. Everything runs on this computer; nothing is sent anywhere.</p>
<nav class="tabs" role="tablist">
  <button type="button" role="tab" data-tab="identify" aria-selected="true">Identify cells</button>
  <button type="button" role="tab" data-tab="simulate" aria-selected="false">Simulate</button>
</nav>
<section id="tab-identify" class="tab">{identify_form}</section>
<section id="tab-simulate" class="tab" hidden>{simulate_form}</section>
</main></body></html>
"""


def _cell(value: Any, numeric: bool) -> str:
    if numeric:
        return h.number(value)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    return h.text(value)


def results_table(
    job_id: str, frame: Any, sort: str | None = None, descending: bool = False
) -> str:
    """The results, sortable by a click on a column head (sorted here, on the server)."""
    import pandas as pd

    view = frame.reset_index(drop=True)
    if sort is not None:
        view = view.sort_values(sort, ascending=not descending, kind="stable", na_position="last")
    cols = list(view.columns)
    numeric = [pd.api.types.is_numeric_dtype(view[c]) for c in cols]
    head = []
    for c in cols:
        flip = "desc" if c == sort and not descending else "asc"
        mark = (" ▼" if descending else " ▲") if c == sort else ""
        head.append(
            f'<th><button type="button" class="sort" data-column="{h.text(c)}" '
            f'hx-get="/identify/{job_id}/table?sort={_query(c)}&amp;order={flip}" '
            f'hx-target="#results-table" hx-swap="outerHTML">{h.text(c)}{mark}</button></th>'
        )
    rows = []
    for record in view.itertuples(index=False):
        cells = []
        for c, value, is_num in zip(cols, record, numeric, strict=True):
            cls = ["num"] if is_num else []
            if c == "status":
                cls.append(h.status_class(value))
            attr = f' class="{" ".join(cls)}"' if cls else ""
            cells.append(f'<td data-column="{h.text(c)}"{attr}>{_cell(value, is_num)}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<div id="results-table" class="scroll"><table class="results">'
        f"<thead><tr>{''.join(head)}</tr></thead><tbody>{''.join(rows)}</tbody></table></div>"
    )


def _query(value: str) -> str:
    from urllib.parse import quote

    return h.text(quote(value, safe=""))


def identify_result(job: Any, sections: list[str]) -> str:
    """The fragment after an identification: summary, downloads, table, charts."""
    counts = job.report.counts
    items = "".join(
        f'<li><span class="pill {h.status_class(k)}">{h.text(k)}</span> {int(v)}: '
        f"{h.text(STATUS_MEANING.get(k, ''))}</li>"
        for k, v in sorted(counts.items())
    )
    links = " ".join(
        f'<a class="download" id="download-{kind}" href="/download/{job.job_id}/{kind}" '
        f'download="{h.text(name)}">{h.text(label)}</a>'
        for kind, name, label in (
            ("csv", "results.csv", "results (CSV)"),
            ("xlsx", "results.xlsx", "results (Excel)"),
            ("html", "report.html", "the HTML report"),
        )
    )
    return (
        f'<div id="identify-summary" data-job="{job.job_id}">'
        f"<h2>{h.text(job.input_name)}: {job.report.n_rows} rows</h2>"
        f"<p>Master curve <code>{h.text(job.curve.table_id)}</code>. "
        "E_cell and its interval in Pa, diameters in µm, gel moduli in kPa.</p>"
        f"<ul class='counts'>{items}</ul><p>Download: {links}</p></div>"
        + results_table(job.job_id, job.frame)
        + '<div class="analysis">'
        + "\n".join(sections)
        + "</div>"
    )


_NUMBER_LABELS = (
    ("lambda_d", "lambda_d = Df/D0", "widening of the cell"),
    ("height", "cell height / D0", ""),
    ("contact_radius", "gel-cell contact radius / D0", ""),
    ("displacement", "piston travel / D0", ""),
    ("piston_force", "piston force / (E_gel D0)", "per unit depth (plane strain)"),
    ("piston_pressure", "piston pressure / E_gel", ""),
    ("volume_ratio", "cell volume / initial volume", ""),
    ("load_steps", "load steps", ""),
    ("newton_iterations", "Newton iterations", ""),
    ("wall_time_s", "solve time (s)", ""),
)


def simulation(run: Any) -> str:
    """The simulate fragment: progress while running (polled), then shape and numbers."""
    head = (
        f'<div id="simulation" data-job="{run.job_id}" data-state="{run.state}" '
        f'data-steps="{run.steps}">'
    )
    percent = round(100 * run.progress)
    if run.state == "running":
        note = f"<p class='note'>{h.text(run.message)}</p>" if run.message else ""
        return (
            f'<div id="simulation" data-job="{run.job_id}" data-state="running" '
            f'hx-get="/simulate/{run.job_id}" hx-trigger="load delay:400ms" hx-swap="outerHTML">'
            f"<p>Solving… {run.steps} load steps, {run.elapsed_s:.0f} s</p>"
            f'<progress max="100" value="{percent}">{percent} %</progress> {percent} %'
            f'<button type="button" id="cancel" hx-post="/simulate/{run.job_id}/cancel" '
            'hx-target="#simulation" hx-swap="outerHTML">Cancel</button>'
            f"{note}</div>"
        )
    parts = [head]
    if run.state == "cancelled":
        parts.append(f"<p class='error'>{h.text(run.message)}</p>")
    elif run.state == "failed":
        parts.append(error(run.message))
    else:
        parts.append(f"<p class='done'>Converged in {run.numbers['wall_time_s']:.1f} s.</p>")
    if run.numbers:
        plane = run.config.model.kinematics == "plane_strain"
        rows = "".join(
            f'<tr><td>{h.text(label)}</td><td class="num" data-key="{key}">'
            f"{h.number(run.numbers.get(key), 6)}</td><td>{h.text(note)}</td></tr>"
            for key, label, note in _NUMBER_LABELS
            if key != "piston_force" or plane
        )
        parts.append(f'<table class="numbers"><tbody>{rows}</tbody></table>')
        parts.append(
            "<p class='note'>Dimensionless: lengths in the initial cell diameter D0, stresses "
            "in the gel's Young's modulus E_gel.</p>"
        )
    if run.shape_png is not None and run.shape_png.exists():
        data = base64.b64encode(run.shape_png.read_bytes()).decode("ascii")
        parts.append(
            f'<figure><img id="shape" src="data:image/png;base64,{data}" '
            'alt="deformed cell and gel"><figcaption>Deformed cell and gel, mirrored about '
            "the axis, coloured by the displacement |u|/D0.</figcaption></figure>"
        )
    parts.append("</div>")
    return "".join(parts)
