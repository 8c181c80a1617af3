#!/usr/bin/env python3
"""Real-browser test of the dashboard (issue 11): headless Chromium through Selenium against
a live `chuteflow serve`.

    python3 scripts/dashboard_browser_test.py --base http://127.0.0.1:8091 \
        --screenshots /tmp/shots [--token TOKEN]

It submits a tiny job through the form (first provoking a 422 to see the error at its
field, and with --token a wrong token to see the 401 retry), waits on the job page until the
job has finished, and checks that the field viewer's canvas is not blank, the time-series
plots are drawn, the results tables show the API's numbers (fetched here independently)
and the browser console has no errors. When the server has the studies API (POST /studies
is not 404) it also submits a 2 x 2 study through the form and checks its members, results
table, plots and the members' labels on the jobs page, and a search study (the answer,
bracket and members shown, the question's warning as a badge); otherwise it says so and
skips that part. Screenshots go to --screenshots. The helpers are in dashboard_common.py.
Ends with 'dashboard: N passed, M failed'; exit status 1 on any failure.
"""

import argparse
import json
import os
import sys
import time

from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

from dashboard_common import (DISTINCT_COLOURS_JS, FAILED, PASSED, api, check, close_number, console_errors,
                              driver_for, fail, ok, same_number, set_input, shot, wait)

# The search the form submits (field id: value) on the tiny example (12.5 mm cells) run for
# 1.5 s (the flow wraps around the block): the narrowest block in 2–10 cm whose vacuum is at
# least 5 cm long, to 1 cm (finer than a cell, so the question warns): 2 + ⌈log2(8)⌉ = 5
# members at most (the answer is 7 cm, of the cells of the 8 cm member).
SEARCH = {"search-pointer": "/obstacles/0/width_m", "search-lo": 0.02, "search-hi": 0.1,
          "search-metric": "vacuum_length_m", "search-target": 0.05, "search-tolerance": 0.01}


def test_job(driver, args, screens, expected_statuses):
    base = args.base
    print("== job through the form", flush=True)
    driver.get(base + "/")
    wait(driver, 15, "the dashboard after GET /", lambda d: d.find_elements(By.ID, "jobs-table"))
    check("GET / in a browser lands on /dashboard", driver.current_url.split("#")[0].endswith("/dashboard"), driver.current_url)

    driver.get(base + "/dashboard#/new/job")
    form = wait(driver, 15, "the job form", lambda d: d.find_element(By.ID, "job-form"))
    cells_x = form.find_element(By.CSS_SELECTOR, 'input[data-pointer="/domain/cells_x"]')
    check("the form starts from the tiny example", cells_x.get_attribute("value") == "48", cells_x.get_attribute("value"))
    if args.example != "tiny":
        Select(form.find_element(By.ID, "example-select")).select_by_value(args.example)
        form.find_element(By.XPATH, ".//button[contains(., 'Start from this example')]").click()
    original_cells_x = cells_x.get_attribute("value")

    # A 422: the error appears at the field and in the list beside the JSON.
    set_input(driver, cells_x, "2")
    form.find_element(By.ID, "check-job").click()
    wait(driver, 15, "the cells_x error", lambda d: cells_x.find_element(By.XPATH, "following-sibling::div").text.strip())
    note = cells_x.find_element(By.XPATH, "following-sibling::div").text
    listed = [li.get_attribute("data-pointer") for li in form.find_elements(By.CSS_SELECTOR, "#inputs-errors li")]
    check("a 422 is shown at the offending field", "4" in note and "invalid" in cells_x.get_attribute("class"), note)
    check("and listed with its pointer beside the JSON", "/inputs/domain/cells_x" in listed, listed)
    expected_statuses.add(422)
    shot(driver, screens, "form-error.png")

    set_input(driver, cells_x, original_cells_x)
    name = args.name or f"browser test {int(time.time())}"
    set_input(driver, form.find_element(By.CSS_SELECTOR, 'input[data-pointer="/name"]'), name)
    scenario = json.loads(form.find_element(By.CSS_SELECTOR, "textarea.json").get_attribute("value"))
    check("the fields edit the JSON", scenario["domain"]["cells_x"] == int(original_cells_x) and scenario["name"] == name, scenario)
    form.find_element(By.ID, "check-job").click()
    wait(driver, 15, "the dry run", lambda d: d.find_element(By.CSS_SELECTOR, "#form-result .ok-box"))
    ok("the dry run reports a valid scenario")
    summary = driver.find_element(By.CSS_SELECTOR, "#form-result .ok-box").text
    check("the dry run says how many cells resolve the dead zone",
          "Resolution: the dead zone spans" in summary and "within 5 %" in summary, summary)
    shot(driver, screens, "form-dry-run.png")

    form.find_element(By.ID, "submit-job").click()
    if args.token:
        dialog = wait(driver, 10, "the token dialog", lambda d: d.find_element(By.ID, "token-dialog") if d.find_element(By.ID, "token-dialog").is_displayed() else None)
        set_input(driver, dialog.find_element(By.ID, "token-input"), "wrong-token")
        dialog.find_element(By.ID, "token-ok").click()
        wait(driver, 10, "the dialog again after the 401", lambda d: d.find_element(By.ID, "token-dialog").is_displayed() and "401" in d.find_element(By.ID, "token-reason").text)
        ok("a refused token (401) asks for the token again")
        expected_statuses.add(401)
        set_input(driver, dialog.find_element(By.ID, "token-input"), args.token + "\n")  # Enter confirms
    wait(driver, 20, "the job page", lambda d: "#/jobs/" in d.current_url)
    job_id = driver.current_url.split("#/jobs/")[1]
    ok(f"submitted job {job_id}")

    wait(driver, args.timeout, "the job to finish on the page",
         lambda d: d.find_elements(By.CSS_SELECTOR, ".page-head .badge-successful, .page-head .badge-failed"))
    status, job = api(base, f"/jobs/{job_id}")
    if not check("the job page shows it successful", job.get("status") == "successful" and driver.find_elements(By.CSS_SELECTOR, ".page-head .badge-successful"), job):
        return None
    codes = [w["code"] for w in job.get("warnings", [])]
    wait(driver, 20, "the warnings line", lambda d: len(d.find_elements(By.CSS_SELECTOR, "#job-warnings .badge-warning")) == len(codes))
    shown_codes = [b.get_attribute("data-code") for b in driver.find_elements(By.CSS_SELECTOR, "#job-warnings .badge-warning")]
    check("the job page shows the job's warnings as badges", shown_codes == codes, f"{shown_codes} vs {codes}")
    wait(driver, 20, "the deposit in the field viewer", lambda d: (d.find_element(By.CSS_SELECTOR, ".field-viewer").get_attribute("data-rendered") or "").startswith("deposit:"))
    canvas = driver.find_element(By.CSS_SELECTOR, ".field-viewer canvas.field-canvas")
    colours = driver.execute_script(DISTINCT_COLOURS_JS, canvas)
    check("the field viewer's canvas is not blank", colours >= 20, f"{colours} distinct colours")
    ActionChains(driver).move_to_element_with_offset(canvas, 40, 0).perform()
    readout = driver.find_element(By.CSS_SELECTOR, ".field-viewer .readout").text
    check("the readout gives x, y and the value", "x =" in readout and "y =" in readout and " m" in readout, readout)

    paths = driver.execute_script("return [...document.querySelectorAll('#timeseries-plots svg.ts-plot path.series')].map(p => p.getAttribute('d').length)")
    check("the time-series plots are drawn", len(paths) >= 3 and max(paths) > 20, paths)

    status, doc = api(base, f"/jobs/{job_id}/results/result")
    doc = doc if isinstance(doc, dict) else {}
    rows = driver.find_elements(By.CSS_SELECTOR, "#theory-table tbody tr")
    problems = []
    for row in rows:
        key = row.get_attribute("data-key")
        for cls, group in (("sim", "steady"), ("theory", "theory")):
            cell = row.find_element(By.CSS_SELECTOR, f"td.{cls}")
            expected = doc.get(group, {}).get(key)
            scale = 1000 if key.endswith("thickness_m") else 1
            if not same_number(cell.get_attribute("data-value"), expected):
                problems.append(f"{group}.{key}: data-value {cell.get_attribute('data-value')} vs {expected}")
            if not close_number(cell.text, None if expected is None else expected * scale):
                problems.append(f"{group}.{key}: shows {cell.text!r} vs {expected}")
    check("the theory table shows the API's numbers", len(rows) == 3 and not problems, problems or f"{len(rows)} rows")
    problems = []
    cells = 0
    for card in driver.find_elements(By.CSS_SELECTOR, "#result-groups [data-group]"):
        group = card.get_attribute("data-group")
        for row in card.find_elements(By.CSS_SELECTOR, "tr[data-key]"):
            key = row.get_attribute("data-key")
            cell = row.find_element(By.CSS_SELECTOR, "td.num")
            expected = doc.get(group, {}).get(key)
            cells += 1
            if isinstance(expected, bool):
                ok_cell = cell.text == str(expected).lower()
            else:
                ok_cell = same_number(cell.get_attribute("data-value"), expected) and close_number(cell.text, expected)
            if not ok_cell:
                problems.append(f"{group}.{key}: {cell.text!r} / {cell.get_attribute('data-value')} vs {expected}")
    check("every result group shows the API's numbers", cells >= 20 and not problems, problems or f"{cells} cells")
    loads = doc.get("loads") or []
    shown = driver.find_elements(By.CSS_SELECTOR, "#loads-card tr[data-obstacle]")
    values = [r.find_element(By.CSS_SELECTOR, "td.num").get_attribute("data-value") for r in shown]
    expected = [l.get("force_x_n") for l in loads]
    check("the loads card shows each obstacle's steady force",
          len(shown) == len(loads) and all(same_number(v, e) for v, e in zip(values, expected)),
          f"{values} vs {expected}")

    # Another field and a typed colour range.
    Select(driver.find_element(By.CSS_SELECTOR, '.field-viewer select[aria-label="field"]')).select_by_value("u")
    wait(driver, 10, "the u field", lambda d: d.find_element(By.CSS_SELECTOR, ".field-viewer").get_attribute("data-rendered") == "deposit:u")
    Select(driver.find_element(By.CSS_SELECTOR, '.field-viewer select[aria-label="field"]')).select_by_value("h")
    wait(driver, 10, "the h field", lambda d: d.find_element(By.CSS_SELECTOR, ".field-viewer").get_attribute("data-rendered") == "deposit:h")
    set_input(driver, driver.find_element(By.CSS_SELECTOR, 'input[aria-label="colour maximum"]'), "2\n")
    wait(driver, 10, "the typed range", lambda d: "typed" in d.find_element(By.CSS_SELECTOR, ".range-mode").text)
    ok("field choice and a typed colour range redraw the viewer")
    driver.find_element(By.XPATH, "//button[contains(., 'auto (this field)')]").click()
    time.sleep(0.5)
    driver.execute_script("window.scrollTo(0, 0)")
    shot(driver, screens, "job.png")

    driver.get(base + "/dashboard#/jobs")
    wait(driver, 15, "the job in the list", lambda d: d.find_elements(By.CSS_SELECTOR, f'#jobs-table tr[data-job-id="{job_id}"][data-status="successful"]'))
    row = driver.find_element(By.CSS_SELECTOR, f'#jobs-table tr[data-job-id="{job_id}"]')
    check("the jobs list shows the job by name with its progress", name in row.text and "100 %" in row.text, row.text)
    shot(driver, screens, "jobs.png")
    return job_id


def test_study(driver, args, screens):
    base = args.base
    print("== study through the form", flush=True)
    status, _ = api(base, "/studies", method="POST", body={}, token=args.token)
    if status == 404:
        print("  skip  the studies API is absent (POST /studies answered 404): study checks skipped", flush=True)
        driver.get(base + "/dashboard#/studies")
        wait(driver, 15, "the studies notice", lambda d: d.find_elements(By.ID, "studies-unavailable"))
        ok("the studies page says 'studies unavailable'")
        return
    driver.get(base + f"/dashboard#/new/study?example={args.example}")
    form = wait(driver, 15, "the study form", lambda d: d.find_element(By.ID, "study-form"))
    check("the form proposes 2 x 2 members", "4 members" in form.find_element(By.ID, "member-count").text, form.find_element(By.ID, "member-count").text)
    name = f"{args.name or 'browser'} study {int(time.time())}"
    set_input(driver, form.find_element(By.ID, "study-name"), name)
    form.find_element(By.ID, "check-study").click()
    wait(driver, 20, "the study dry run", lambda d: d.find_elements(By.CSS_SELECTOR, "#form-result .ok-box, #form-result .notice"))
    check("the study dry run is valid", bool(driver.find_elements(By.CSS_SELECTOR, "#form-result .ok-box")), driver.find_element(By.ID, "form-result").text)
    form.find_element(By.ID, "submit-study").click()
    wait(driver, 20, "the study page", lambda d: "#/studies/" in d.current_url)
    study_id = driver.current_url.split("#/studies/")[1]
    ok(f"submitted study {study_id}")
    wait(driver, args.timeout, "the study to finish on the page", lambda d: d.find_elements(By.CSS_SELECTOR, ".page-head .badge-successful, .page-head .badge-failed"))
    status, study = api(base, f"/studies/{study_id}")
    check("the study finished successfully", study.get("status") == "successful", study.get("status"))
    members = driver.find_elements(By.CSS_SELECTOR, "#members-table tbody tr")
    check("every member is listed", len(members) == len(study.get("members", [])) == 4, f"{len(members)} rows")
    status, results = api(base, f"/studies/{study_id}/results")
    wait(driver, 20, "the results table", lambda d: len(d.find_elements(By.CSS_SELECTOR, "#study-results tbody tr")) == len(results["rows"]))
    columns = results["columns"]
    shown = {}
    for tr in driver.find_elements(By.CSS_SELECTOR, "#study-results tbody tr"):
        cells = [td.get_attribute("data-value") for td in tr.find_elements(By.CSS_SELECTOR, "td")]
        shown[cells[columns.index("index")]] = cells
    problems = []
    for row in results["rows"]:
        cells = shown.get(str(row[columns.index("index")]))
        if cells is None:
            problems.append(f"member {row[0]} missing")
            continue
        for c, v, s in zip(columns, row, cells):
            if isinstance(v, bool):
                good = s == ("true" if v else "false")
            elif isinstance(v, (int, float)):
                good = same_number(s, v)
            else:
                good = s == ("null" if v is None else str(v))
            if not good:
                problems.append(f"member {row[0]} {c}: {s} vs {v}")
    check("the results table shows the API's numbers for every member", not problems, problems)
    header = driver.find_element(By.CSS_SELECTOR, f'#study-results th[data-column="{columns[-1]}"]')
    header.click()
    check("clicking a header sorts the table", "sorted-asc" in driver.find_element(By.CSS_SELECTOR, f'#study-results th[data-column="{columns[-1]}"]').get_attribute("class"))
    wait(driver, 30, "the study plots", lambda d: d.find_elements(By.CSS_SELECTOR, "#study-plots img") and all(
        d.execute_script("return arguments[0].complete && arguments[0].naturalWidth", img) for img in d.find_elements(By.CSS_SELECTOR, "#study-plots img")))
    n = len(driver.find_elements(By.CSS_SELECTOR, "#study-plots img"))
    check("the study plots are rendered", n >= 3, f"{n} images")
    wait(driver, 30, "the comparison", lambda d: len(d.find_elements(By.CSS_SELECTOR, "#compare-grid canvas")) >= 3)
    colours = [driver.execute_script(DISTINCT_COLOURS_JS, c) for c in driver.find_elements(By.CSS_SELECTOR, "#compare-grid canvas")]
    check("the comparison shows two deposits and their difference", len(colours) >= 3 and min(colours) >= 10, colours)
    warned = [r for r in results["rows"] if r[columns.index("warnings")]]
    badges = len(driver.find_elements(By.CSS_SELECTOR, "#study-results .badge-warning"))
    expected_badges = sum(len(r[columns.index("warnings")].split()) for r in warned)
    check("the results table shows each member's warnings as badges", badges == expected_badges, f"{badges} badges, {expected_badges} warnings")
    driver.execute_script("window.scrollTo(0, 0)")
    shot(driver, screens, "study.png")
    test_member_labels(driver, args, screens, study)
    test_report(driver, args, screens, study_id)


def test_member_labels(driver, args, screens, study):
    """The jobs page names each member by its label from the API (`name #k: slope 34°, …`),
    the scenario's own name (the base's) beside it, not the base's name alone."""
    members = study.get("members", [])
    labels = {m["jobID"]: api(args.base, f"/jobs/{m['jobID']}")[1].get("study", {}).get("label") for m in members}
    check("the API gives every member a label after the study",
          len(labels) == 4 and all(l and l.startswith(f"{study['name']} #") for l in labels.values()), labels)
    driver.get(args.base + "/dashboard#/jobs")
    wait(driver, 15, "the members in the jobs list", lambda d: all(
        d.find_elements(By.CSS_SELECTOR, f'#jobs-table tr[data-job-id="{j}"] .job-name') for j in labels))
    problems = []
    for job_id, label in labels.items():
        row = driver.find_element(By.CSS_SELECTOR, f'#jobs-table tr[data-job-id="{job_id}"]')
        shown = row.find_element(By.CSS_SELECTOR, ".job-name").text
        beside = row.find_elements(By.CSS_SELECTOR, ".scenario-name")
        if shown != label or not beside or not beside[0].text:
            problems.append(f"{job_id}: {shown!r} (beside: {[b.text for b in beside]}) vs {label!r}")
    check("the jobs page shows each member's label, its scenario's name beside it", not problems, problems)
    shot(driver, screens, "jobs-study.png")


def test_search_study(driver, args, screens):
    """A one-parameter search through the form: its answer, bracket and members on the page,
    the question's warning (a tolerance finer than the grid's cell) as a badge."""
    base = args.base
    print("== search study through the form", flush=True)
    status, _ = api(base, "/studies", method="POST", body={}, token=args.token)
    if status == 404:
        print("  skip  the studies API is absent: search checks skipped", flush=True)
        return
    driver.get(base + f"/dashboard#/new/study?example={args.example}")
    form = wait(driver, 15, "the study form", lambda d: d.find_element(By.ID, "study-form"))
    Select(form.find_element(By.ID, "study-combine")).select_by_value("search")
    check("search mode hides the vary axes", not form.find_element(By.ID, "vary-box").is_displayed())
    check("search mode shows the search fields", form.find_element(By.ID, "search-fields").is_displayed())
    name = f"{args.name or 'browser'} search {int(time.time())}"
    set_input(driver, form.find_element(By.ID, "study-name"), name)
    for field, value in SEARCH.items():
        set_input(driver, form.find_element(By.ID, field), str(value))
    Select(form.find_element(By.ID, "search-sense")).select_by_value("at_least")
    set_input(driver, form.find_element(By.CSS_SELECTOR, 'input[name="/schedule/end_time_s"]'), "1.5")
    count = form.find_element(By.ID, "member-count").text
    check("the form counts the search's members", "at most 5 members" in count, count)
    form.find_element(By.ID, "check-study").click()
    wait(driver, 20, "the search dry run", lambda d: d.find_elements(By.CSS_SELECTOR, "#form-result .ok-box, #form-result .notice"))
    check("the search dry run is valid", bool(driver.find_elements(By.CSS_SELECTOR, "#form-result .ok-box")), driver.find_element(By.ID, "form-result").text)
    dry = [b.get_attribute("data-code") for b in driver.find_elements(By.CSS_SELECTOR, "#form-result .badge-warning")]
    check("the dry run shows the search's warning as a badge", dry == ["search_tolerance_finer_than_cell"], dry)
    shot(driver, screens, "search-form.png")
    form.find_element(By.ID, "submit-study").click()
    wait(driver, 20, "the search's page", lambda d: "#/studies/" in d.current_url)
    study_id = driver.current_url.split("#/studies/")[1]
    ok(f"submitted search study {study_id}")
    wait(driver, args.timeout, "the search to finish on the page", lambda d: d.find_elements(By.CSS_SELECTOR, ".page-head .badge-successful, .page-head .badge-failed"))
    status, study = api(base, f"/studies/{study_id}")
    search = study.get("search") or {}
    check("the search finished and found an answer", study.get("status") == "successful" and search.get("found"), search)
    wait(driver, 20, "the answer on the page", lambda d: "answer:" in d.find_element(By.ID, "search-answer").text)
    text = driver.find_element(By.ID, "search-answer").text
    check("the page shows the answer", close_number(text.split("answer:")[1].split("=")[1].split("·")[0], search["answer"]), text)
    lo, hi = search["bracket"]
    check("the page shows the bracket", "bracket [" in text and (lo is None or close_number(text.split("bracket [")[1].split(",")[0], lo)), text)
    members = driver.find_elements(By.CSS_SELECTOR, "#members-table tbody tr")
    check("every evaluated member is listed", len(members) == len(study.get("members", [])) == search["evaluations"], f"{len(members)} rows, {search['evaluations']} evaluations")
    codes = [w["code"] for w in study.get("warnings", [])]
    check("the search warns that its tolerance is finer than a cell", "search_tolerance_finer_than_cell" in codes, codes)
    badges = [b.get_attribute("data-code") for b in driver.find_elements(By.CSS_SELECTOR, "#search-answer .badge-warning")]
    check("the question's warnings are shown as badges", sorted(badges) == sorted(codes), f"{badges} vs {codes}")
    driver.execute_script("window.scrollTo(0, 0)")
    shot(driver, screens, "search.png")


def test_report(driver, args, screens, study_id):
    print("== the study report", flush=True)
    driver.get(args.base + f"/studies/{study_id}/report")
    wait(driver, 20, "the report", lambda d: len(d.find_elements(By.TAG_NAME, "h2")) >= 5)
    heads = [h.text for h in driver.find_elements(By.TAG_NAME, "h2")]
    wanted = ["The question", "Results", "Plots", "Members", "theory", "Provenance"]
    check("the report has its sections", all(any(w in h for h in heads) for w in wanted), heads)
    images = driver.find_elements(By.TAG_NAME, "img")
    drawn = [driver.execute_script("return arguments[0].complete && arguments[0].naturalWidth", i) for i in images]
    # Four figures, each embedded or (nothing to plot, e.g. Fr the same in every member) a
    # sentence that says why.
    notes = driver.find_elements(By.XPATH, "//p[contains(., ': not drawn (')]")
    check("the report's plots are embedded and drawn, or say why not", len(images) >= 1 and all(drawn) and len(images) + len(notes) == 4, f"{drawn}, {len(notes)} not drawn")
    pdf = driver.execute_cdp_cmd("Page.printToPDF", {"printBackground": True, "preferCSSPageSize": True})
    data = __import__("base64").b64decode(pdf["data"])
    with open(os.path.join(screens, "report.pdf"), "wb") as f:
        f.write(data)
    pages = data.count(b"/Type /Page") - data.count(b"/Type /Pages")
    check("the report prints to a PDF of several pages", data.startswith(b"%PDF") and pages >= 3, f"{len(data)} bytes, {pages} pages")
    shot(driver, screens, "report.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--base", required=True, help="the server, e.g. http://127.0.0.1:8091")
    parser.add_argument("--screenshots", required=True, help="directory for the PNG screenshots")
    parser.add_argument("--token", default=os.environ.get("CHUTEFLOW_TOKEN"), help="the server's bearer token, if it has one")
    parser.add_argument("--timeout", type=float, default=120, help="seconds to wait for a job or study to finish")
    parser.add_argument("--example", default="tiny", help="the form's example scenario to submit (tiny in CI; small for the README's pictures)")
    parser.add_argument("--name", help="name of the submitted job")
    args = parser.parse_args()
    args.base = args.base.rstrip("/")
    os.makedirs(args.screenshots, exist_ok=True)
    driver = driver_for(args.screenshots)
    expected = set()
    try:
        for part in (lambda: test_job(driver, args, args.screenshots, expected), lambda: test_study(driver, args, args.screenshots),
                     lambda: test_search_study(driver, args, args.screenshots)):
            try:
                part()
            except AssertionError as e:
                fail("a step", str(e))
                shot(driver, args.screenshots, f"failure-{len(FAILED)}.png")
            except Exception as e:  # a broken page: report it with the console
                fail("a step", f"{type(e).__name__}: {e}")
                shot(driver, args.screenshots, f"failure-{len(FAILED)}.png")
        errors = console_errors(driver, expected)
        check("the browser console has no errors", not errors, errors)
    finally:
        driver.quit()
    print(f"dashboard: {len(PASSED)} passed, {len(FAILED)} failed")
    return 1 if FAILED else 0


if __name__ == "__main__":
    sys.exit(main())
