// Drives DIR/questionnaire/index.html in headless Chromium (playwright-core, Debian's
// /usr/bin/chromium) as a rater would: enters a rater id, answers every pair by the rule given,
// exports, and writes the downloaded answers file where asked. Prints one JSON line with what it
// saw (pair order shown, video sources, whether the Next button was disabled before answering).
//
//   node answer_questionnaire.js --page DIR/questionnaire/index.html --out ANSWERS.json
//        --rater NAME --choices '{"pair_01": "A", ...}' [--optional]
// --optional also answers the two optional questions ("B" for human likeness, "same" for
// smoothness) on every pair.
"use strict";
const path = require("path");
const { pathToFileURL } = require("url");
const { chromium } = require(path.join(__dirname, "..", "..", "tools", "node_modules", "playwright-core"));

function argument(name, fallback) {
  const at = process.argv.indexOf(name);
  if (at < 0) return fallback;
  return process.argv[at + 1];
}

async function main() {
  const page_path = path.resolve(argument("--page"));
  const out = path.resolve(argument("--out"));
  const rater = argument("--rater", "tester");
  const choices = JSON.parse(argument("--choices", "{}"));
  const optional = process.argv.includes("--optional");
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--allow-file-access-from-files", "--autoplay-policy=no-user-gesture-required"],
  });
  const report = { shown: [], sources: [], next_disabled_before_answer: [], video_errors: [] };
  try {
    const context = await browser.newContext({ acceptDownloads: true });
    const page = await context.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(pathToFileURL(page_path).href);
    const count = Number(await page.textContent("#pair-count"));
    await page.fill("#rater", rater);
    await page.click("#start");
    for (let i = 0; i < count; ++i) {
      const id = await page.getAttribute("#video", "data-pair");
      report.shown.push(id);
      report.sources.push(await page.evaluate(() => document.getElementById("video").currentSrc ||
                                                    document.getElementById("video").src));
      // The video must load from the study folder: wait for its metadata (or an error).
      const state = await page.evaluate(() => new Promise((resolve) => {
        const v = document.getElementById("video");
        if (v.readyState >= 1) return resolve({ ok: true, duration: v.duration });
        v.addEventListener("loadedmetadata", () => resolve({ ok: true, duration: v.duration }), { once: true });
        v.addEventListener("error", () => resolve({ ok: false, code: v.error && v.error.code }), { once: true });
        setTimeout(() => resolve({ ok: false, timeout: true }), 10000);
      }));
      if (!state.ok) report.video_errors.push({ id, state });
      report.next_disabled_before_answer.push(await page.isDisabled("#next"));
      const choice = choices[id] || "A";
      await page.check(`input[name="diversity"][value="${choice}"]`);
      if (optional) {
        await page.check('input[name="human_likeness"][value="B"]');
        await page.check('input[name="smoothness"][value="same"]');
      }
      await page.click("#next");
    }
    const [download] = await Promise.all([page.waitForEvent("download"), page.click("#export")]);
    report.suggested_filename = download.suggestedFilename();
    await download.saveAs(out);
    report.page_errors = errors;
  } finally {
    await browser.close();
  }
  console.log(JSON.stringify(report));
}

main().catch((error) => { console.error(error); process.exit(1); });
