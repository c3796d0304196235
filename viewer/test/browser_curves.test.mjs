// SPDX-License-Identifier: Apache-2.0
// The learning-curves tab in a real browser (browser_support.mjs): three run CSV files (two
// seeds of one variant, one of another, made here) opened with ?curves=, the tab shown, the
// two groups found with the mean computed here, both groups' colours drawn on the plot, and no
// console error. A screenshot goes to HYMPO_SHOTS when it is set. Skipped like browser.test.mjs.
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { missing, openViewer } from "./browser_support.mjs";

const why = missing(null);

test("the curves tab plots seeds, their mean and spread per variant", { skip: why || false, timeout: 120000 }, async () => {
  const dir = mkdtempSync(join(tmpdir(), "hympo-curves-"));
  mkdirSync(join(dir, "goal", "runs"), { recursive: true });
  const rows = (f) => ["env_steps,eval_return", ...[1, 2, 3, 4, 5].map((k) => `${k * 1000},${f(k)}`)].join("\n") + "\n";
  writeFileSync(join(dir, "goal", "runs", "hybrid_seed1.csv"), rows((k) => k / 5));
  writeFileSync(join(dir, "goal", "runs", "hybrid_seed2.csv"), rows((k) => k / 10));
  writeFileSync(join(dir, "goal", "runs", "argmax_seed1.csv"), rows(() => -0.5));
  const files = ["hybrid_seed1", "hybrid_seed2", "argmax_seed1"].map((f) => `/data/goal/runs/${f}.csv`).join(",");
  const { page, errors, close } = await openViewer(null, { dataDir: dir, query: `?curves=${files}`, readyFlag: "hympoCurves" });
  try {
    const got = await page.evaluate(() => ({
      shown: !document.querySelector("#curveview").hidden && document.querySelector("#recview").hidden,
      groups: window.hympoCurves.groups.map((g) => ({ name: g.name, n: g.runs.length, mean: g.mean })),
    }));
    assert.ok(got.shown, "the curves tab is shown");
    assert.deepEqual(got.groups.map((g) => [g.name, g.n]), [["goal/argmax", 1], ["goal/hybrid", 2]]);
    const want = [1, 2, 3, 4, 5].map((k) => (k / 5 + k / 10) / 2);
    got.groups[1].mean.forEach((m, i) => assert.ok(Math.abs(m - want[i]) < 1e-12, `mean at ${i + 1}k: ${m}, want ${want[i]}`));
    const px = await page.evaluate(() => {
      const c = document.querySelector("#curves");
      return Array.from(c.getContext("2d").getImageData(0, 0, c.width, c.height).data);
    });
    const has = (hex) => {
      const [r, g, b] = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16));
      let n = 0;
      for (let i = 0; i < px.length; i += 4)
        n += Math.abs(px[i] - r) < 8 && Math.abs(px[i + 1] - g) < 8 && Math.abs(px[i + 2] - b) < 8 && px[i + 3] > 200 ? 1 : 0;
      return n;
    };
    // A mean line is 3 px by the plot's width (about 2,700 pixels); the legend's square is 144.
    assert.ok(has("#4e79a7") > 1000, `argmax's mean is drawn (${has("#4e79a7")} pixels of its colour)`);
    assert.ok(has("#f28e2b") > 1000, `hybrid's mean is drawn (${has("#f28e2b")} pixels of its colour)`);
    if (process.env.HYMPO_SHOTS) writeFileSync(join(process.env.HYMPO_SHOTS, "curves_viewer.png"), await page.screenshot());
  } finally {
    await close();
    rmSync(dir, { recursive: true, force: true });
  }
  assert.deepEqual(errors, [], "the page logged errors");
});
