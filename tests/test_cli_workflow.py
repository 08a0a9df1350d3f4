"""The command line as an experimentalist meets it (issue 21's findings, CLI level).

Exit codes: 0 done, 1 no usable result, 2 usage or input error, 130 interrupted;
an ordinary mistake is one line on stderr, never a traceback.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import matplotlib
import pandas as pd
import pytest

from confiner.cli import main
from tests.identification._analytic import analytic_curve, lam


@pytest.fixture(scope="module")
def curve_file(tmp_path_factory):
    return analytic_curve(per_decade=12).save(tmp_path_factory.mktemp("c") / "curve.tsv")


def _table(path, rows):
    head = "cell_id,d0_um,df_um,e_gel_kpa,group\n"
    path.write_text(head + "".join(f"{','.join(map(str, r))}\n" for r in rows))
    return path


@pytest.fixture
def table(tmp_path):
    rows = [
        (f"c{i}", 15, round(15 * float(lam(r)), 4), g, grp)
        for i, (r, g, grp) in enumerate(
            [(0.2, 5, "ctrl"), (0.3, 15, "ctrl"), (0.1, 1, "drug"), (0.05, 5, "drug")]
        )
    ]
    return _table(tmp_path / "m.csv", [*rows, ("bad", 15, "x", 5, "drug")])


def _err(capsys):
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err


def _usage_error(capsys, argv, needle):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert needle in _err(capsys)


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (
            [
                "identify",
                "--d0-um",
                "15",
                "--df-um",
                "18",
                "--e-gel-kpa",
                "5",
                "--exact",
                "--lambda-tol",
                "-1",
            ],
            "must be > 0",
        ),
        (
            [
                "identify",
                "--d0-um",
                "15",
                "--df-um",
                "18",
                "--e-gel-kpa",
                "5",
                "--method",
                "monte_carlo",
                "--samples",
                "-5",
            ],
            "must be >= 1",
        ),
        (
            [
                "identify",
                "--d0-um",
                "15",
                "--df-um",
                "18",
                "--e-gel-kpa",
                "5",
                "--confidence",
                "95",
            ],
            "give 0.95",
        ),
        (["identify", "m.csv", "--diameter-scale", "0"], "must be > 0"),
        (["identify", "--d0-um", "-15", "--df-um", "18", "--e-gel-kpa", "5"], "must be > 0"),
        (["curve", "build", "--out", "x.tsv", "--ratios", "-1"], "must be > 0"),
        (["adaptation", "r.csv", "--alpha", "5"], "between 0 and 1"),
        (["adaptation", "r.csv", "--alpha", "0.9"], "at most 0.5"),
    ],
)
def test_out_of_range_options_are_refused(capsys, argv, needle):
    _usage_error(capsys, argv, needle)


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--exact"], "--exact works on one cell"),
        (["--d0-um", "15"], "give a table or one cell, not both"),
        (["--sheet", "cells"], "--sheet applies to Excel files only"),
        (["--samples", "100"], "--samples applies to --method monte_carlo only"),
        (["--lambda-tol", "1e-3"], "--lambda-tol applies to --exact only"),
    ],
)
def test_options_that_would_be_ignored_are_refused(table, curve_file, capsys, extra, needle):
    assert main(["identify", str(table), "--curve", str(curve_file), *extra]) == 2
    assert needle in _err(capsys)


def test_table_options_without_a_table_are_refused(curve_file, capsys):
    argv = ["identify", "--d0-um", "15", "--df-um", "18", "--e-gel-kpa", "5", "--sheet", "1"]
    assert main([*argv, "--curve", str(curve_file)]) == 2
    assert "apply to a table" in _err(capsys)


def test_batch_with_bad_rows_exits_0_and_lists_them(table, curve_file, tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main(["identify", str(table), "--curve", str(curve_file), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "row 5, cell bad: invalid_input: df_um missing or not a number" in captured.err
    assert f"wrote {out}" in captured.out
    assert pd.read_csv(out).shape[0] == 5


def test_all_invalid_exits_1_and_keeps_earlier_results(tmp_path, curve_file, capsys):
    src = _table(tmp_path / "m.csv", [("a", 15, "abc", 5, "x"), ("b", -3, 18, 5, "x")])
    out = tmp_path / "r.csv"
    out.write_text("good results\n")
    argv = ["identify", str(src), "--curve", str(curve_file), "--out", str(out), "--force"]
    assert main(argv) == 1
    assert "no row could be identified; nothing written" in _err(capsys)
    assert out.read_text() == "good results\n"


def test_out_equal_to_input_or_existing_is_refused(table, curve_file, tmp_path, capsys):
    before = table.read_bytes()
    argv = ["identify", str(table), "--curve", str(curve_file), "--out"]
    assert main([*argv, str(table), "--force"]) == 2
    assert "also the input" in _err(capsys)
    assert table.read_bytes() == before
    out = tmp_path / "r.csv"
    out.write_text("x\n")
    assert main([*argv, str(out)]) == 2
    assert "exists; use --force" in _err(capsys)
    assert main([*argv, str(tmp_path)]) == 2
    assert "is a folder" in _err(capsys)
    assert main([*argv, str(tmp_path / "r.json")]) == 2
    assert "must end in" in _err(capsys)


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_folder_is_a_clear_error(table, curve_file, tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    argv = ["identify", str(table), "--curve", str(curve_file), "--out", str(ro / "r.csv")]
    assert main(argv) == 2
    assert "no permission" in _err(capsys)


def test_out_for_one_cell_is_written(curve_file, tmp_path, capsys):
    out = tmp_path / "one.csv"
    argv = ["identify", "--d0-um", "15", "--df-um", str(15 * float(lam(0.2))), "--e-gel-kpa"]
    assert main([*argv, "5", "--curve", str(curve_file), "--out", str(out)]) == 0
    frame = pd.read_csv(out)
    assert frame["status"][0] == "ok" and frame["e_cell_pa"][0] == pytest.approx(1000, rel=3e-3)


def test_single_cell_exit_codes(curve_file, capsys):
    base = ["identify", "--d0-um", "15", "--curve", str(curve_file)]
    assert main([*base, "--e-gel-kpa", "5", "--df-um", "14"]) == 1  # shrank: no modulus
    assert "out_of_range" in _err(capsys)
    assert main([*base, "--e-gel-kpa", "5000", "--df-um", "18"]) == 0  # a number, flagged
    assert "status implausible" in _err(capsys)


def test_ctrl_c_is_one_line_and_exit_130(table, curve_file, monkeypatch, capsys):
    import confiner.identify._batch as batch

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(batch, "identify_frame", interrupted)
    assert main(["identify", str(table), "--curve", str(curve_file)]) == 130
    err = _err(capsys)
    assert err.count("\n") == 1 and "interrupted" in err


def test_missing_results_and_binary_files(tmp_path, curve_file, capsys):
    missing = tmp_path / "none.csv"
    assert (
        main(
            [
                "chart",
                "abacus",
                "--results",
                str(missing),
                "--out",
                str(tmp_path / "a.png"),
                "--curve",
                str(curve_file),
            ]
        )
        == 2
    )
    assert "no such file" in _err(capsys)
    assert (
        main(
            [
                "chart",
                "abacus",
                "--curve",
                str(tmp_path / "c.tsv"),
                "--out",
                str(tmp_path / "a.png"),
            ]
        )
        == 2
    )
    assert "c.tsv" in _err(capsys)
    binary = tmp_path / "r.csv"
    binary.write_bytes(bytes(range(256)))
    assert main(["adaptation", str(binary)]) == 2
    assert "binary" in _err(capsys)


def test_chart_output_type_and_by_column(table, curve_file, tmp_path, capsys):
    res = tmp_path / "r.csv"
    assert main(["identify", str(table), "--curve", str(curve_file), "--out", str(res)]) == 0
    capsys.readouterr()
    argv = ["chart", "population", "--results", str(res), "--out"]
    assert main([*argv, str(tmp_path / "p.txt")]) == 2
    assert "must end in .png, .svg, .pdf" in _err(capsys)
    assert main([*argv, str(tmp_path / "p.png"), "--by", "dish"]) == 2
    assert "no such column" in _err(capsys)
    assert main(["adaptation", str(res), "--by", "dish"]) == 2
    assert "no such column" in _err(capsys)


def _svg_text(path):
    return path.read_text()


def test_population_chart_natural_order_labels_and_left_out(table, curve_file, tmp_path, capsys):
    res = tmp_path / "r.csv"
    main(["identify", str(table), "--curve", str(curve_file), "--out", str(res)])
    svg = tmp_path / "p.svg"
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        argv = ["chart", "population", "--results", str(res), "--by", "e_gel_kpa"]
        assert main([*argv, "--out", str(svg)]) == 0
    text = _svg_text(svg)
    assert text.index(">1<") < text.index(">5<") < text.index(">15<")  # not "1, 15, 5"
    assert "e_gel_kpa" in text  # the x label
    assert "not shown: 1 invalid_input" in text
    assert "95% interval" in text


def test_abacus_follows_the_data(table, curve_file, tmp_path, capsys):
    res = tmp_path / "r.csv"
    main(["identify", str(table), "--curve", str(curve_file), "--out", str(res)])
    svg = tmp_path / "a.svg"
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        argv = ["chart", "abacus", "--results", str(res), "--curve", str(curve_file)]
        assert main([*argv, "--out", str(svg)]) == 0
    text = _svg_text(svg)
    for gel in ("1", "5", "15"):
        assert f"cells on {gel} kPa" in text and f"E_gel {gel} kPa" in text
    assert "E_gel 30 kPa" not in text  # the seed's default gels are not drawn over the data
    assert "attached hemisphere, bonded base, axisymmetric" in text  # not the table id
    assert "10^{6}" not in text and "10^{7}" not in text


def test_gel_sweep_has_a_legend(curve_file, tmp_path, capsys):
    svg = tmp_path / "g.svg"
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        argv = ["chart", "gel-sweep", "--e-cell-pa", "1000", "--curve", str(curve_file)]
        assert main([*argv, "--out", str(svg), "--gels-kpa", "1,5,10"]) == 0
    assert "gels 1, 5, 10 kPa" in _svg_text(svg)


def test_help_shows_defaults_and_exit_codes(capsys):
    with pytest.raises(SystemExit):
        main(["identify", "--help"])
    out = capsys.readouterr().out
    assert "(default: 0.95)" in out and "(default: delta)" in out
    assert "exit codes" in out


def test_config_template_and_check(tmp_path, capsys):
    assert main(["config", "template"]) == 0
    text = capsys.readouterr().out
    assert "modulus_ratio" in text and "# " in text
    tomllib.loads(text)
    good = tmp_path / "c.toml"
    good.write_text("[cell]\nmodulus_ratio = 0.3\n")
    assert main(["config", "check", str(good)]) == 0
    assert "cell.modulus_ratio = 0.3 (default None)" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text("[cell]\nnu = 0.7\n")
    assert main(["config", "check", str(bad)]) == 2
    assert "cell.nu = 0.7 is outside the allowed range" in _err(capsys)


def test_every_config_key_is_described():
    from confiner.config._schema import _SECTIONS
    from confiner.config._template import KEY_NOTES

    keys = {f"{s}.{name}" for s, cls in _SECTIONS.items() for name in cls.__dataclass_fields__}
    assert keys == set(KEY_NOTES)


def test_help_imports_no_heavy_module():
    code = (
        "import sys, contextlib, io\n"
        "from confiner.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['identify', '--d0-um', '15', '--df-um', '18', '--e-gel-kpa', '5'])\n"
        "print(','.join(m for m in ('numpy', 'scipy', 'pandas', 'numba', 'matplotlib')"
        " if m in sys.modules))\n"
        "import confiner.cli._main\n"
    )
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert loaded == "numpy"  # a single look-up needs numpy only
    help_code = (
        "import sys, contextlib, io\n"
        "from confiner.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n        main(['--help'])\n    except SystemExit:\n        pass\n"
        "print(','.join(m for m in ('numpy', 'pandas') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", help_code], capture_output=True, text=True)
    assert out.stdout.strip() == ""


def test_json_summary_reports_renamed_columns(tmp_path, curve_file, capsys):
    src = tmp_path / "m.csv"
    src.write_text(f"d0_um,df_um,e_gel_kpa,status\n15,{15 * float(lam(0.2))},5,alive\n")
    assert main(["identify", str(src), "--curve", str(curve_file), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["renamed_input_columns"] == {"status": "input_status"}


def test_verbose_and_log_file(table, curve_file, tmp_path, capsys):
    log = tmp_path / "run.log"
    argv = ["identify", str(table), "--curve", str(curve_file), "--log-file", str(log)]
    assert main(argv) == 0
    assert "cells identified" not in _err(capsys)  # default: warnings only on screen
    text = log.read_text()
    assert "separator ','" in text and "5 cells identified" in text
    assert main(["identify", str(table), "--curve", str(curve_file), "-v"]) == 0
    assert "5 cells identified" in _err(capsys)
    assert main(["identify", str(table), "--curve", str(curve_file), "-q"]) == 0
    assert _err(capsys) == ""  # --quiet: not even the list of bad rows


def test_unwritable_place_is_one_line_even_as_root(table, curve_file, capsys):
    # /sys is a read-only file system: the write itself fails, and says so.
    argv = ["identify", str(table), "--curve", str(curve_file), "--out", "/sys/confiner-r.csv"]
    assert main(argv) == 2
    assert "cannot write /sys/confiner-r.csv" in _err(capsys)


def test_large_monte_carlo_batch_shows_progress(monkeypatch, capsys):
    from confiner.identify import identify_cells

    monkeypatch.setenv("CONFINER_PROGRESS", "1")
    curve = analytic_curve(per_decade=12)
    n = 60  # 2e6 samples per chunk / 1e5 samples: 20 cells a chunk, 3 chunks
    ident = identify_cells(
        [15.0] * n,
        [18.0] * n,
        [5.0] * n,
        sigma_d_um=0.2,
        curve=curve,
        method="monte_carlo",
        n_samples=100_000,
    )
    assert (ident.status == "ok").all()
    err = capsys.readouterr().err
    assert "Monte Carlo" in err and "60/60" in err


def test_example_experiment_is_written_and_identified(tmp_path, capsys):
    out = tmp_path / "example.csv"
    assert main(["example", "--out", str(out)]) == 0
    assert "SYNTHETIC" in capsys.readouterr().out
    assert main(["example", "--out", str(out)]) == 2  # exists: --force to replace
    res = tmp_path / "r.csv"
    assert main(["identify", str(out), "--out", str(res)]) == 0
    frame = pd.read_csv(res)
    assert len(frame) == 36 and (frame["status"] == "ok").sum() == 35


def test_a_file_that_is_not_a_curve_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.tsv"
    bad.write_text("garbage\n1,2\n")
    argv = ["identify", "--d0-um", "15", "--df-um", "18", "--e-gel-kpa", "5", "--curve"]
    assert main([*argv, str(bad)]) == 2
    assert "not a master curve of `confiner curve build`" in _err(capsys)
    assert main([*argv, str(tmp_path / "none.tsv")]) == 2
    assert "no such file" in _err(capsys)


def test_a_pressure_column_on_a_travel_curve_is_said_to_be_unused(tmp_path, capsys) -> None:
    """A pressure_kpa column is kept but does not enter a fixed-travel master curve's
    look-up (given with --curve): the run says so (the provenance too), never silently."""
    from confiner.data import curves as shipped

    table = tmp_path / "p.csv"
    table.write_text("cell_id,d0_um,df_um,e_gel_kpa,pressure_kpa\nc1,15,18,5,0.5\n")
    out = tmp_path / "out.csv"
    curve = Path(shipped.__file__).parent / "axisymmetric-bonded-hemisphere-d0.5.tsv"
    assert main(["identify", str(table), "--out", str(out), "--curve", str(curve)]) == 0
    err = capsys.readouterr().err
    assert "pressure_kpa column is carried through, not used" in err and "--surface" in err
    assert "pressure_kpa" in pd.read_csv(out).columns


def test_a_pressure_column_picks_the_shipped_surface(tmp_path, capsys) -> None:
    """Without --curve/--surface a pressure_kpa column (or --pressure-kpa) is used: the
    shipped master surface over P/E_gel of the laterally infinite gel identifies the cells."""
    table = tmp_path / "p.csv"
    table.write_text("cell_id,d0_um,df_um,e_gel_kpa,pressure_kpa\nc1,15,19.77,5,0.5\n")
    out = tmp_path / "out.csv"
    assert main(["identify", str(table), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "carried through" not in captured.err + captured.out
    assert "master surface axisymmetric-bonded-hemisphere-pressure_ratio" in captured.out
    row = pd.read_csv(out).iloc[0]
    assert row["status"] == "ok" and 1400 < row["e_cell_pa"] < 1700
    argv = ["identify", "--d0-um", "15", "--df-um", "19.77", "--e-gel-kpa", "5"]
    assert main([*argv, "--pressure-kpa", "0.5", "--json"]) == 0
    single = json.loads(capsys.readouterr().out)
    assert single["e_cell_pa"] == pytest.approx(row["e_cell_pa"], rel=1e-5)
