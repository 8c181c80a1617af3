"""What scripts/dashboard_browser_test.py and scripts/dashboard_running_shot.py share: the
pass/fail tally, requests to the service from Python, the headless Chromium driver, full-page
screenshots, waits, typing, and comparing the numbers a page shows with the API's.
"""

import json
import math
import os
import tempfile
import time
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.support.ui import WebDriverWait


PASSED, FAILED = [], []


def ok(name):
    PASSED.append(name)
    print(f"  ok    {name}", flush=True)


def fail(name, why):
    FAILED.append(name)
    print(f"  FAIL  {name}: {why}", flush=True)


def check(name, condition, why=""):
    (ok(name) if condition else fail(name, why or "condition false"))
    return condition


def api(base, path, method="GET", body=None, token=None, accept="application/json"):
    """(status, parsed JSON or text) of a request to the service, from Python."""
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method)
    req.add_header("Accept", accept)
    if data is not None:
        req.add_header("Content-Type", "application/json")
    if token:
        req.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(req, timeout=20) as r:
            text = r.read().decode()
            status = r.status
    except urllib.error.HTTPError as e:
        text = e.read().decode()
        status = e.code
    try:
        return status, json.loads(text)
    except ValueError:
        return status, text


def driver_for(screens):
    options = webdriver.ChromeOptions()
    for flag in ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage", "--window-size=1400,1000", "--hide-scrollbars",
                 f"--user-data-dir={tempfile.mkdtemp(prefix='chrome-', dir=screens)}"]:
        options.add_argument(flag)
    options.binary_location = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver"))
    return webdriver.Chrome(service=service, options=options)


def shot(driver, screens, name, full=True):
    """A screenshot of the whole page (the window grown to the document's height)."""
    if full:
        height, chrome = driver.execute_script(
            "return [Math.ceil(document.documentElement.scrollHeight), window.outerHeight - window.innerHeight]")
        driver.set_window_size(1400, min(max(height, 760), 5000) + chrome)
        time.sleep(0.6)  # the canvases redraw on resize
    path = os.path.join(screens, name)
    driver.save_screenshot(path)
    driver.set_window_size(1400, 1000)
    print(f"  shot  {path}", flush=True)


def wait(driver, timeout, what, predicate):
    try:
        return WebDriverWait(driver, timeout, poll_frequency=0.25).until(lambda d: predicate(d))
    except TimeoutException:
        raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def set_input(driver, element, text):
    """Replaces an input's text and fires the input event as typing would."""
    element.clear()
    element.send_keys(text)


DISTINCT_COLOURS_JS = """
const c = arguments[0];
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
const seen = new Set();
for (let k = 0; k < d.length; k += 4) seen.add((d[k] << 16) | (d[k + 1] << 8) | d[k + 2]);
return seen.size;
"""


def same_number(shown, expected):
    if expected is None:
        return shown in ("null", "—")
    try:
        got = float(shown.replace("−", "-"))
    except ValueError:
        return False
    return math.isclose(got, float(expected), rel_tol=1e-9, abs_tol=1e-300)


def close_number(text, expected, rel=6e-4):
    """Displayed text (4 significant digits) against the API's number."""
    if expected is None:
        return text.strip() == "—"
    try:
        got = float(text.replace("−", "-").replace("—", "nan"))
    except ValueError:
        return False
    return math.isclose(got, expected, rel_tol=rel, abs_tol=1e-12)


def console_errors(driver, expected_statuses):
    """SEVERE console entries, less failed loads of the statuses the test provoked."""
    bad = []
    for entry in driver.get_log("browser"):
        if entry.get("level") != "SEVERE":
            continue
        msg = entry.get("message", "")
        if "Failed to load resource" in msg and any(f"status of {s}" in msg for s in expected_statuses):
            continue
        bad.append(msg)
    return bad
