# The report of a `remora paper` run in a real browser (headless Chromium): it opens with the
# summary of the paper's claims, shows the paper's figures from runs that completed, the
# per_parameter finding and the campaign figures; every figure loads (no broken image), no
# console error, no failed request; a screenshot is saved.
#
# The report is served by an HTTP server inside this test process (127.0.0.1, a free port), which
# adds one observer script at the top of report.html: it records console.error calls, script
# errors and failed loads, makes the lazy images load, waits for every image, and POSTs what it
# found back to the server. The test starts Chromium itself, in a session of its own with a
# temporary profile, bounds every wait, and kills only the processes it started.
import http.server
import json
import os
import shutil
import signal
import subprocess
import threading
import time

import pytest

from conftest import run_cli

OBSERVER = b"""<script>
(() => {
  const errors = [];
  const original = console.error;
  console.error = (...args) => { errors.push(args.map(String).join(" ")); original(...args); };
  addEventListener("error", (e) => {
    const t = e.target;
    errors.push(t && t !== window ? "failed to load " + (t.src || t.href || t.tagName)
                                  : "script error: " + e.message);
  }, true);
  addEventListener("unhandledrejection", (e) => errors.push("unhandled rejection: " + e.reason));
  addEventListener("load", async () => {
    const images = [...document.images];
    for (const img of images) img.loading = "eager";  // the report's images are lazy
    await Promise.all(images.map((img) => img.decode().catch(() => null)));
    const broken = images.filter((img) => !(img.complete && img.naturalWidth > 0))
                         .map((img) => img.getAttribute("src"));
    const sources = (selector) =>
        [...document.querySelectorAll(selector)].map((img) => img.getAttribute("src"));
    const summary = document.querySelector("#summary table");
    const first = document.querySelector("h2");
    await fetch("/__result", {method: "POST", body: JSON.stringify({
      title: document.title, images: images.length,
      sources: images.map((img) => img.getAttribute("src")), broken, errors,
      first_heading: first ? first.textContent : "",
      summary_rows: summary ? summary.querySelectorAll("tbody tr").length : 0,
      summary_text: summary ? summary.textContent : "",
      paper_figures: sources("#paper-figures img"),
      finding_figures: sources("#per-parameter img"),
      campaign_figures: sources("#campaigns img")})});
  });
})();
</script>
"""


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    pytest.fail("no Chromium on PATH: .ci/install-deps installs Debian's chromium")


class Browser:
    """One headless Chromium process group, started and killed by this test only."""

    def __init__(self, profile, *args):
        self.log = open(os.path.join(profile, "chromium.log"), "w+", encoding="utf-8")
        self.process = subprocess.Popen(
            [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--no-default-browser-check", "--disable-extensions", "--disable-sync",
             "--disable-background-networking", "--mute-audio", "--disable-breakpad",
             "--disable-crash-reporter", "--enable-logging=stderr",
             "--v=0", f"--user-data-dir={profile}", "--window-size=1280,2000", *args],
            stdout=self.log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
            start_new_session=True)  # its own process group: its children are ours to end

    def wait(self, seconds):
        return self.process.wait(timeout=seconds)

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
        try:  # the renderer, GPU and utility processes Chromium started, if any are left
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        if self.process.poll() is None:
            self.process.wait(timeout=10)
        self.log.seek(0)
        text = self.log.read()
        self.log.close()
        return text


def serve(folder, results):
    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *a, **kw):
            super().__init__(*a, directory=folder, **kw)

        def log_message(self, *a):
            pass

        def send_error(self, code, *a, **kw):
            if self.path != "/favicon.ico":  # asked for by the browser, not by the report
                results["failed_requests"].append(f"{code} {self.path}")
            super().send_error(code, *a, **kw)

        def do_GET(self):
            if self.path.split("?")[0] != "/report.html":
                return super().do_GET()
            with open(os.path.join(folder, "report.html"), "rb") as f:
                html = f.read()
            at = html.find(b"<head>")
            html = html[:at + 6] + OBSERVER + html[at + 6:] if at >= 0 else OBSERVER + html
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(html)))
            self.end_headers()
            self.wfile.write(html)

        def do_POST(self):
            body = self.rfile.read(int(self.headers.get("Content-Length", 0)))
            results["page"] = json.loads(body)
            results["done"].set()
            self.send_response(204)
            self.end_headers()

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def test_report_figures_load_in_chromium(tmp_path, remora_exe):
    out = tmp_path / "paper"
    # A campaign of 4 draws per scenario and reading: the report's every section, at test speed.
    done = run_cli(remora_exe, "paper", "--out", str(out), "--quiet", "--draws", "4",
                   timeout=600)
    assert done.returncode == 0, done.stderr
    assert (out / "report.html").is_file()
    artifacts = os.environ.get("REMORA_ARTIFACT_DIR", str(tmp_path / "artifacts"))
    os.makedirs(artifacts, exist_ok=True)

    results = {"done": threading.Event(), "failed_requests": []}
    server = serve(str(out), results)
    url = f"http://127.0.0.1:{server.server_address[1]}/report.html"
    try:
        profile = tmp_path / "profile"
        profile.mkdir()
        browser = Browser(str(profile), url)
        try:
            loaded = results["done"].wait(timeout=90)
        finally:
            log = browser.stop()
        assert loaded, f"the report did not load within 90 s; Chromium's log:\n{log[-3000:]}"

        shot = os.path.join(artifacts, "report.png")
        if os.path.exists(shot):
            os.remove(shot)
        shooter = Browser(str(profile), f"--screenshot={shot}", "--hide-scrollbars", url)
        try:
            shooter.wait(90)
        except subprocess.TimeoutExpired:
            pass
        finally:
            shot_log = shooter.stop()
    finally:
        server.shutdown()
        server.server_close()

    page = results["page"]
    assert page["images"] >= 20, page  # the figures of S1a..S3 for three controllers
    # The first screen: the summary of the paper's claims, one row per claim, with verdicts.
    assert page["first_heading"] == "The paper's claims, checked", page["first_heading"]
    assert page["summary_rows"] >= 8, page["summary_text"]
    for claim in ("S1a: K₁₁'s peak", "S1b: deviation from S1a", "S2: settling",
                  "S3: tracking", "Table 3: ∫‖σ‖ dt"):
        assert claim in page["summary_text"], claim
    assert any(v in page["summary_text"] for v in ("holds", "refuted", "depends on the reading"))
    # The paper's figures, each from runs that completed: the run's JSON says so (a comparison
    # figure, S3_tau_norm say, needs every run of its scenario to have completed).
    def completed(scenario, controller):
        with open(out / f"{scenario}_{controller}.json", encoding="utf-8") as f:
            return json.load(f)["completed"]
    from_completed = []
    for src in page["paper_figures"]:
        stem = src[:-len(".png")]
        parts = stem.split("_")
        scenario = "S1b" if parts[0] == "S1" else parts[0]
        controllers = [parts[1]] if parts[1] in ("asmc", "smc", "pd") else ["asmc", "smc", "pd"]
        if all(completed(scenario, c) for c in controllers):
            from_completed.append(src)
    assert len(from_completed) >= 11, page["paper_figures"]
    assert len(from_completed) == len(page["paper_figures"]), page["paper_figures"]
    # The per_parameter finding: the divergence at the files' seed and the campaigns' figures.
    assert "S1b_asmc_per_parameter_velocity_angular.png" in page["finding_figures"]
    assert any(s.endswith("/campaign_completion.png") for s in page["finding_figures"])
    assert any("/campaign_margin_" in s for s in page["finding_figures"])
    assert any("/campaign_box_" in s for s in page["campaign_figures"])
    html = (out / "report.html").read_text(encoding="utf-8")
    referenced = {tag.split('"')[1] for tag in html.split("<img ")[1:]}
    assert set(page["sources"]) == referenced
    assert page["broken"] == [], f"broken images: {page['broken']}"
    assert page["errors"] == [], f"console errors: {page['errors']}"
    assert results["failed_requests"] == [], results["failed_requests"]
    console = [l for l in log.splitlines() if "CONSOLE" in l and "ERROR" in l.upper()]
    assert console == [], console
    with open(shot, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", shot_log[-2000:]
    assert os.path.getsize(shot) > 20_000
    print(f"{page['images']} figures loaded; screenshot {shot}")
