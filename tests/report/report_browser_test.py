#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The cross-check report in a real browser (headless Chromium driven by Selenium).

Generates a report from tests/data/report (an ambient-only quad whose pixels are known by hand,
and three spheres wide enough for several tile columns) with a planted fault in the SIMD
renderer that only frames of several tile columns show, opens it from file://, and checks:
every image loads; one summary row per scene; the "failed" filter shows the failing scene
alone; the flip control, the arrow keys and a click change the image shown; the readout under
the pointer shows the hand-computed values, and at pixels of every kind (background, edges,
the planted fault's failing columns, escaped differences) every field equals what this script's
own decoder of the pixel data (zlib, the planar filter, the codes: harness/report/report_data.h)
prints with JavaScript's number formatting; the console has no errors. Saves a screenshot.

  report_browser_test.py --slr build/harness/slr --scenes tests/data/report --out build/report-test
"""
import argparse
import base64
import os
import re
import struct
import zlib
from decimal import ROUND_HALF_UP, Decimal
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


# ----- the pixel data, decoded without the page's code, and printed as the page prints it ------

def unfilter(data, off, w, h, nbytes, predict):
    n = w * h
    mask = (1 << (8 * nbytes)) - 1
    spatial = [0] * (3 * n)
    for k in range(3 * n):
        z = int.from_bytes(bytes(data[off + b * 3 * n + k] for b in range(nbytes)), "little")
        r = (z >> 1) ^ (mask if z & 1 else 0)
        spatial[k] = (r + spatial[k - n]) & mask if predict and k >= n else r
    out = [0] * (3 * n)
    for c in range(3):
        plane = [0] * n
        for j in range(h):
            for i in range(w):
                q = j * w + i
                p = 0
                if predict:
                    if i and j:
                        p = plane[q - 1] + plane[q - w] - plane[q - w - 1]
                    elif i:
                        p = plane[q - 1]
                    elif j:
                        p = plane[q - w]
                plane[q] = (spatial[c * n + q] + p) & mask
        for m in range(n):
            out[3 * m + c] = plane[m]
    return out


def decode_pixel_script(path):
    text = open(path).read()
    num = lambda key: float(re.search(key + r": ([-0-9.e+]+)", text).group(1))
    w, h = int(num("width")), int(num("height"))
    targets = re.findall(r'"([^"]+)"', re.search(r"targets: \[([^\]]*)\]", text).group(1))
    has_pov = re.search(r"povray: (true|false)", text).group(1) == "true"
    data = zlib.decompress(base64.b64decode(re.search(r'deflated: "([^"]*)"', text).group(1)))
    n, off = w * h, w * h
    d = {"width": w, "height": h, "classes": list(data[:n])}
    signed32 = lambda u: u - (1 << 32) if u >= 1 << 31 else u
    d["reference"] = [float("nan") if signed32(u) == -(1 << 31) else signed32(u) / num("millionths")
                      for u in unfilter(data, off, w, h, 4, True)]
    off += 12 * n
    d["povray"] = None
    if has_pov:
        d["povray"] = [u / 65535 for u in unfilter(data, off, w, h, 2, True)]
        off += 6 * n
    shift = 7 - int(num("boundMantissaBits"))
    d["bounds"] = [struct.unpack("<f", struct.pack("<I", (c << shift) << 16))[0] / num("scale")
                   for c in unfilter(data, off, w, h, 2, True)]
    off += 6 * n
    codes, previous = [], [0] * (3 * n)
    for _ in targets:
        stored = unfilter(data, off, w, h, 2, False)
        off += 6 * n
        previous = [(s + p) & 0xFFFF for s, p in zip(stored, previous)]
        codes.append([c - 65536 if c >= 32768 else c for c in previous])
    escapes = struct.unpack(f"<{(len(data) - off) // 4}f", data[off:])
    e = 0
    d["delta"], d["ratio"] = {}, {}
    for t, code in zip(targets, codes):
        delta, ratio = [0.0] * (3 * n), [0.0] * (3 * n)
        for k in range(3 * n):
            b = d["bounds"][k]
            if code[k] == -32768:
                delta[k] = escapes[e]
                e += 1
                ratio[k] = delta[k] / b if b > 0 else (0.0 if delta[k] == 0 else float("inf"))
            else:
                ratio[k] = code[k] / num("ratioScale")
                delta[k] = ratio[k] * b
        d["delta"][t], d["ratio"][t] = delta, ratio
    check(e == len(escapes), f"{os.path.basename(path)}: every escaped difference used ({e} of {len(escapes)})")
    return d


def js_fixed(x, f):  # Number.prototype.toFixed: the nearer, a tie to the larger magnitude
    return f"{Decimal(x).quantize(Decimal(1).scaleb(-f), rounding=ROUND_HALF_UP):.{f}f}"


def js_digits(x, p):  # (n, e): p significant digits n of |x| != 0, |x| ~ n 10^(e - p + 1)
    d = abs(Decimal(x))
    e = d.adjusted()
    n = int(d.scaleb(p - 1 - e).quantize(Decimal(1), rounding=ROUND_HALF_UP))
    if n == 10 ** p:
        n, e = n // 10, e + 1
    return n, e


def js_exponential(x, f):
    n, e = js_digits(x, f + 1)
    s = str(n)
    return ("-" if x < 0 else "") + s[0] + ("." + s[1:] if f else "") + f"e{'+' if e >= 0 else '-'}{abs(e)}"


def js_precision(x, p):
    if x == 0:
        return "0" + ("." + "0" * (p - 1) if p > 1 else "")
    n, e = js_digits(x, p)
    s, sign = str(n), "-" if x < 0 else ""
    if e < -6 or e >= p:
        return sign + s[0] + ("." + s[1:] if p > 1 else "") + f"e{'+' if e >= 0 else '-'}{abs(e)}"
    if e >= 0:
        return sign + s[:e + 1] + ("." + s[e + 1:] if e + 1 < p else "")
    return sign + "0." + "0" * (-e - 1) + s


def expected_readout(d, x, y):
    k = y * d["width"] + x
    three = lambda f: " ".join(f(c) for c in range(3))
    out = {"pixel": f"({x}, {y})",
           "class": ["background", "interior", "edge", "ambiguous depth"][d["classes"][k]],
           "reference": three(lambda c: js_fixed(d["reference"][3 * k + c], 6)),
           "povray": three(lambda c: js_fixed(d["povray"][3 * k + c], 5)) if d["povray"] else "not rendered"}
    bound = [d["bounds"][3 * k + c] for c in range(3)]
    out["bound"] = three(lambda c: js_exponential(bound[c], 1) if bound[c] else "-")
    for t in d["delta"]:
        worst = max([abs(d["ratio"][t][3 * k + c]) for c in range(3) if bound[c] > 0], default=0)
        delta = [d["delta"][t][3 * k + c] for c in range(3)]
        out["delta-" + t] = three(lambda c: ("+" if delta[c] > 0 else "\u2212" if delta[c] < 0 else "") +
                                  ("0" if delta[c] == 0 else js_precision(abs(delta[c]), 2)))
        out["ratio-" + t] = "-" if d["classes"][k] == 0 else \
            js_fixed(worst, 3) if worst < 100 else js_precision(worst, 3)
    return out


def interesting_pixels(d):
    """Pixels of every class, and those with the largest and the escaped differences."""
    w, h, n = d["width"], d["height"], d["width"] * d["height"]
    picked = []
    for cls in range(4):
        of_class = [k for k in range(n) if d["classes"][k] == cls]
        picked += of_class[::max(1, len(of_class) // 4)][:4]
    for t in d["ratio"]:
        r = d["ratio"][t]
        picked.append(max(range(n), key=lambda k: max(abs(r[3 * k + c]) for c in range(3))))
        picked += [k for k in range(n) if any(abs(r[3 * k + c]) == float("inf") for c in range(3))][:2]
    return sorted({(k % w, k // w) for k in picked})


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
        # (Layers of equal pictures share one file: the layer shown is the image's data-layer.)
        before = view.get_attribute("data-layer")
        viewer.send_keys(Keys.ARROW_RIGHT)
        check(view.get_attribute("data-layer") != before, "the right arrow key flips to the next layer")
        after_key = view.get_attribute("data-layer")
        view.click()
        check(view.get_attribute("data-layer") == before, "a click on the image flips back to the layer before")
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

        # Every field of the readout, at pixels of every kind, equals the data decoded here.
        for scene in ("ambient_quad", "wide_spheres"):
            viewer = driver.find_element(By.CSS_SELECTOR, f".viewer[data-scene={scene}]")
            driver.execute_script("arguments[0].scrollIntoView()", viewer)
            viewer.find_element(By.CSS_SELECTOR, "select.zoom option[value='4']").click()
            view = viewer.find_element(By.CSS_SELECTOR, "img.view")
            out = viewer.find_element(By.CSS_SELECTOR, ".readout")
            data = decode_pixel_script(os.path.join(report, viewer.get_attribute("data-pixels")))
            check(wait_for(lambda: view.size["width"] == data["width"] * 4), f"{scene} at zoom 4")

            def hover(x, y):
                ActionChains(driver).move_to_element_with_offset(
                    view, int((x + 0.5) * 4 - view.size["width"] / 2),
                    int((y + 0.5) * 4 - view.size["height"] / 2)).perform()

            hover(0, 0)
            check(wait_for(lambda: out.get_attribute("data-ready") == "1"), f"{scene}'s pixel data decodes")
            pixels = interesting_pixels(data)
            mismatches = []
            for x, y in pixels:
                hover(x, y)
                expected = expected_readout(data, x, y)
                shown = {name: out.find_element(By.CSS_SELECTOR, f"[data-field='{name}']").text for name in expected}
                mismatches += [(x, y, name, shown[name], want) for name, want in expected.items()
                               if shown[name] != want]
            classes = {data["classes"][y * data["width"] + x] for x, y in pixels}
            check(len(pixels) >= 8 and not mismatches,
                  f"{scene}: the readout at {len(pixels)} pixels (classes {sorted(classes)}) equals the decoded data "
                  f"{mismatches[:4]}")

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
