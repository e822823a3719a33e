#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Screenshots of a cross-check report for the README (headless Chromium, as the browser test).

  scripts/report_screenshots.py REPORT_DIR SCENE OUT_PREFIX
writes OUT_PREFIX-summary.png (the top of the report) and OUT_PREFIX-viewer.png (SCENE's viewer
at zoom 2, its first error map shown, the readout at the pointer).
"""
import sys

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

report, scene, prefix = sys.argv[1:4]
options = Options()
options.binary_location = "/usr/bin/chromium"
for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1400,900", "--hide-scrollbars"):
    options.add_argument(arg)
driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
try:
    import os
    driver.get("file://" + os.path.abspath(os.path.join(report, "index.html")))
    driver.save_screenshot(prefix + "-summary.png")
    viewer = driver.find_element(By.CSS_SELECTOR, f".viewer[data-scene='{scene}']")
    driver.execute_script("arguments[0].scrollIntoView(); window.scrollBy(0, -60)", viewer)
    error = [b for b in viewer.find_elements(By.CSS_SELECTOR, "button[data-src]")
             if b.get_attribute("data-layer").startswith("error-")][0]
    error.click()
    img = viewer.find_element(By.CSS_SELECTOR, "img.view")
    ActionChains(driver).move_to_element_with_offset(img, 10, 10).perform()
    readout = viewer.find_element(By.CSS_SELECTOR, ".readout")
    for _ in range(100):
        if readout.get_attribute("data-ready") == "1":
            break
        driver.implicitly_wait(0.05)
    ActionChains(driver).move_to_element_with_offset(img, 12, 10).perform()
    driver.save_screenshot(prefix + "-viewer.png")
finally:
    driver.quit()
