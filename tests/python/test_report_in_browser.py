# The report of a `remora paper` run in a real browser (headless Chromium): every figure loads
# (no broken image), no console error, no failed request; a screenshot is saved.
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
    await fetch("/__result", {method: "POST", body: JSON.stringify({
      title: document.title, images: images.length,
      sources: images.map((img) => img.getAttribute("src")), broken, errors})});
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
