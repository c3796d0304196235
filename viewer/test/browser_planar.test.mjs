// SPDX-License-Identifier: Apache-2.0
// The viewer's planar (orthographic 2-D) view in a real browser (browser_support.mjs): with a
// Robot Soccer Goal recording made by the build (HYMPO_PLANAR_RECORDING: the committed hybrid
// Goal policy of seed 2, written by ctest), the pitch and the player are drawn, the scene moves
// between the first frame and the shot, the timeline's action track shows kick-to and a shot,
// and the page logs no error. Screenshots go to HYMPO_SHOTS when it is set. Skipped like
// browser.test.mjs.
import { test } from "node:test";
import assert from "node:assert/strict";
import { writeFileSync } from "node:fs";
import { join } from "node:path";
import { changed, count, missing, openViewer, scenePixels, trackHas } from "./browser_support.mjs";

const why = missing("HYMPO_PLANAR_RECORDING");

test("the viewer draws a recorded Goal episode in 2-D, plays it and shows its action track", { skip: why || false, timeout: 120000 },
  async () => {
    const { page, errors, close } = await openViewer(process.env.HYMPO_PLANAR_RECORDING);
    try {
      // The first episode that kicks to and then shoots (the action track's two colours).
      const pick = await page.evaluate(() => {
        const v = window.hympoViewer, eps = v.rec.episodes;
        for (let k = 0; k < eps.length; ++k) {
          const c = eps[k].categorical[0];
          if (c.includes(0) && (c.includes(1) || c.includes(2))) return { k, frames: eps[k].frames, last: c[c.length - 1] };
        }
        return null;
      });
      assert.ok(pick, "an episode of the recording kicks to and then shoots");
      await page.evaluate((k) => window.hympoViewer.chooseEpisode(k), pick.k);
      const a = await scenePixels(page, 0);
      const b = await scenePixels(page, pick.frames - 1);
      if (process.env.HYMPO_SHOTS) writeFileSync(join(process.env.HYMPO_SHOTS, "goal_viewer.png"), await page.screenshot());
      const grass = (px) => count(px, (r, g, bl) => g > 90 && g > r + 30 && g > bl + 30);
      const blue = (px) => count(px, (r, g, bl) => bl > 120 && bl > r + 50 && bl > g + 20);  // the player
      assert.ok(grass(a) > 500, `the pitch is drawn (${grass(a)} green pixels)`);
      assert.ok(blue(a) > 2, `the player is drawn at frame 0 (${blue(a)} blue pixels)`);
      const moved = changed(a, b);
      assert.ok(moved > 5, `the scene moved between the first and the last frame (${moved} pixels changed)`);
      assert.ok(await trackHas(page, "#4e79a7"), "the action track shows kick-to (blue)");
      assert.ok(await trackHas(page, pick.last === 1 ? "#f28e2b" : "#59a14f"), "the action track shows the shot");
    } finally {
      await close();
    }
    assert.deepEqual(errors, [], "the page logged errors");
  });
