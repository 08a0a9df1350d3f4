"""The page in a real browser: headless Chromium (Debian's packages) driven by Selenium.

Upload the example experiment, wait for the results, check the values shown against
the CLI's, sort, download the CSV and compare it, save screenshots; run a small
simulation. With ``CONFINER_SCREENSHOTS=docs/img`` the screenshots of
docs/browser.md are written there (``make screenshots``).
"""

from __future__ import annotations

import io
import os
import shutil
import time
from pathlib import Path

import pandas as pd
import pytest

pytest.importorskip("selenium", reason="the browser tests need selenium (confiner[dev])")

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
DRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
if not (os.path.exists(CHROMIUM) and os.path.exists(DRIVER)):
    pytest.skip(
        "headless Chromium is not installed (Debian packages chromium and chromium-driver; "
        "`make browser` installs them as root): browser tests skipped",
        allow_module_level=True,
    )

from selenium import webdriver  # noqa: E402
from selenium.common.exceptions import StaleElementReferenceException  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import Select, WebDriverWait  # noqa: E402

FLAGS = (
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-dev-shm-usage",
    "--window-size=1200,900",
)


@pytest.fixture(scope="module")
def downloads(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("downloads")


@pytest.fixture(scope="module")
def browser(downloads):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_experimental_option(
        "prefs",
        {"download.default_directory": str(downloads), "download.prompt_for_download": False},
    )
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    driver.execute_cdp_cmd(
        "Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": str(downloads)}
    )
    yield driver
    driver.quit()


def _screenshot(driver, name: str, tmp_path: Path) -> Path:
    folder = Path(os.environ.get("CONFINER_SCREENSHOTS") or tmp_path)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    assert driver.save_screenshot(str(path))
    assert path.stat().st_size > 10_000 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return path


def _column(driver, name: str) -> list[str]:
    cells = driver.find_elements(By.CSS_SELECTOR, f'#results-table td[data-column="{name}"]')
    return [c.text for c in cells]


def test_identify_in_the_page(browser, server, measurements, cli_results, downloads, tmp_path):
    cli = pd.read_csv(io.BytesIO(cli_results), dtype={"cell_id": str})
    browser.get(server.url)
    assert browser.title == "confiner"
    browser.find_element(By.NAME, "file").send_keys(str(measurements))
    browser.find_element(By.CSS_SELECTOR, "#identify-form button[type=submit]").click()
    wait = WebDriverWait(browser, 90, ignored_exceptions=(StaleElementReferenceException,))
    wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "#results-table td"))
    ids = _column(browser, "cell_id")
    shown = _column(browser, "e_cell_pa")
    statuses = browser.find_elements(By.CSS_SELECTOR, '#results-table td[data-column="status"]')
    assert ids == list(cli["cell_id"])
    for cell_id, text, status, (_, row) in zip(ids, shown, statuses, cli.iterrows(), strict=True):
        assert status.text == row["status"]
        if row["status"] == "ok":
            # the page shows 4 significant digits: within half a unit of the 4th
            assert float(text) == pytest.approx(row["e_cell_pa"], rel=5e-4), cell_id
            assert "ok" in status.get_attribute("class").split()
        else:
            assert text == "" and "bad" in status.get_attribute("class").split()
    assert browser.find_elements(By.CSS_SELECTOR, 'img[alt="abacus"]')
    assert browser.find_elements(By.CSS_SELECTOR, 'img[alt="population"]')
    browser.execute_script("document.getElementById('identify-summary').scrollIntoView()")
    _screenshot(browser, "browser-identify.png", tmp_path)
    browser.execute_script("document.querySelector('img[alt=abacus]').scrollIntoView()")
    _screenshot(browser, "browser-charts.png", tmp_path)

    # sort by E_cell with a click on its head
    head = browser.find_element(By.CSS_SELECTOR, 'button.sort[data-column="e_cell_pa"]')
    head.click()
    # the table is replaced by the sorted one: look it up afresh (the old one goes stale)
    wait.until(
        lambda d: d.find_elements(By.XPATH, '//button[@data-column="e_cell_pa"][contains(., "▲")]')
    )
    values = [float(v) for v in _column(browser, "e_cell_pa") if v]
    assert values == sorted(values) and len(values) == (cli["status"] == "ok").sum()

    # download the results: the same bytes as the CLI's file
    browser.find_element(By.ID, "download-csv").click()
    target = downloads / "results.csv"
    deadline = time.monotonic() + 30
    while not target.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert target.read_bytes() == cli_results

    # an unusable file: the reason in words, in the page
    bad = tmp_path / "notes.csv"
    bad.write_text("name,size\na,1\n")
    browser.find_element(By.NAME, "file").send_keys(str(bad))
    browser.find_element(By.CSS_SELECTOR, "#identify-form button[type=submit]").click()
    error = wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "#identify-result .error"))
    assert "required column(s) d0_um, df_um, e_gel_kpa missing" in error[0].text
    assert "Traceback" not in browser.page_source


def test_simulate_in_the_page(browser, server, cheap_solve, tmp_path):
    browser.get(server.url)
    browser.find_element(By.CSS_SELECTOR, 'nav.tabs button[data-tab="simulate"]').click()
    form = browser.find_element(By.ID, "simulate-form")
    assert form.is_displayed()
    for name, value in (("modulus_ratio", "0.5"), ("displacement", "0.05")):
        field = form.find_element(By.NAME, name)
        field.clear()
        field.send_keys(value)
    Select(form.find_element(By.NAME, "mesh_preset")).select_by_value("coarse")
    form.find_element(By.CSS_SELECTOR, "button[type=submit]").click()
    # the progress bar while it solves (~1.5 s), then the result; the fragment is replaced
    # at every poll, so elements are looked up afresh each time
    running = WebDriverWait(browser, 30, poll_frequency=0.05).until(
        lambda d: d.find_elements(By.CSS_SELECTOR, '#simulation[data-state="running"] progress')
    )
    assert running
    finished = WebDriverWait(browser, 120, poll_frequency=0.2).until(
        lambda d: d.find_elements(By.CSS_SELECTOR, '#simulation:not([data-state="running"])')
    )
    assert finished[0].get_attribute("data-state") == "done"
    shown = browser.find_element(By.CSS_SELECTOR, 'td[data-key="lambda_d"]').text
    # 6 significant digits shown: half a unit of the 6th
    assert float(shown) == pytest.approx(cheap_solve.lambda_d, abs=5e-6)
    assert browser.find_element(By.ID, "shape").is_displayed()
    browser.execute_script("document.getElementById('simulation').scrollIntoView()")
    _screenshot(browser, "browser-simulate.png", tmp_path)
