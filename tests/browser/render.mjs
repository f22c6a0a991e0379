// Renders tipoff report pages in headless Chromium and prints what it saw, one JSON line per
// page: the console errors and failed requests, how much of a laptop-sized screenshot is ink,
// whether the page fits a laptop screen and a printed page without scrolling sideways, its text,
// and what the first contour chart's readout says with the pointer over one of its cells.
// tests/report_pages.rs runs it and judges what it prints.
//
//   node render.mjs CHROMIUM SHOTS_DIR URL...   (SHOTS_DIR: where screenshots go, or "-")

import { chromium } from "playwright-core";

const [executablePath, shots, ...urls] = process.argv.slice(2);
// As root on a machine with a closed network: no sandbox, no GPU, no background connections.
const browser = await chromium.launch({
  executablePath,
  args: [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
  ],
});

// The share of a PNG's pixels that are not white, and how many colours it has (up to 1000).
async function ink(png) {
  const page = await browser.newPage();
  const seen = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const canvas = document.createElement("canvas");
    canvas.width = img.width;
    canvas.height = img.height;
    const ctx = canvas.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, img.width, img.height).data;
    let inked = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) inked += 1;
      if (colours.size < 1000) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    return { fraction: inked / (d.length / 4), colours: colours.size };
  }, png.toString("base64"));
  await page.close();
  return seen;
}

for (const [k, url] of urls.entries()) {
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push("console: " + m.text());
  });
  page.on("pageerror", (e) => errors.push("page error: " + String(e)));
  page.on("requestfailed", (r) => errors.push("request failed: " + r.url()));
  page.on("request", (r) => {
    if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) {
      errors.push("network request: " + r.url());
    }
  });
  await page.goto(url, { waitUntil: "load" });
  const shot = await page.screenshot();
  if (shots !== "-") await page.screenshot({ path: `${shots}/page-${k}.png`, fullPage: true });
  const laptop = await page.evaluate(() => document.documentElement.scrollWidth);
  let readout = null;
  const figure = page.locator("figure.contour").first();
  if ((await page.locator("figure.contour").count()) > 0) {
    const cells = figure.locator("rect.cell");
    const n = await cells.count();
    // A cell near the middle of the grid, pointed at as a user would.
    const cell = cells.nth(Math.floor(n / 2));
    await cell.scrollIntoViewIfNeeded();
    const box = await cell.boundingBox();
    const before = await figure.locator("output.readout").textContent();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    readout = {
      cells: n,
      before,
      title: await cell.locator("title").textContent(),
      shown: await figure.locator("output.readout").textContent(),
    };
    if (shots !== "-") await figure.screenshot({ path: `${shots}/readout-${k}.png` });
  }
  await page.emulateMedia({ media: "print" });
  const print = await page.evaluate(() => document.documentElement.scrollWidth);
  const text = await page.locator("body").innerText();
  console.log(
    JSON.stringify({ url, errors, ink: await ink(shot), laptop, print, readout, text }),
  );
  await page.close();
}
await browser.close();
