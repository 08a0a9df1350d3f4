"""Identification from a web form: the fields are ``confiner identify``'s options.

A form field is named as the command's long option without the dashes
(``e_gel_kpa`` for ``--e-gel-kpa``, ``set`` for ``--set``, repeatable ones may be
given several times); an uploaded ``file`` is the measurement table and an
uploaded ``curve`` a master curve (``--curve``). The fields become an argument list
parsed by the command's own parser, checked by its own rules and run through
:func:`confiner.identify.identify_file` with the same keyword arguments, so the
page, the HTTP API and the command line give the same table.
"""

from __future__ import annotations

import argparse
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from confiner._errors import UsageError

TABLE_SUFFIXES = (".csv", ".tsv", ".txt", ".tab", ".xlsx", ".xlsm")
"""Measurement files accepted as uploads (a Fiji Results export is .csv or .txt)."""

NOT_FIELDS = frozenset(
    {"out", "force", "json", "config", "curve", "exact", "lambda_tol", "d0_um", "df_um", "help"}
)
"""Options of ``confiner identify`` with no form field: files on the server, one-cell
modes and output control (the server chooses its own files)."""

_TRUE, _FALSE = ("true", "1", "on", "yes"), ("false", "0", "off", "no", "")


class NoResultError(Exception):
    """The table was read but no row could be identified (the CLI's exit code 1)."""


class _Parser(argparse.ArgumentParser):
    """The command's parser, raising :class:`UsageError` instead of exiting."""

    def error(self, message: str) -> Any:
        raise UsageError(message)

    def exit(self, status: int = 0, message: str | None = None) -> Any:
        raise UsageError((message or "").strip() or "unexpected option")


def identify_parser() -> argparse.ArgumentParser:
    """``confiner identify``'s parser, registered by the command's own module."""
    from confiner.cli import _identify

    root = _Parser(prog="confiner", add_help=False)
    sub = root.add_subparsers(dest="command", parser_class=_Parser)
    _identify.add_parser(sub)
    parser: argparse.ArgumentParser = sub.choices["identify"]
    return parser


def _field_options(parser: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    out: dict[str, argparse.Action] = {}
    for action in parser._actions:
        for option in action.option_strings:
            if option.startswith("--"):
                name = option[2:].replace("-", "_")
                if name not in NOT_FIELDS and action.dest not in NOT_FIELDS:
                    out[name] = action
    return out


def form_arguments(fields: Iterable[tuple[str, str]]) -> list[str]:
    """The command-line options for form fields (text values only).

    Parameters
    ----------
    fields : iterable of (name, value)
        Form fields other than the uploads; an empty value means "not given".

    Raises
    ------
    UsageError
        An unknown field, or a yes/no field with another value.

    Examples
    --------
    >>> form_arguments([("e_gel_kpa", "5"), ("extrapolate", "on"), ("set", "cell.nu=0.45")])
    ['--e-gel-kpa', '5', '--extrapolate', '--set', 'cell.nu=0.45']
    """
    known = _field_options(identify_parser())
    argv: list[str] = []
    for name, value in fields:
        action = known.get(name)
        if action is None:
            raise UsageError(
                f"unknown field {name!r}; the fields are the options of `confiner identify`: "
                f"{', '.join(sorted(known))}"
            )
        option = "--" + name.replace("_", "-")
        text = value.strip()
        if action.nargs == 0:
            if text.lower() not in _TRUE + _FALSE:
                raise UsageError(f"{name} is yes or no (true/false), got {value!r}")
            if text.lower() in _TRUE:
                argv.append(option)
        elif text:
            argv += [option, text]
    return argv


@dataclass
class Identification:
    """One identified upload: the results and where its files are.

    Attributes
    ----------
    job_id : str
        The id downloads name it by.
    folder : pathlib.Path
        Its temporary folder (the uploaded copy, ``results.csv``, ...).
    input_name : str
        The uploaded file's name (made safe).
    frame : pandas.DataFrame
        The results (as in ``results.csv``).
    report : BatchReport
        Rows and status counts.
    curve : MasterCurve
        The master curve used.
    """

    job_id: str
    folder: Path
    input_name: str
    frame: Any
    report: Any
    curve: Any
    files: dict[str, Path] = field(default_factory=dict)

    @property
    def provenance(self) -> dict[str, Any]:
        """The results' provenance (the CLI's sidecar file)."""
        return dict(self.report.provenance)


def identify_upload(
    job_id: str,
    folder: Path,
    table: Path,
    fields: Iterable[tuple[str, str]],
    curve_file: Path | None = None,
) -> Identification:
    """Identify an uploaded table with form options; writes ``folder/results.csv``.

    Parameters
    ----------
    job_id : str
        The job's id.
    folder : pathlib.Path
        The job's folder (holds ``table``).
    table : pathlib.Path
        The uploaded measurement table (a copy in ``folder``).
    fields : iterable of (name, value)
        Form fields named as the command's options (see :func:`form_arguments`).
    curve_file : pathlib.Path, optional
        An uploaded master curve.

    Raises
    ------
    UsageError, MeasurementTableError, ConfigError, LookupError
        The options or the table cannot be used (the CLI's exit code 2).
    NoResultError
        No row could be identified (the CLI's exit code 1).
    """
    from confiner.cli._identify import check_combinations, table_options
    from confiner.identify import identify_file

    argv = [str(table), *form_arguments(fields)]
    if curve_file is not None:
        from confiner.curves import MasterCurve

        try:  # read once here: an unreadable curve is the user's file, said as such
            MasterCurve.load(curve_file)
        except (ValueError, KeyError, UnicodeError) as exc:
            raise UsageError(f"not a master curve from `confiner curve build`: {exc}") from None
        argv += ["--curve", str(curve_file)]
    args = identify_parser().parse_args(argv)
    check_combinations(args)
    options = table_options(args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # per-row statuses say it all, as in the CLI
        frame, report = identify_file(table, folder / "results.csv", **options)
    if report.n_computed == 0:
        raise NoResultError(
            f"no row of {table.name} could be identified ({_counts(report.counts)}); "
            "see the status column of each row"
        )
    job = Identification(job_id, folder, table.name, frame, report, options["curve"])
    job.files["csv"] = folder / "results.csv"
    return job


def _counts(counts: dict[str, int]) -> str:
    return ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))


def results_file(job: Identification, kind: str) -> Path:
    """The job's ``csv``, ``xlsx`` or ``html`` (report) file, written on first request.

    Raises
    ------
    KeyError
        ``kind`` is not one of the three.
    """
    if kind in job.files:
        return job.files[kind]
    if kind == "xlsx":
        from confiner.identify import write_results

        path = write_results(job.frame, job.folder / "results.xlsx", job.provenance)
    elif kind == "html":
        from confiner.report import build_report

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # statistics on small groups warn; the page says it
            path = build_report(
                job.frame,
                job.provenance,
                job.folder / "report.html",
                job.curve,
                results_path=job.files["csv"],
            )
    else:
        raise KeyError(kind)
    job.files[kind] = path
    return path
