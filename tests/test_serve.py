"""`robodyn serve`: the JSON API equals the command line's JSON; limits; a real browser.

The server runs as `python -m robodyn.cli serve` in a subprocess (as a user starts it);
the browser is Debian's chromium driven by its chromedriver (nothing downloaded).
"""
import concurrent.futures
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from tools import require

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "rr_planar.yaml"
SCREENSHOT = ROOT / "docs" / "images" / "serve.png"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start(*extra):
    port = _free_port()
    proc = subprocess.Popen([sys.executable, "-m", "robodyn.cli", "serve", "--port", str(port),
                             *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    url = f"http://127.0.0.1:{port}"
    deadline = time.time() + 60
    while time.time() < deadline:
        try:
            if httpx.get(url + "/", timeout=2).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            time.sleep(0.3)
        if proc.poll() is not None:
            raise RuntimeError(proc.stderr.read().decode())
    proc.kill()
    raise RuntimeError("the server did not start")


@pytest.fixture(scope="module")
def server():
    proc, url = _start("--time-limit", "120")
    yield url
    proc.terminate()
    proc.wait(10)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "robodyn.cli", *args], capture_output=True,
                          text=True, timeout=300)


def _post(url, path, body, params=None, **kw):
    return httpx.post(url + path, params=params, content=body.encode("utf-8"), timeout=300, **kw)


def test_api_json_equals_the_command_lines(server, tmp_path):
    robot = EXAMPLE.read_text(encoding="utf-8")
    api = _post(server, "/api/derive", robot)
    assert api.status_code == 200
    cli = _cli("derive", str(EXAMPLE), "--json")
    assert api.json() == json.loads(cli.stdout)

    args = {"q": "0.3 -0.5", "qd": "1 2", "qdd": "0.5 -1"}
    api = _post(server, "/api/eval", robot, args)
    cli = _cli("eval", str(EXAMPLE), "--q", "0.3", "-0.5", "--qd", "1", "2",
               "--qdd", "0.5", "-1", "--json")
    assert api.status_code == 200 and api.json() == json.loads(cli.stdout)

    answers = "C1: m3*(-l3 + 2*d3)*d3*theta1_d\nD33: m3\nD11: Izz1\n"
    rpp = (ROOT / "examples" / "rpp_cylindrical.yaml").read_text(encoding="utf-8")
    file = tmp_path / "answers.yaml"
    file.write_text(answers, encoding="utf-8")
    cli = _cli("check", str(ROOT / "examples" / "rpp_cylindrical.yaml"), str(file), "--json",
               "--lang", "tr")
    assert cli.returncode == 1
    api = _post(server, "/api/check", json.dumps({"robot": rpp, "answers": answers}),
                {"lang": "tr"}, headers={"Content-Type": "application/json"})
    assert api.status_code == 200 and api.json() == json.loads(cli.stdout)
    assert api.json()["entries"]["C1"]["hint"].startswith("hız yerine konum")
    api = _post(server, "/api/check", rpp, {"lang": "tr", "answers": answers})
    assert api.json() == json.loads(cli.stdout)


def test_bad_input_is_400_with_the_command_lines_message(server, tmp_path):
    # a negative mass (and its value dropped: an unused value is an error of its own)
    bad = EXAMPLE.read_text(encoding="utf-8").replace("mass: m2", "mass: -2")
    bad = "\n".join(line for line in bad.splitlines() if not line.strip().startswith("m2:"))
    file = tmp_path / "robot.yaml"
    file.write_text(bad, encoding="utf-8")
    cli = _cli("derive", str(file), "--json")
    assert cli.returncode == 2
    message = cli.stderr.strip().removeprefix("robodyn: error: ").replace(str(tmp_path) + "/", "")
    api = _post(server, "/api/derive", bad)
    assert api.status_code == 400 and api.json() == {"error": message}
    assert message.startswith("robot.yaml: joint 2 (theta2)")

    robot = EXAMPLE.read_text(encoding="utf-8")
    api = _post(server, "/api/eval", robot, {"q": "1 2 3"})
    assert api.status_code == 400 and "--q: expected 2 values" in api.json()["error"]
    api = _post(server, "/api/check", robot, {"answers": "D11: 'm1*'"})
    assert api.status_code == 400 and "D11" in api.json()["error"]
    api = _post(server, "/api/derive", robot, {"method": "magic"})
    assert api.status_code == 400 and "method" in api.json()["error"]
    # a value cannot become an option of the command: -o is read as the number (-o), an error
    api = _post(server, "/api/eval", robot, {"q": "0 -o"})
    assert api.status_code == 400 and "--q value 2" in api.json()["error"]


def test_body_size_limit_time_limit_and_concurrency(tmp_path):
    proc, url = _start("--time-limit", "2", "--max-body", "20000")
    try:
        robot = EXAMPLE.read_text(encoding="utf-8")
        big = _post(url, "/api/derive", robot + "#" * 30000)
        assert big.status_code == 413 and "20000 bytes" in big.json()["error"]
        # the fully symbolic PUMA 560 by Lagrange-Euler takes far longer than 2 s
        puma = (ROOT / "src" / "robodyn" / "robot" / "library" / "puma560.yaml").read_text()
        puma = re.sub(r"\nvalues:.*", "\n", puma, flags=re.S)
        with concurrent.futures.ThreadPoolExecutor(4) as pool:
            t0 = time.perf_counter()
            slow = pool.submit(_post, url, "/api/derive", puma, {"method": "lagrange"})
            time.sleep(0.2)
            fast = [pool.submit(httpx.get, url + "/api/models", timeout=60) for _ in range(3)]
            assert all(f.result().status_code == 200 for f in fast)
            fast_done = time.perf_counter() - t0
            stopped = slow.result()
            assert stopped.status_code == 503
            assert stopped.json()["error"].startswith("stopped after 2 s")
            assert fast_done < time.perf_counter() - t0      # not queued behind the slow one
        # and the server still works after killing the job
        assert _post(url, "/api/derive", robot).status_code == 200
    finally:
        proc.terminate()
        proc.wait(10)


def test_page_is_offline(server):
    page = httpx.get(server + "/")
    assert "default-src 'self'" in page.headers["content-security-policy"]
    for path in ("/", "/static/app.js", "/static/style.css"):
        text = httpx.get(server + path).text
        assert not re.search(r"(https?:)?//[a-z0-9.-]+\.[a-z]{2,}", text, re.I), path
    assert '<textarea name="robot"' in page.text


def _browser():
    require(("chromium",), "ROBODYN_ALLOW_NO_BROWSER", "chromium chromium-driver")
    require(("chromedriver",), "ROBODYN_ALLOW_NO_BROWSER", "chromium-driver")
    os.environ["SE_AVOID_STATS"] = "true"              # no telemetry, nothing downloaded
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = shutil.which("chromium")
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run",
                "--window-size=1400,1400"):
        options.add_argument(arg)
    import tempfile
    options.add_argument(f"--user-data-dir={tempfile.mkdtemp(prefix='robodyn-chromium-')}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(shutil.which("chromedriver")), options=options)


@pytest.mark.slow
def test_in_a_real_browser(server):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support import expected_conditions as EC
    from selenium.webdriver.support.ui import Select, WebDriverWait
    driver = _browser()
    try:
        wait = WebDriverWait(driver, 240)
        driver.get(server + "/")
        wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#model option")) > 1)
        Select(driver.find_element(By.ID, "lang")).select_by_value("tr")
        assert driver.find_element(By.ID, "derive").text == "Türet"
        area = driver.find_element(By.NAME, "robot")
        area.clear()
        area.send_keys((ROOT / "examples" / "rpp_cylindrical.yaml").read_text(encoding="utf-8"))
        driver.find_element(By.ID, "derive").click()
        wait.until(EC.visibility_of_element_located((By.ID, "derivation")))
        wait.until(EC.visibility_of_element_located((By.ID, "arm-img")))
        driver.switch_to.frame(driver.find_element(By.ID, "derivation"))
        wait.until(lambda d: len(d.find_elements(By.TAG_NAME, "math")) > 20)
        text = driver.find_element(By.TAG_NAME, "body").text
        assert "Kütle matrisi" in text and "Hız bağlaşım matrisleri" in text
        driver.switch_to.default_content()

        answers = driver.find_element(By.NAME, "answers")
        answers.send_keys("C1: m3*(-l3 + 2*d3)*d3*theta1_d\nD33: m3\n")
        driver.find_element(By.ID, "check").click()
        wait.until(EC.presence_of_element_located((By.ID, "check-table")))
        rows = {r.get_attribute("data-key"): r.text for r in
                driver.find_elements(By.CSS_SELECTOR, "#check-table tr[data-key]")}
        assert "yanlış" in rows["C1"] and "hız yerine konum" in rows["C1"]
        assert "doğru" in rows["D33"]
        assert driver.find_element(By.ID, "status").text == "1 doğru, 1 yanlış"

        driver.find_element(By.ID, "q").send_keys("0.3 0.1 0.2")
        driver.find_element(By.ID, "evaluate").click()
        wait.until(lambda d: d.find_elements(By.CSS_SELECTOR, "#eval-result table"))

        SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
        driver.switch_to.frame(driver.find_element(By.ID, "derivation"))   # show formulas
        driver.execute_script("""for (const h of document.querySelectorAll('h2'))
            if (h.textContent.includes('Kütle matrisi')) { window.scrollTo(0, h.offsetTop); break; }""")
        driver.switch_to.default_content()
        driver.execute_script("window.scrollTo(0, 0)")
        driver.save_screenshot(str(SCREENSHOT))
        errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        assert errors == []
    finally:
        driver.quit()


@pytest.mark.slow
def test_report_picture_simulation_and_code_downloads(server):
    import base64
    import io
    import zipfile
    robot = EXAMPLE.read_text(encoding="utf-8")
    html = _post(server, "/api/report", robot, {"lang": "tr", "format": "html"})
    assert html.status_code == 200 and html.headers["content-type"].startswith("text/html")
    assert "<math" in html.text and "Kütle matrisi" in html.text
    md = _post(server, "/api/report", robot, {"format": "md", "download": "1"})
    assert 'filename="report.md"' in md.headers["content-disposition"]
    png = _post(server, "/api/picture", robot, {"q": "0.3 -0.5"})
    assert png.status_code == 200 and png.content.startswith(b"\x89PNG")
    sim = _post(server, "/api/simulate", robot, {"duration": "0.5", "controller": "pd-gravity",
                                                 "target": "0.5 -0.2", "trajectory": "quintic",
                                                 "animate": "1", "frames": "4"})
    assert sim.status_code == 200, sim.text
    files = sim.json()["files"]
    assert {"trajectory.csv", "positions.png", "animation.gif"} <= set(files)
    gif = base64.b64decode(files["animation.gif"].split(",", 1)[1])
    assert gif.startswith(b"GIF8")
    code = _post(server, "/api/codegen", robot, {"lang": "python"})
    assert code.status_code == 200
    names = zipfile.ZipFile(io.BytesIO(code.content)).namelist()
    assert any(name.endswith(".py") for name in names)
    assert _post(server, "/api/simulate", robot, {"duration": "1000"}).status_code == 400
