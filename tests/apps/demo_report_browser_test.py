#!/usr/bin/python3
"""The demo's HTML report in a real browser: headless Chromium driven by Selenium (Debian's
chromium, chromium-driver and python3-selenium, installed by scripts/deps.sh).

Runs `imgtool demo` on a small copy of the shipped data (one photograph, the Whitted
scene, the bouncing-spheres animation, three video frames), opens OUT/index.html from the file system and
checks:
  1. every <img> loaded and decoded: complete and naturalWidth > 0 (the pictures are data: URIs,
     so a broken encoding shows here);
  2. every section the report promises is there, with its tables (summary, per pipeline, the
     animation, gamut, formats) and its inline SVG plots;
  3. the browser logged no console error or warning-level message about the page;
  4. a screenshot of the top of the page is written (--screenshot) and is not blank.
Exit 0 pass, 1 fail, 77 skipped (no browser or Selenium on this machine: say so).
"""
import argparse
import os
import shutil
import subprocess
import sys
import zlib


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def png_is_not_blank(path):
    """The PNG's decompressed scanlines hold more than a few distinct byte values."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return False
    pos, idat = 8, b""
    while pos + 8 <= len(data):
        length = int.from_bytes(data[pos:pos + 4], "big")
        kind = data[pos + 4:pos + 8]
        if kind == b"IDAT":
            idat += data[pos + 8:pos + 8 + length]
        pos += 12 + length
    raw = zlib.decompress(idat)
    return len(set(raw)) > 32


def make_data(source, data):
    shutil.rmtree(data, ignore_errors=True)
    for sub in ("images", "scenes", "sequence"):
        os.makedirs(os.path.join(data, sub))
    shutil.copy(os.path.join(source, "data/images/kodim01.png"), os.path.join(data, "images/kodim01.png"))
    for f in ("frame01.png", "frame02.png", "frame03.png"):
        shutil.copy(os.path.join(source, "data/sequence", f), os.path.join(data, "sequence", f))
    for f in ("whitted.json", "bounce.json"):
        shutil.copy(os.path.join(source, "data/scenes", f), os.path.join(data, "scenes", f))
    # The scenes name textures and meshes relative to themselves: copy what they use.
    for sub in ("textures", "meshes"):
        if os.path.isdir(os.path.join(source, "data", sub)):
            shutil.copytree(os.path.join(source, "data", sub), os.path.join(data, sub))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--imgtool", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--screenshot", help="where to write the screenshot (default WORK/report.png)")
    args = ap.parse_args()

    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        print("SKIP: python3-selenium is not installed (scripts/deps.sh installs it)")
        sys.exit(77)
    chromium = shutil.which("chromium")
    driver_bin = shutil.which("chromedriver")
    if not chromium or not driver_bin:
        print("SKIP: chromium or chromedriver is not installed (scripts/deps.sh installs them)")
        sys.exit(77)

    os.makedirs(args.work, exist_ok=True)
    data = os.path.join(args.work, "data")
    out = os.path.join(args.work, "out")
    make_data(args.source, data)
    shutil.rmtree(out, ignore_errors=True)
    run = subprocess.run([args.imgtool, "demo", "--data", data, "--out", out],
                         capture_output=True, text=True, timeout=1200)
    if run.returncode != 0:
        fail("imgtool demo exited %d\nstdout:\n%s\nstderr:\n%s" % (run.returncode, run.stdout, run.stderr))
    page = os.path.join(out, "index.html")
    if ("report: " + page) not in run.stdout:
        fail("the demo did not print the report's path:\n" + run.stdout)
    if not os.path.isfile(page):
        fail("no " + page)

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1700", "--hide-scrollbars"):
        options.add_argument(a)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(driver_bin), options=options)
    try:
        driver.get("file://" + os.path.abspath(page))
        state = driver.execute_script("return document.readyState")
        if state != "complete":
            fail("document.readyState is " + str(state))
        images = driver.execute_script(
            "return [...document.images].map(i => [i.alt, i.complete, i.naturalWidth, i.naturalHeight])")
        if len(images) < 20:
            fail("only %d images on the page" % len(images))
        broken = [i for i in images if not i[1] or i[2] <= 0 or i[3] <= 0]
        if broken:
            fail("%d of %d images did not load: %s" % (len(broken), len(images), broken[:5]))
        sections = driver.execute_script(
            "return [...document.querySelectorAll('section')].map(s => "
            "[s.id, s.querySelectorAll('table').length, s.querySelectorAll('svg').length])")
        found = {s[0]: (s[1], s[2]) for s in sections}
        expected = {  # id: (at least this many tables, at least this many SVG plots)
            "summary": (1, 0), "renders": (0, 0), "whitted-ray": (1, 2), "whitted-raster": (1, 2),
            "photo": (1, 2), "animation": (1, 1), "gamut": (1, 0), "formats": (2, 0)}
        for sid, (tables, svgs) in expected.items():
            if sid not in found:
                fail("section #%s is missing (found %s)" % (sid, sorted(found)))
            if found[sid][0] < tables or found[sid][1] < svgs:
                fail("section #%s has %d tables and %d plots, expected at least %d and %d"
                     % (sid, found[sid][0], found[sid][1], tables, svgs))
        rows = driver.execute_script(
            "return [...document.querySelectorAll('table')].map(t => t.tBodies[0] ? t.tBodies[0].rows.length : 0)")
        if any(r == 0 for r in rows):
            fail("a table has no rows: %s" % rows)
        logs = driver.get_log("browser")
        bad = [l for l in logs if l.get("level") in ("SEVERE", "WARNING")]
        if bad:
            fail("console messages: %s" % bad)
        shot = args.screenshot or os.path.join(args.work, "report.png")
        if not driver.save_screenshot(shot):
            fail("no screenshot")
        if not png_is_not_blank(shot):
            fail("the screenshot %s is blank" % shot)
        print("ok: %d images loaded, %d sections, %d tables, no console errors; screenshot %s"
              % (len(images), len(sections), len(rows), shot))
    finally:
        driver.quit()


if __name__ == "__main__":
    main()
