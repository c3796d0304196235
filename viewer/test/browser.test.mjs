// SPDX-License-Identifier: Apache-2.0
// The viewer in a real browser (Debian's chromium, headless, WebGL through SwiftShader, driven
// by puppeteer-core): with a recording made by the build (HYMPO_RECORDING: the Sawyer arm's
// hybrid peg-in-hole policy, written by ctest), the scene is drawn (the peg's pixels are
// there), it moves between two playback times, the timeline's mode track shows both modes the
// recording holds, and the page logs no error. Screenshots go to HYMPO_SHOTS when it is set.
// Skipped when the browser, puppeteer-core (npm ci) or the recording is missing, unless
// HYMPO_REQUIRE_BROWSER is set (scripts/test sets it): then that is a failure.
import { test } from "node:test";
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { existsSync, readFileSync, writeFileSync } from "node:fs";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";

const here = fileURLToPath(new URL("..", import.meta.url));
const browserPath = process.env.CHROMIUM || "/usr/bin/chromium";
let puppeteer = null;
try {
  puppeteer = (await import("puppeteer-core")).default;
} catch {
  puppeteer = null;
}
const missing = !process.env.HYMPO_RECORDING ? "HYMPO_RECORDING is not set (ctest sets it)"
  : !existsSync(browserPath) ? `no browser at ${browserPath} (Debian: chromium)`
  : !puppeteer ? "puppeteer-core is not installed (cd viewer && npm ci)"
  : null;
if (missing && process.env.HYMPO_REQUIRE_BROWSER) throw new Error("the browser test cannot run: " + missing);

const TYPES = { ".html": "text/html", ".js": "text/javascript", ".mjs": "text/javascript", ".json": "application/json" };

// The viewer's folder, and the recording at /recording.json.
function serve() {
  return new Promise((resolve) => {
    const server = createServer((req, res) => {
      const url = new URL(req.url, "http://localhost");
      const path = url.pathname === "/recording.json" ? process.env.HYMPO_RECORDING
        : join(here, normalize(decodeURIComponent(url.pathname)).replace(/^(\.\.[/\\])+/, ""));
      if (!existsSync(path)) {
        res.writeHead(404);
        res.end();
        return;
      }
      res.writeHead(200, { "content-type": TYPES[extname(path)] || "application/octet-stream" });
      res.end(readFileSync(path));
    });
    server.listen(0, "127.0.0.1", () => resolve(server));
  });
}

test("the viewer draws a recorded peg insertion, plays it and shows its mode switch", { skip: missing || false, timeout: 120000 },
  async () => {
    const server = await serve();
    const port = server.address().port;
    const browser = await puppeteer.launch({
      executablePath: browserPath,
      headless: true,
      args: ["--no-sandbox", "--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--window-size=1000,700"],
    });
    const errors = [];
    try {
      const page = await browser.newPage();
      await page.setViewport({ width: 1000, height: 700 });
      page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
      page.on("pageerror", (e) => errors.push(String(e)));
      page.on("requestfailed", (r) => errors.push("request failed: " + r.url()));
      await page.goto(`http://127.0.0.1:${port}/index.html?file=/recording.json`);
      await page.waitForFunction(() => window.hympoViewer && window.hympoViewer.ready, { timeout: 60000 });
      // The peg's colour (the first body's palette entry, orange) among the scene's pixels, and
      // the pixels of the scene at two frames.
      const sample = async (frame) => {
        await page.evaluate((f) => window.hympoViewer.show(f), frame);
        await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
        if (process.env.HYMPO_SHOTS) {
          writeFileSync(join(process.env.HYMPO_SHOTS, `peg_frame${frame}.png`), await page.screenshot());
        }
        return page.evaluate(() => {
          const src = document.querySelector("#scene canvas");
          const c = document.createElement("canvas");
          c.width = 200;
          c.height = 120;
          const g = c.getContext("2d");
          g.drawImage(src, 0, 0, c.width, c.height);
          return Array.from(g.getImageData(0, 0, c.width, c.height).data);
        });
      };
      const a = await sample(0), b = await sample(150);
      const orange = (px) => {
        let n = 0;
        for (let i = 0; i < px.length; i += 4) {
          const [r, g, bl] = [px[i], px[i + 1], px[i + 2]];
          if (r > 90 && r > g + 25 && g > bl + 15) ++n;  // warm: the peg's orange under the lights
        }
        return n;
      };
      assert.ok(orange(a) > 20, `the peg is drawn at frame 0 (${orange(a)} orange pixels)`);
      assert.ok(orange(b) > 5, `the peg is drawn at frame 150 (${orange(b)} orange pixels)`);
      let changed = 0;
      for (let i = 0; i < a.length; i += 4)
        changed += Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 40 ? 1 : 0;
      assert.ok(changed > 20, `the scene moved between frames 0 and 150 (${changed} pixels changed)`);
      // The mode track (the timeline's first row): both modes' colours along it, as the file holds.
      const track = await page.evaluate(() => {
        const c = document.querySelector("#timeline"), g = c.getContext("2d");
        const y = Math.round(12 * devicePixelRatio);
        return Array.from(g.getImageData(0, y, c.width, 1).data);
      });
      const has = (hex) => {
        const [r, g, bl] = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
        for (let i = 0; i < track.length; i += 4)
          if (Math.abs(track[i] - r) < 6 && Math.abs(track[i + 1] - g) < 6 && Math.abs(track[i + 2] - bl) < 6) return true;
        return false;
      };
      const modes = await page.evaluate(() => {
        const e = window.hympoViewer.rec.episodes[0].categorical[0];
        return [...new Set(e)].sort();
      });
      assert.deepEqual(modes, [0, 1], "the recording holds both modes in episode 1");
      assert.ok(has("#4e79a7"), "the mode track shows coarse (blue)");
      assert.ok(has("#f28e2b"), "the mode track shows fine (orange)");
      if (process.env.HYMPO_SHOTS) writeFileSync(join(process.env.HYMPO_SHOTS, "peg_viewer.png"), await page.screenshot());
    } finally {
      await browser.close();
      server.close();
    }
    assert.deepEqual(errors, [], "the page logged errors");
  });
