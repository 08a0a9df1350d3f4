"""The HTML report of an identification: one self-contained page.

Sections: inputs (file names, SHA-256), assumptions (the master curve's
configuration), status summary, results table, charts (abacus with the cells,
population), comparison of conditions (with the mixed model where there are
replicates), adaptation check (two gels or more) and the provenance of every
number.
"""

from __future__ import annotations

import datetime as dt
import json
import math
import os
import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from confiner._errors import MeasurementTableError
from confiner._files import write_atomic
from confiner._version import __version__
from confiner.curves import MasterCurve
from confiner.report import _html as h
from confiner.report._html import Raw

_STATUS_HELP = {
    "ok": "identified; E_cell and its interval are given",
    "implausible": "computed, but an input is outside what a lab measures (units?): not compared",
    "extrapolated": "computed beyond the master curve, on request: not verified, not compared",
    "out_of_range": "lambda_d outside the master curve's valid region: no modulus (see note)",
    "invalid_input": "a value of the row is missing or impossible: nothing computed (see status)",
}


def _status_kind(status: pd.Series) -> pd.Series:
    return status.astype(str).str.split(":").str[0].str.strip()


def _find_curve(provenance: dict[str, Any], curve: MasterCurve | None) -> MasterCurve | None:
    if curve is not None:
        return curve
    table_id = provenance.get("table_id")
    if not table_id:
        return None
    from confiner.curves import shipped_curves

    return next((c for c in shipped_curves().values() if c.table_id == table_id), None)


def _png(draw: Callable[[Path], Any]) -> bytes:
    """Run a chart function that writes a PNG file and return the bytes."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "chart.png"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # out-of-table cells are reported per row
            draw(path)
        return path.read_bytes()


def _shipped_example_sha() -> str | None:
    from confiner.data import example_experiment
    from confiner.identify._batch import file_sha256

    try:
        return file_sha256(example_experiment())
    except OSError:
        return None


def _kv(rows: list[tuple[str, Any]]) -> str:
    return h.table(
        ["", ""],
        [(k, v if isinstance(v, Raw) else _plain(v)) for k, v in rows],
        css_class="kv",
        head=False,
    )


def _plain(value: Any) -> str:
    if value is None:
        return "not recorded"
    if isinstance(value, str):
        return value
    return json.dumps(value, ensure_ascii=False)


def _section_inputs(
    provenance: dict[str, Any],
    results_path: Path | None,
    curve: MasterCurve | None,
) -> list[str]:
    from confiner.identify._batch import file_sha256

    rows: list[tuple[str, Any]] = []
    if results_path is not None:
        rows.append(("results file", results_path.name))
        rows.append(("results SHA-256", Raw(f"<code>{h.text(file_sha256(results_path))}</code>")))
    rows.append(("measurement file", provenance.get("input_file")))
    sha = provenance.get("input_sha256")
    rows.append(("measurement SHA-256", Raw(f"<code>{h.text(sha)}</code>") if sha else None))
    rows.append(("master curve", provenance.get("table_id")))
    rows.append(("master curve content hash", provenance.get("table_content_hash")))
    if provenance.get("column_map"):
        rows.append(("column mapping", provenance.get("column_map")))
    if provenance.get("diameter_scale_um") not in (None, 1, 1.0):
        rows.append(("diameter scale (µm per unit)", provenance.get("diameter_scale_um")))
    out = ["<h2>Inputs</h2>", _kv(rows)]
    if curve is not None and provenance.get("table_content_hash") not in (
        None,
        curve.content_hash(),
    ):
        out.append(
            '<p class="banner">The master curve used for the charts below '
            f"(content hash {h.text(curve.content_hash())}) is not the one the results were "
            f"computed with ({h.text(provenance.get('table_content_hash'))}).</p>"
        )
    return out


def _section_assumptions(curve: MasterCurve | None, provenance: dict[str, Any]) -> list[str]:
    out = ["<h2>Assumptions</h2>"]
    recorded = provenance.get("curve_config")
    if curve is not None:
        meta: dict[str, Any] = curve.metadata
    elif isinstance(recorded, dict):
        # Neither shipped nor given, but the results file recorded the configuration.
        meta = {"table_id": provenance.get("table_id"), "config": recorded}
        out.append(
            '<p class="note">From the configuration recorded in the results\' provenance '
            "(the table itself is not available here).</p>"
        )
    else:
        out.append(
            "<p>The master curve "
            f"<code>{h.text(provenance.get('table_id', 'not recorded'))}</code> is neither "
            "shipped with this confiner nor given (<code>--curve</code>), so its "
            "configuration cannot be shown here.</p>"
        )
        return out
    cfg = meta.get("config", {})
    geo, cell, gel = cfg.get("geometry", {}), cfg.get("cell", {}), cfg.get("gel", {})
    load, model, mesh = cfg.get("load", {}), cfg.get("model", {}), cfg.get("mesh", {})
    fixed_travel = load.get("mode") == "displacement"
    if fixed_travel:
        load_text = (
            f"fixed piston travel of {load.get('displacement')} D0 (load.mode = displacement)"
        )
        pressure = "not used: the table is for a fixed piston travel"
    else:
        load_text = (
            f"piston pressure p / E_gel = {load.get('pressure_ratio')} (load.mode = pressure)"
        )
        pressure = f"p / E_gel = {load.get('pressure_ratio')}"
    valid = meta.get("valid_region", {})
    err = meta.get("interpolation_error", {})
    rows: list[tuple[str, Any]] = [
        ("master curve", meta.get("table_id")),
        ("kinematics", model.get("kinematics")),
        ("cell shape", geo.get("cell_shape")),
        ("cell base", geo.get("cell_base")),
        ("load", load_text),
        ("pressure_kpa column", pressure),
        ("Poisson ratio, cell / gel", f"{cell.get('nu')} / {gel.get('nu')}"),
        ("material", "compressible neo-Hooke, cell and gel"),
        ("formulation, cell / gel", f"{cell.get('formulation')} / {gel.get('formulation')}"),
        (
            "gel size (D0)",
            f"thickness {geo.get('gel_height')}, radius {geo.get('gel_radius')}",
        ),
        ("mesh", f"{mesh.get('preset')} (refinement {mesh.get('refinement')})"),
    ]
    if valid:
        rows.append(
            (
                "valid region",
                Raw(
                    f"E_cell/E_gel {h.number(valid.get('ratio_min'))} .. "
                    f"{h.number(valid.get('ratio_max'))}; lambda_d "
                    f"{h.number(valid.get('lambda_d_min'), 6)} .. "
                    f"{h.number(valid.get('lambda_d_max'), 6)}"
                ),
            )
        )
    if err:
        rel = 100 * float(err.get("ratio_rel_max", math.nan))
        rows.append(
            (
                "interpolation error (leave-one-out, upper estimate)",
                Raw(f"E_cell up to {h.number(rel, 2)} %"),
            )
        )
    if meta.get("confiner_version"):
        rows.append(
            (
                "built with",
                f"confiner {meta.get('confiner_version')}, commit {meta.get('git_commit')}, "
                f"{meta.get('created_utc')}",
            )
        )
    out.append(_kv(rows))
    out.append(
        '<p class="note">E_cell = E_gel x ratio(Df / D0): the model is scale-free, so one '
        "curve serves every cell size and gel. The interval of each cell propagates the "
        "diameter uncertainty (sigma_d_um) and the gel's (sigma_e_gel_rel) through the "
        "local slope of the curve.</p>"
    )
    return out


def _section_status(frame: pd.DataFrame) -> list[str]:
    kinds = _status_kind(frame["status"])
    counts = kinds.value_counts()
    rows = []
    classes = []
    for kind, n in counts.items():
        rows.append((kind, int(n), _STATUS_HELP.get(str(kind), "")))
        classes.append((h.status_class(kind), "", ""))
    return [
        "<h2>Summary of statuses</h2>",
        f"<p>{len(frame)} rows.</p>",
        h.table(
            ["status", "cells", "meaning"], rows, numeric=[False, True, False], classes=classes
        ),
    ]


def _section_results(frame: pd.DataFrame) -> list[str]:
    cols = list(frame.columns)
    numeric = [pd.api.types.is_numeric_dtype(frame[c]) for c in cols]
    rows, classes = [], []
    for _, row in frame.iterrows():
        cells: list[Any] = []
        cls: list[str] = []
        for c, is_num in zip(cols, numeric, strict=True):
            v = row[c]
            if is_num:
                cells.append(Raw(h.number(v)))
            else:
                cells.append("" if v is None or (isinstance(v, float) and math.isnan(v)) else v)
            cls.append(h.status_class(v) if c == "status" else "")
        rows.append(cells)
        classes.append(cls)
    return [
        "<h2>Results</h2>",
        '<p class="note">Every row of the results file, in its order; E_cell and its interval '
        "in Pa, diameters in µm, gel moduli in kPa.</p>",
        '<div class="scroll">'
        + h.table(cols, rows, numeric=numeric, classes=classes, css_class="results")
        + "</div>",
    ]


def _gels(frame: pd.DataFrame) -> list[float]:
    if "e_gel_kpa" not in frame.columns:
        return []
    g = pd.to_numeric(frame["e_gel_kpa"], errors="coerce").to_numpy(float)
    return sorted({float(v) for v in g[np.isfinite(g) & (g > 0)]})


def _section_charts(
    frame: pd.DataFrame, curve: MasterCurve | None, by: str, ok: pd.DataFrame
) -> list[str]:
    from confiner import charts

    out = ["<h2>Charts</h2>"]
    n_out = len(frame) - len(ok)
    left_out = f"{n_out} row(s) without a modulus are not drawn." if n_out else ""
    if not len(ok):
        out.append("<p>No cell has status ok: nothing to draw.</p>")
        return out
    if curve is not None:
        gels = _gels(ok) or list(charts.DEFAULT_GELS_KPA)
        png = _png(lambda p: charts.plot_abacus(curve, p, gels_kpa=gels, cells=frame))
        out.append(
            h.image(
                png,
                "abacus",
                "Abacus: lambda_d = Df/D0 against E_cell for the gels of this experiment "
                f"(lines: the master curve), the identified cells on it. {left_out}",
            )
        )
    else:
        out.append(
            "<p>No abacus: the master curve of these results is not known (see Assumptions).</p>"
        )
    png = _png(lambda p: charts.plot_population(frame, p, by=by))
    out.append(
        h.image(
            png,
            "population",
            f"E_cell of every identified cell with its interval, by {by}. {left_out}",
        )
    )
    return out


def _section_comparison(
    frame: pd.DataFrame,
    by: str,
    replicate: str | None,
    reference: str | None,
    confidence: float,
) -> tuple[list[str], Any]:
    from confiner import charts
    from confiner.identify import compare_groups

    out = ["<h2>Comparison of conditions</h2>"]
    try:
        cmp = compare_groups(
            frame, by=by, replicate=replicate, reference=reference, confidence=confidence
        )
    except MeasurementTableError as exc:
        out.append(f"<p>No comparison: {h.text(exc)}</p>")
        return out, None
    if len(cmp.groups) < 2:
        out.append(
            f"<p>Only one {h.text(by)} ({h.text(cmp.groups[0].group)}): nothing to compare.</p>"
        )
        return out, cmp
    level = f"{confidence:.0%}"
    out.append(
        f"<p>Cells with status ok only: {cmp.n_used} used; {h.text(cmp.excluded_text())}. "
        f"Reference: <b>{h.text(cmp.reference)}</b>. Intervals at {level}. Statistics on "
        "ln E_cell (moduli are log-normal): geometric means, their ratio (Welch), the "
        "Welch t-test, Hedges' g and the Mann-Whitney test"
        + (", p-values Holm-adjusted across groups" if cmp.holm else "")
        + ".</p>"
    )
    out.append(
        h.table(
            [by, "n", f"geometric mean (Pa) [{level}]", "median (Pa)", "log-SD"]
            + ([f"{cmp.mixed.replicate}s"] if cmp.mixed else []),
            [
                [
                    g.group,
                    g.n,
                    Raw(
                        f"{h.number(g.geometric_mean_pa)} "
                        f"{h.interval(g.geometric_mean_low_pa, g.geometric_mean_high_pa)}"
                    ),
                    Raw(h.number(g.median_pa)),
                    Raw(h.number(g.log_sd, 3)),
                ]
                + ([g.n_replicates] if cmp.mixed else [])
                for g in cmp.groups
            ],
            numeric=[False, True, True, True, True] + ([True] if cmp.mixed else []),
        )
    )
    suffix = " (Holm)" if cmp.holm else ""
    out.append(
        h.table(
            [
                "group / reference",
                f"ratio of geometric means [{level}]",
                f"Welch p{suffix}",
                f"Hedges' g [{level}]",
                f"Mann-Whitney p{suffix}",
            ],
            [
                [
                    f"{c.group} / {c.reference}",
                    Raw(f"{h.number(c.ratio, 3)} {h.interval(c.ratio_low, c.ratio_high, 3)}"),
                    Raw(h.p_value(c.p_welch_holm)),
                    Raw(_with_interval(c.hedges_g, c.hedges_g_low, c.hedges_g_high)),
                    Raw(h.p_value(c.p_mann_whitney_holm)),
                ]
                for c in cmp.contrasts
            ],
            numeric=[False, True, True, True, True],
        )
    )
    if cmp.mixed is not None:
        m = cmp.mixed
        out.append(f"<h3>Replicates: mixed model over {h.text(m.replicate)}</h3>")
        if m.contrasts:
            out.append(
                f"<p>{h.text(m.method)}; ln E_cell ~ {h.text(by)} + (1 | {h.text(m.replicate)}), "
                f"a {h.text(m.replicate)} counted within its {h.text(by)}. "
                f"t intervals and p-values on {h.number(m.df)} degrees of freedom "
                "(replicates minus groups)."
                + (
                    f" SD of the {h.text(m.replicate)} effect {h.number(m.replicate_sd, 3)}, "
                    f"of cells within a {h.text(m.replicate)} {h.number(m.residual_sd, 3)} "
                    "(ln E)."
                    if m.fitted
                    else ""
                )
                + "</p>"
            )
            out.append(
                h.table(
                    ["group / reference", f"ratio [{level}]", f"p{suffix}"],
                    [
                        [
                            f"{c.group} / {c.reference}",
                            Raw(
                                f"{h.number(c.ratio, 3)} {h.interval(c.ratio_low, c.ratio_high, 3)}"
                            ),
                            Raw(h.p_value(c.p_value_holm)),
                        ]
                        for c in m.contrasts
                    ],
                    numeric=[False, True, True],
                )
            )
        if m.note:
            out.append(f'<p class="note">{h.text(m.note)}</p>')
    png = _png(lambda p: charts.plot_comparison(frame, p, by=by, comparison=cmp))
    out.append(
        h.image(
            png,
            "comparison",
            f"E_cell by {by}: every cell (dots), geometric mean with its {level} interval "
            f"(diamonds). {cmp.excluded_text()}.",
        )
    )
    return out, cmp


def _with_interval(value: float, low: float, high: float, digits: int = 3) -> str:
    return f"{h.number(value, digits)} {h.interval(low, high, digits)}"


def _section_adaptation(ok: pd.DataFrame, by: str) -> list[str]:
    from confiner.identify import adaptation_check

    reports = adaptation_check(ok, by=by if by in ok.columns else None)
    rows = [
        [
            r.group,
            r.n_cells,
            r.n_gels,
            Raw(f"{h.number(r.e_cell_pa)} {h.interval(r.e_cell_low_pa, r.e_cell_high_pa)}"),
            Raw(f"{h.number(r.exponent, 3)} {h.interval(r.exponent_low, r.exponent_high, 3)}"),
            Raw(h.p_value(r.p_trend)),
            Raw(h.p_value(r.p_anova)),
            r.verdict,
        ]
        for r in reports
    ]
    return [
        "<h2>Adaptation check</h2>",
        "<p>Do the cells of one group give one E_cell on every gel? A fit of ln E_cell "
        "against ln E_gel: an exponent b of 0 means no dependence on the gel; b &gt; 0, cells "
        "stiffen on stiffer gels (or the model misses something that scales with the gel). "
        "95 % intervals.</p>",
        h.table(
            [
                "group",
                "cells",
                "gels",
                "single E_cell (Pa)",
                "b in E_cell ~ E_gel^b",
                "p (trend)",
                "p (ANOVA)",
                "verdict",
            ],
            rows,
            numeric=[False, True, True, True, True, True, True, False],
        ),
    ]


def _section_provenance(provenance: dict[str, Any], report_meta: dict[str, Any]) -> list[str]:
    numbers = [
        (
            "lambda_d, E_cell, interval (results file)",
            f"table {provenance.get('table_id', 'not recorded')} "
            f"(content {provenance.get('table_content_hash', 'not recorded')}, commit "
            f"{provenance.get('table_git_commit', 'not recorded')}); "
            f"{provenance.get('generator', 'generator not recorded')}; method "
            f"{provenance.get('method', 'not recorded')}, confidence "
            f"{provenance.get('confidence', 'not recorded')}"
            + (f", {provenance['n_samples']} samples" if provenance.get("n_samples") else "")
            + f"; created {provenance.get('created_utc', 'not recorded')}",
        ),
        (
            "comparison, mixed model, adaptation check, charts (this page)",
            f"confiner {report_meta['confiner_version']}, commit {report_meta['git_commit']}; "
            f"confidence {report_meta['confidence']}; created {report_meta['created_utc']}",
        ),
    ]
    out = [
        "<h2>Provenance</h2>",
        "<h3>Where each number comes from</h3>",
        h.table(["numbers", "computed by"], numbers),
        "<h3>The results file's provenance record</h3>",
    ]
    if provenance:
        out.append(_kv([(str(k), v) for k, v in provenance.items()]))
    else:
        out.append(
            "<p>None found (no sidecar <code>.provenance.json</code> beside the results "
            "file): the numbers above cannot be traced to a master curve.</p>"
        )
    return out


def analysis_sections(
    frame: pd.DataFrame,
    curve: MasterCurve | None,
    *,
    by: str = "group",
    replicate: str | None = None,
    reference: str | None = None,
    confidence: float = 0.95,
) -> list[str]:
    """The report's charts, comparison and adaptation sections as HTML fragments.

    The abacus with the cells and the population chart; the comparison of the
    ``by`` groups (where the column exists); the adaptation check (two gels or
    more among the ``ok`` cells). The web page shows the same fragments.

    Parameters
    ----------
    frame : pandas.DataFrame
        Identification results (``e_cell_pa`` in Pa, ``status``, the inputs).
    curve : MasterCurve or None
        The results' master curve (no abacus without it).
    by, replicate, reference, confidence
        As in :func:`build_report`.

    Returns
    -------
    list of str
        HTML fragments (images inline as PNG data), in page order.
    """
    frame = frame.reset_index(drop=True)
    ok = frame[_status_kind(frame["status"]) == "ok"]
    body = _section_charts(frame, curve, by, ok)
    if by in frame.columns:
        section, _ = _section_comparison(frame, by, replicate, reference, confidence)
        body += section
    if len(_gels(ok)) >= 2:
        body += _section_adaptation(ok, by)
    return body


def build_report(
    results_frame: pd.DataFrame,
    provenance: dict[str, Any],
    out_path: str | os.PathLike[str],
    curve: MasterCurve | None = None,
    *,
    results_path: str | os.PathLike[str] | None = None,
    by: str = "group",
    replicate: str | None = None,
    reference: str | None = None,
    confidence: float = 0.95,
    title: str | None = None,
) -> Path:
    """Write the self-contained HTML report of an identification.

    Parameters
    ----------
    results_frame : pandas.DataFrame
        Identification results (``confiner identify`` output: ``e_cell_pa``
        in Pa, ``status``, ``lambda_d``, the interval, the input columns).
    provenance : dict
        The results' provenance (the sidecar ``.provenance.json``).
    out_path : path
        The page (``.html``); written atomically, mode 0644.
    curve : MasterCurve, optional
        The master curve of the results; default: the shipped curve whose
        ``table_id`` the provenance names (no abacus if there is none).
    results_path : path, optional
        The results file, for its name and SHA-256 (never written).
    by : str
        Grouping column of the comparison and population chart.
    replicate, reference, confidence
        As in :func:`confiner.identify.compare_groups`.
    title : str, optional
        Page title (default: from the measurement file's name).

    Returns
    -------
    pathlib.Path
        The page written.

    Raises
    ------
    ValueError
        ``out_path`` is not an ``.html`` file or is the results file itself.
    MeasurementTableError
        The frame is not identification results.
    """
    out_path = Path(out_path)
    if out_path.suffix.lower() not in (".html", ".htm"):
        raise ValueError(f"{out_path}: the report is an HTML page; name it *.html")
    res_path = Path(results_path) if results_path is not None else None
    if res_path is not None and out_path.resolve() == res_path.resolve():
        raise ValueError(f"{out_path}: is the results file itself; choose another --out")
    missing = [c for c in ("e_cell_pa", "status") if c not in results_frame.columns]
    if missing:
        raise MeasurementTableError(f"not identification results: no {', '.join(missing)} column")
    frame = results_frame.reset_index(drop=True)
    curve = _find_curve(provenance, curve)
    from confiner._provenance import git_commit

    created = dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    meta = {
        "confiner_version": __version__,
        "git_commit": git_commit(),
        "confidence": confidence,
        "created_utc": created,
    }
    source = provenance.get("input_file") or (res_path.name if res_path else "results")
    title = title or f"confiner report: {source}"
    body = [
        f"<h1>{h.text(title)}</h1>",
        f'<p class="sub">confiner {h.text(__version__)}, {h.text(created)}</p>',
    ]
    example_sha = _shipped_example_sha()
    if example_sha and provenance.get("input_sha256") == example_sha:
        body.append(
            '<p class="banner"><b>Synthetic data.</b> These results come from the example '
            "experiment shipped with confiner, made by <code>studies/make_example_experiment.py"
            "</code> from known medians (control 800 Pa, blebbistatin 400 Pa) through the "
            "master curve, with measurement noise; no cell was measured.</p>"
        )
    body += _section_inputs(provenance, res_path, curve)
    body += _section_assumptions(curve, provenance)
    body += _section_status(frame)
    body += _section_results(frame)
    body += analysis_sections(
        frame, curve, by=by, replicate=replicate, reference=reference, confidence=confidence
    )
    body += _section_provenance(provenance, meta)
    return write_atomic(out_path, h.page(title, body))
