#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The cross-check report in a real browser (headless Chromium driven by Selenium).

Generates a report from tests/data/report (an ambient-only quad whose pixels are known by hand,
and three spheres wide enough for several tile columns) with a planted fault in the SIMD
renderer that only frames of several tile columns show, opens it from file://, and checks:
every image loads; one summary row per scene; the "failed" filter shows the failing scene
alone; the flip control, the arrow keys and a click change the image shown; the readout under
the pointer shows the hand-computed values; the console has no errors. Saves a screenshot.

  report_browser_test.py --slr build/harness/slr --scenes tests/data/report --out build/report-test
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

failures = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        failures.append(what)


def wait_for(predicate, seconds=10):
    end = time.time() + seconds
    while time.time() < end:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--slr", required=True)
    ap.add_argument("--scenes", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--chromedriver", default="/usr/bin/chromedriver")
    a = ap.parse_args()
    for tool in (a.chromium, a.chromedriver):
        if not os.access(tool, os.X_OK):
            sys.exit(f"report_browser_test: {tool} is missing (apt-get install chromium chromium-driver)")
    shutil.rmtree(a.out, ignore_errors=True)
    report = os.path.join(a.out, "report")
    run = subprocess.run([a.slr, "crosscheck", a.scenes, "--report", report, "--fuzz-seconds", "2",
                          "--plant-fault", "tile-span-end"], capture_output=True, text=True)
    check(run.returncode == 1, f"the planted fault fails the cross-check (exit {run.returncode})")
    if run.returncode not in (0, 1):
        sys.exit(run.stderr)

    options = Options()
    options.binary_location = a.chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,1000"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(a.chromedriver), options=options)
    try:
        driver.get("file://" + os.path.abspath(os.path.join(report, "index.html")))

        # Every image on the page, and every layer of every viewer, loads.
        check(wait_for(lambda: driver.execute_script(
            "return Array.from(document.images).every(i => i.complete)")), "the page's images finish loading")
        broken = driver.execute_script(
            "return Array.from(document.images).filter(i => !(i.naturalWidth > 0)).map(i => i.src)")
        check(not broken, f"every image on the page loaded {broken}")
        layers = driver.execute_async_script("""
            const done = arguments[arguments.length - 1];
            const srcs = Array.from(document.querySelectorAll('button[data-src]')).map(b => b.dataset.src);
            Promise.all(srcs.map(s => new Promise(r => { const i = new Image(); i.onload = () => r([s, i.naturalWidth]);
                                                       i.onerror = () => r([s, 0]); i.src = s; }))).then(done);""")
        check(len(layers) >= 10 and all(w > 0 for _, w in layers),
              f"every viewer layer loads ({len(layers)} layers; broken: {[s for s, w in layers if w == 0]})")

        rows = driver.find_elements(By.CSS_SELECTOR, "#summary tr.scene-row")
        check([r.get_attribute("data-scene") for r in rows] == ["ambient_quad", "wide_spheres"],
              f"one summary row per scene: {[r.get_attribute('data-scene') for r in rows]}")
        check(all(r.find_element(By.CSS_SELECTOR, "img.thumb").get_attribute("naturalWidth") != "0" for r in rows),
              "each row has its thumbnail")
        header = driver.find_element(By.TAG_NAME, "header").text
        for field in ("commit", "CPU", "SIMD targets", "date", "totals"):
            check(field in header, f"the header names the {field}")
        check("1 failed" in driver.find_element(By.ID, "totals").text, "the totals count the failing scene")

        # One click on "failed" leaves the failing scene alone.
        driver.find_element(By.CSS_SELECTOR, "button[data-filter=fail]").click()
        shown = [r.get_attribute("data-scene") for r in rows if r.is_displayed()]
        check(shown == ["wide_spheres"], f"the failed filter shows only the failing scene: {shown}")
        failing_cells = rows[1].find_elements(By.CSS_SELECTOR, "td.fail")
        check(len(failing_cells) >= 1, "the failing scene's row shows its failing verdicts in colour")
        driver.find_element(By.CSS_SELECTOR, "button[data-filter=all]").click()
        check(all(r.is_displayed() for r in rows), "the all filter shows every scene again")

        # Flip: a layer button, the arrow keys, a click on the image.
        viewer = driver.find_element(By.CSS_SELECTOR, ".viewer[data-scene=wide_spheres]")
        view = viewer.find_element(By.CSS_SELECTOR, "img.view")
        first = view.get_attribute("src")
        buttons = viewer.find_elements(By.CSS_SELECTOR, "button[data-src]")
        simd = [b for b in buttons if b.get_attribute("data-layer").startswith("simd-")][0]
        driver.execute_script("arguments[0].scrollIntoView()", viewer)
        simd.click()
        check(view.get_attribute("src") != first and view.get_attribute("src").endswith(simd.get_attribute("data-src")),
              "a layer button changes the image shown")
        check(wait_for(lambda: driver.execute_script("return arguments[0].complete && arguments[0].naturalWidth > 0",
                                                     view)), "the flipped-to image loads")
        before = view.get_attribute("src")
        viewer.send_keys(Keys.ARROW_RIGHT)
        check(view.get_attribute("src") != before, "the right arrow key flips to the next layer")
        after_key = view.get_attribute("src")
        view.click()
        check(view.get_attribute("src") == before, "a click on the image flips back to the layer before")
        check(after_key != before, "(the layers differ)")

        # The readout at known pixels of the ambient-only quad, at zoom 4.
        quad = driver.find_element(By.CSS_SELECTOR, ".viewer[data-scene=ambient_quad]")
        driver.execute_script("arguments[0].scrollIntoView()", quad)
        zoom = quad.find_element(By.CSS_SELECTOR, "select.zoom")
        zoom.find_element(By.CSS_SELECTOR, "option[value='4']").click()
        img = quad.find_element(By.CSS_SELECTOR, "img.view")
        check(wait_for(lambda: img.size["width"] == 64 * 4), f"zoom 4x shows 4 screen px per pixel ({img.size})")
        readout = quad.find_element(By.CSS_SELECTOR, ".readout")

        def point_at(x, y):
            # Selenium 4 offsets are from the element's centre; aim at the pixel's centre.
            w, h = img.size["width"], img.size["height"]
            ActionChains(driver).move_to_element_with_offset(img, int((x + 0.5) * 4 - w / 2),
                                                             int((y + 0.5) * 4 - h / 2)).perform()

        # (The quad spans pixels x 8..55, y 12..35; its diagonal runs from (8, 36) to (56, 12).)
        point_at(20, 16)
        check(wait_for(lambda: readout.get_attribute("data-ready") == "1"), "the pixel data loads on hover")
        point_at(20, 17)
        field = lambda name: readout.find_element(By.CSS_SELECTOR, f"[data-field='{name}']").text
        check(field("pixel") == "(20, 17)", f"the readout names the pixel under the pointer: {field('pixel')}")
        # Ambient only: I = Ia ka = 0.35 (0.6, 0.2, 0.15).
        expected = " ".join(f"{0.35 * k:.6f}" for k in (0.6, 0.2, 0.15))
        check(field("reference") == expected, f"the quad's colour {field('reference')} == {expected}")
        check(field("class") == "interior", f"a pixel inside one of the quad's triangles is interior: {field('class')}")
        check(field("povray") == "not rendered", "POV-Ray skipped this scene (kd = 0)")
        ratio = field("ratio-scalar")
        check(ratio != "" and float(ratio) <= 1, f"the scalar target's error/bound is shown and within 1: {ratio}")
        bound = [float(b) for b in field("bound").split()]
        check(len(bound) == 3 and all(0 < b < 1e-4 for b in bound), f"the channels' bounds are shown: {bound}")
        delta = field("delta-scalar").replace("\u2212", "-").split()
        check(len(delta) == 3 and all(abs(float(d)) <= b for d, b in zip(delta, bound)),
              f"the scalar target's differences are shown, within the bounds: {delta}")
        point_at(1, 1)
        expected = " ".join(f"{v:.6f}" for v in (0.1, 0.2, 0.3))
        check(field("reference") == expected and field("class") == "background",
              f"the background pixel: {field('reference')} {field('class')} == {expected} background")
        point_at(8, 12)  # the quad's corner: x 8..55, y 12..35
        check(field("class") == "edge", f"the quad's corner pixel is an edge pixel: {field('class')}")

        # The plots: a histogram per scene, the fuzz campaign's timeline.
        check(len(driver.find_elements(By.CSS_SELECTOR, "svg.hist")) == 2, "a histogram per scene")
        check(len(driver.find_elements(By.CSS_SELECTOR, "svg.timeline")) == 1, "the fuzz campaign's timeline")

        errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        check(not errors, f"no errors in the console {errors}")
        driver.execute_script("window.scrollTo(0, 0)")
        shot = os.path.join(a.out, "report.png")
        driver.save_screenshot(shot)
        print(f"screenshot: {shot}")
    finally:
        driver.quit()
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
