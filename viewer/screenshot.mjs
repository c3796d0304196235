// SPDX-License-Identifier: Apache-2.0
// A screenshot of the viewer with a recording loaded, in headless chromium (the browser tests'
// set-up, test/browser_support.mjs):
//   node viewer/screenshot.mjs RECORDING.json OUT.png [EPISODE [FRAME]]
// EPISODE counts from 1 (default 1); FRAME from 0 (default: the last). Prints what it shows.
import { writeFileSync } from "node:fs";
import { openViewer, scenePixels } from "./test/browser_support.mjs";

const [file, out, episode = "1", frame] = process.argv.slice(2);
if (!file || !out) {
  console.error("usage: node viewer/screenshot.mjs RECORDING.json OUT.png [EPISODE [FRAME]]");
  process.exit(2);
}
const { page, errors, close } = await openViewer(file);
try {
  const frames = await page.evaluate((k) => {
    window.hympoViewer.chooseEpisode(k);
    return window.hympoViewer.rec.episodes[k].frames;
  }, Number(episode) - 1);
  const f = frame === undefined ? frames - 1 : Number(frame);
  await scenePixels(page, f);
  writeFileSync(out, await page.screenshot());
  console.log(`${out}: ${file}, episode ${episode}, frame ${f} of ${frames}`);
} finally {
  await close();
}
if (errors.length) {
  console.error("the page logged errors:\n" + errors.join("\n"));
  process.exit(1);
}
