// The map editor through its real page in Debian's Chromium (puppeteer-core, no browser of its own): open the
// address `citymorph edit` prints, delete a building, set a height, keep one as drawn, move the region, draw the
// domain, export STEP and GeoJSON, stop with Ctrl-C; then `citymorph convert --edits` on the saved file must give
// the same bytes. On nyc-osm it also times edits through the page (click to redrawn map) against the target.
// Environment: CITYMORPH_TOOL, CITYMORPH_SAMPLE, CITYMORPH_SHARED_DATA, CITYMORPH_TEST_OUT (a scratch folder).
import { spawn, execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import assert from "node:assert/strict";
import puppeteer from "puppeteer-core";

const tool = process.env.CITYMORPH_TOOL;
const scratch = process.env.CITYMORPH_TEST_OUT;
const edit_ms_target = 300;  // an edit's round trip through the page (issue: at most 300 ms on nyc-osm)

function startEditor(inputs, out) {
  const proc = spawn(tool, ["edit", ...inputs, "--out-dir", out, "--port", "0", "--no-progress"], { stdio: ["ignore", "pipe", "pipe"] });
  let stdout = "", stderr = "";
  proc.stderr.on("data", d => { stderr += d; });
  const url = new Promise((resolve, reject) => {
    proc.stdout.on("data", d => {
      stdout += d;
      const m = /open (http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]+)/.exec(stdout);
      if (m) resolve(m[1]);
    });
    proc.on("exit", code => reject(new Error(`citymorph edit exited (${code}): ${stderr}`)));
  });
  const exited = new Promise(resolve => proc.on("exit", (code, signal) => resolve({ code, signal, stdout: () => stdout })));
  return { proc, url, exited };
}

// A point inside an input building of the page, and the view centred on it. The buildings kept, larger than 150 m2:
// `pick` >= 1 is the largest but `pick` - 1; a fraction below 1 the one that far through them in reading order.
async function showBuilding(page, pick) {
  return page.evaluate(k => {
    const area = b => (b.box[2] - b.box[0]) * (b.box[3] - b.box[1]);
    const list = input.filter(b => b.fates === "k" && area(b) > 150);
    const b = k < 1 ? list[Math.floor(k * list.length)] : list.sort((a, c) => area(c) - area(a) || a.id - c.id)[k - 1];
    for (let i = 1; i < 20; ++i)
      for (let j = 1; j < 20; ++j) {
        const x = b.box[0] + (b.box[2] - b.box[0]) * i / 20, y = b.box[1] + (b.box[3] - b.box[1]) * j / 20;
        if (!inside(b, x, y)) continue;
        view.cx = x; view.cy = y; view.scale = Math.max(2, 200 / Math.max(b.box[2] - b.box[0], b.box[3] - b.box[1]));
        drawMap();
        return { id: b.id, source: D.sources[b.src[0]][0] };
      }
    return null;
  }, pick);
}

async function clickMapCentre(page) {
  const box = await (await page.$("#map")).boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
}

async function editCount(page) { return page.evaluate(() => Number(document.body.dataset.edits || 0)); }

// Waits until the session answered with one edit more than `before` (or refused it: the test fails with why).
async function edited(page, before) {
  await page.waitForFunction(n => (Number(document.body.dataset.edits) === n + 1 || document.body.dataset.lastError) &&
                                  !document.body.dataset.busy, { timeout: 60000 }, before);
  assert.equal(await page.evaluate(() => document.body.dataset.lastError || ""), "", "the session refused an edit");
}

// Clicks the button and waits for the edit; the page's own measure of the round trip (request to redrawn map), ms.
async function editBy(page, button) {
  const before = await editCount(page);
  await page.click(button);
  await edited(page, before);
  return page.evaluate(() => Number(document.body.dataset.lastEditMs));
}

async function selectAndEdit(page, skip, button, fill) {
  const b = await showBuilding(page, skip);
  assert.ok(b, "no building to edit");
  await clickMapCentre(page);
  const target = await page.$eval("#edit-target", e => e.textContent);
  assert.ok(target.startsWith(b.source), `selected ${target}, not ${b.source}`);
  if (fill) await page.$eval(fill[0], (e, v) => { e.value = v; }, fill[1]);
  return { source: b.source, ms: await editBy(page, button) };
}

async function run(name, inputs, timing) {
  const out = path.join(scratch, name, "edit"), replay = path.join(scratch, name, "replay");
  fs.rmSync(path.join(scratch, name), { recursive: true, force: true });
  fs.mkdirSync(replay, { recursive: true });
  const editor = startEditor(inputs, out);
  const url = await editor.url;
  const browser = await puppeteer.launch({ executablePath: "/usr/bin/chromium", headless: true,
                                           args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"] });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1400, height: 1100 });
    const pageErrors = [];
    page.on("pageerror", e => pageErrors.push(String(e)));
    await page.goto(url);
    await page.waitForFunction(() => document.body.dataset.status === "ready");
    assert.equal(await page.$eval("#editor", e => e.hidden), false, "the editing panel is hidden");

    const deleted = await selectAndEdit(page, 1, "#do-delete");
    const height = await selectAndEdit(page, 2, "#do-height", ["#edit-height", "47.5"]);
    const kept = await selectAndEdit(page, 3, "#do-keep");
    if (timing) {  // height changes and deletions spread over the district, each a cluster re-run, timed from
                   // the click to the redrawn map
      const times = [];
      for (let k = 1; k <= 8; ++k) {
        const r = k % 2 ? await selectAndEdit(page, k / 9, "#do-height", ["#edit-height", String(20 + k)])
                        : await selectAndEdit(page, k / 9, "#do-delete");
        times.push(r.ms);
      }
      const sorted = [...times].sort((a, b) => a - b), median = sorted[Math.floor(sorted.length / 2)];
      console.log(`${name}: edit to updated map ${times.join(", ")} ms; median ${median} ms (target ${edit_ms_target} ms)`);
      assert.ok(median <= edit_ms_target, `an edit takes ${median} ms through the page, more than ${edit_ms_target} ms`);
    }

    // The region: its radius, then its centre clicked on the map (at a building, so that it keeps some).
    await showBuilding(page, 4);
    await page.evaluate(() => { view.scale = 1; drawMap(); });
    await page.$eval("#edit-radius", e => { e.value = "250"; });
    const before = await editCount(page);
    await page.click("#do-region");
    await clickMapCentre(page);
    await edited(page, before);
    const region = await page.evaluate(() => D.editor.region);
    assert.ok(region && region[2] === 250, "the region was not set");
    // The flow domain: a box dragged on the map.
    const map = await (await page.$("#map")).boundingBox(), cx = map.x + map.width / 2, cy = map.y + map.height / 2;
    const beforeDomain = await editCount(page);
    await page.click("#do-domain");
    await page.mouse.move(cx - 150, cy + 120);
    await page.mouse.down();
    await page.mouse.move(cx, cy, { steps: 4 });
    await page.mouse.move(cx + 150, cy - 120, { steps: 4 });
    await page.mouse.up();
    await edited(page, beforeDomain);
    const domain = await page.evaluate(() => D.editor.domain);
    assert.ok(domain && domain[2] > domain[0] && domain[3] > domain[1], "the domain was not set");
    console.log(`${name}: deleted ${deleted.source} (${deleted.ms} ms), height of ${height.source} (${height.ms} ms), ` +
                `kept ${kept.source} as drawn (${kept.ms} ms), region and domain moved`);

    await page.$eval("#export-names", e => { e.value = "model.step, model.geojson"; });
    await page.click("#do-export");
    await page.waitForFunction(() => document.body.dataset.exported, { timeout: 300000 });
    await page.evaluate(() => { fit(); drawMap(); });
    await page.screenshot({ path: path.join(scratch, name, "editor.png") });
    const status = await page.evaluate(() => document.body.dataset.status);
    assert.equal(await page.evaluate(() => document.body.dataset.lastError || ""), "", "an edit was refused");
    assert.deepEqual(pageErrors, []);
    assert.equal(status, "ready");
  } finally {
    await browser.close();
  }
  editor.proc.kill("SIGINT");
  const end = await editor.exited;
  assert.equal(end.code, 0, `citymorph edit did not stop cleanly (${end.code}, ${end.signal})`);
  assert.match(end.stdout(), /stopped; \d+ edits/);
  const edits = JSON.parse(fs.readFileSync(path.join(out, "edits.json"), "utf8"));
  assert.equal(edits.citymorph_edits, 1);
  for (const op of ["delete", "height", "keep", "region", "domain"]) assert.ok(edits.edits.some(e => e.op === op), `no ${op} edit saved`);

  execFileSync(tool, ["convert", ...inputs, "--edits", path.join(out, "edits.json"), "--no-progress",
                      "-o", path.join(replay, "model.step"), "-o", path.join(replay, "model.geojson")]);
  for (const file of ["model.step", "model.geojson"]) {
    const a = fs.readFileSync(path.join(out, file)), b = fs.readFileSync(path.join(replay, file));
    assert.ok(a.length > 0 && a.equals(b), `${name}: ${file} of the editor and of convert --edits differ`);
  }
  console.log(`${name}: the export and convert --edits give the same bytes (${edits.edits.length} edits)`);
}

const which = process.argv[2] || "all";
if (which === "sample" || which === "all") await run("sample", [process.env.CITYMORPH_SAMPLE], false);
if (which === "nyc-osm" || which === "all")
  await run("nyc-osm", [path.join(process.env.CITYMORPH_SHARED_DATA, "nyc-osm-valhalla/derived/nyc_osm_buildings.shp")], true);
