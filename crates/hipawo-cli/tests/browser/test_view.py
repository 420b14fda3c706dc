"""`hipawo view` pages in a real browser: headless Chromium driven by Selenium.

Run by `.ci/run` where Chromium and its driver are installed (Debian's `chromium` and
`chromium-driver`): `python -m pytest crates/hipawo-cli/tests/browser`. The `hipawo`
binary is `$HIPAWO` (default: target/release/hipawo), `xtask` is `$XTASK` (default:
target/release/xtask).
"""

import json
import os
import pathlib
import shutil
import subprocess
import time

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

REPO = pathlib.Path(__file__).resolve().parents[4]
HIPAWO = os.environ.get("HIPAWO", str(REPO / "target/release/hipawo"))
XTASK = os.environ.get("XTASK", str(REPO / "target/release/xtask"))
CHROMEDRIVER = shutil.which("chromedriver")

pytestmark = pytest.mark.skipif(CHROMEDRIVER is None, reason="chromedriver is not installed")


def run(*args):
    subprocess.run([*args], check=True, cwd=REPO, capture_output=True)


@pytest.fixture(scope="module")
def browser():
    options = Options()
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1200,900"]:
        options.add_argument(a)
    if shutil.which("chromium"):
        options.binary_location = shutil.which("chromium")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()


def load(browser, page):
    browser.get(page.as_uri())
    for _ in range(200):
        if browser.execute_script("return !!(window.hipawoView && window.hipawoView.ready)"):
            return browser.execute_script("return window.hipawoView")
        time.sleep(0.05)
    raise AssertionError("the page did not get ready")


def requests(browser):
    """The URLs the page asked the network for (not its own file, nor data: URLs)."""
    urls = []
    for entry in browser.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            url = message["params"]["request"]["url"]
            if not url.startswith(("file:", "data:")):
                urls.append(url)
    return urls


def state(browser):
    return browser.execute_script("return window.hipawoView")


def wait_frame(browser, before):
    for _ in range(200):
        s = state(browser)
        if s["frames"] > before:
            return s
        time.sleep(0.02)
    raise AssertionError("no frame was drawn")


@pytest.fixture(scope="module")
def figure6(tmp_path_factory):
    d = tmp_path_factory.mktemp("figure6")
    plan = d / "plan.json"
    with open(plan, "w") as f:
        subprocess.run([HIPAWO, "plan", "--goal", "Reported(cup)", "--format", "json"],
                       check=True, cwd=REPO, stdout=f)
    page = d / "view.html"
    run(HIPAWO, "view", "--world", "domains/worlds/figure6.ron", "--plan", str(plan),
        "--out", str(page))
    return page


def test_the_page_loads_from_disk_without_errors_or_network(browser, figure6):
    s = load(browser, figure6)
    assert s["nodes"] == 9 and s["drawn"]["nodes"] == 9
    severe = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert severe == [], severe
    assert requests(browser) == []


def test_toggling_a_level_changes_what_is_drawn(browser, figure6):
    s = load(browser, figure6)
    assert s["drawn"]["spaces"] == 0 and s["drawn"]["rooms"] > 0
    frames = s["frames"]
    browser.find_element(By.ID, "layer-spaces").click()
    s = wait_frame(browser, frames)
    assert s["layers"]["spaces"] and s["drawn"]["spaces"] == 3
    frames = s["frames"]
    browser.find_element(By.ID, "layer-nodes").click()
    s = wait_frame(browser, frames)
    assert s["drawn"]["nodes"] == 0


def test_selecting_a_step_highlights_its_route_and_region(browser, figure6):
    load(browser, figure6)
    steps = browser.find_elements(By.CSS_SELECTOR, ".step")
    goto_space = next(e for e in steps if e.text.startswith("GotoSpace(s2, s3)"))
    frames = state(browser)["frames"]
    goto_space.click()
    s = wait_frame(browser, frames)
    assert s["selected"] == "GotoSpace(s2, s3)"
    # Its route: n4 (the start) to n7, three nodes; its region: the nodes of s2 and s3.
    assert s["highlight"] == {"route": 3, "region": 6}
    # The highlighted stretch is drawn: the canvas has the selection's colour there.
    blue = browser.execute_script(
        """const c = document.getElementById('canvas'), g = c.getContext('2d');
           const d = g.getImageData(0, 0, c.width, c.height).data; let n = 0;
           for (let i = 0; i < d.length; i += 4)
             if (d[i] === 31 && d[i + 1] === 119 && d[i + 2] === 180) n++;
           return n;"""
    )
    assert blue > 100, blue


def test_a_large_world_loads_and_answers_a_zoom(browser, tmp_path):
    world = tmp_path / "large.hwb"
    run(XTASK, "gen-world", "--family", "lattice", "--nodes", "100000", "--seed", "3",
        "--out", str(world))
    page = tmp_path / "large.html"
    run(HIPAWO, "view", "--world", str(world), "--out", str(page))
    started = time.perf_counter()
    s = load(browser, page)
    loaded = time.perf_counter() - started
    assert s["nodes"] > 100_000
    frames = s["frames"]
    started = time.perf_counter()
    browser.execute_script(
        """const c = document.getElementById('canvas');
           c.dispatchEvent(new WheelEvent('wheel', {deltaY: -600, clientX: 400, clientY: 300,
                                                     bubbles: true, cancelable: true}));"""
    )
    s = wait_frame(browser, frames)
    zoomed = time.perf_counter() - started
    print(f"\n100,000-node world: page ready in {loaded * 1000:.0f} ms, a zoom drawn in "
          f"{zoomed * 1000:.0f} ms (the frame itself {s['lastFrameMs']:.0f} ms), "
          f"{s['drawn']['nodes']} nodes in view after it")
    assert s["drawn"]["nodes"] < s["nodes"]
