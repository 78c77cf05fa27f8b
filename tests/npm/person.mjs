// The scripted person of a sim rehearsal and of the page's browser test: drives the robot
// actor's page in Debian's headless chromium (through puppeteer-core, which downloads no
// browser). With --estop SHOT.png it first presses the emergency stop during an episode (and
// checks the page says so and refuses Reset done), screenshots the page, and releases it. Then,
// group after group, for every episode it clicks Reset done, waits for the video, and clicks
// Success or Failure as the sim's verdict says (ROBOT_DIR/pending/ep<i>/sim_verdict), then
// Publish group; it prints each group's rewards as a JSON line. --groups N stops after N groups
// (0, the default: until the page goes away). --flip-first corrects the first episode's reward
// with its flip button before publishing (a person's correction; the printed rewards say so).
// Usage: node person.mjs URL ROBOT_DIR [--estop SHOT.png] [--groups N] [--flip-first]
import fs from "node:fs";
import puppeteer from "puppeteer-core";

const [url, robotDir, ...rest] = process.argv.slice(2);
const option = (name, def) => (rest.indexOf(name) >= 0 ? rest[rest.indexOf(name) + 1] : def);
const shot = option("--estop", "");
const groups = Number(option("--groups", "0"));
const flipFirst = rest.includes("--flip-first");
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Chromium's profile is a fresh folder per run, removed when the person exits however it ends.
const profile = fs.mkdtempSync("/tmp/lfh-chromium-");
process.on("exit", () => fs.rmSync(profile, { recursive: true, force: true }));
const browser = await puppeteer.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--user-data-dir=" + profile],
});
const page = await browser.newPage();

class Gone extends Error {}
async function fail(why) {
  console.error("person: " + why);
  await browser.close();
  process.exit(1);
}
async function state() {
  try {
    return await (await fetch(url + "api/state")).json();
  } catch (e) {
    throw new Gone(String(e));
  }
}
async function waitPhase(phase, seconds) {
  for (let i = 0; i < seconds * 10; ++i) {
    const s = await state();
    if (s.phase === phase) return s;
    await sleep(100);
  }
  await fail("the page never reached phase " + phase + " (now " + (await state()).phase + ")");
}
async function click(id) {
  await page.waitForSelector("#" + id + ":not([disabled])", { timeout: 10000 });
  await page.click("#" + id);
}

// The emergency stop mid-episode: engaged, shown, Reset done refused until released.
async function emergencyStop() {
  await waitPhase("waiting_reset", 120);
  await click("reset");
  await waitPhase("running", 20);
  await sleep(300);
  await page.click("#estop");
  for (let i = 0; i < 50 && !(await state()).estop; ++i) await sleep(100);
  if (!(await state()).estop) await fail("the emergency stop did not engage");
  await page.waitForFunction(
      () => document.querySelector("#estop-state").textContent.includes("Emergency stop engaged"), { timeout: 5000 });
  await waitPhase("waiting_reset", 30);  // the aborted episode is rolled again
  if (!(await page.$eval("#reset", (b) => b.disabled))) await fail("Reset done is enabled while the stop is engaged");
  await page.screenshot({ path: shot });
  await click("release");
}

// One group: every episode reset, judged from the sim's verdict, then published.
async function judgeGroup() {
  const rewards = [];
  const k = (await waitPhase("waiting_reset", 600)).k;
  for (let i = 0; i < k; ++i) {
    await waitPhase("waiting_reset", 120);
    await click("reset");
    const r = await waitPhase("waiting_reward", 300);
    if (r.episode !== i) await fail("judging episode " + r.episode + ", expected " + i);
    await page.waitForFunction(() => document.querySelector("#video").src.includes(".mp4"), { timeout: 5000 });
    const verdict = fs.readFileSync(robotDir + "/pending/ep" + i + "/sim_verdict", "utf8").trim() === "1";
    await click(verdict ? "success" : "failure");
    rewards.push(verdict ? 1 : 0);
  }
  await waitPhase("waiting_publish", 30);
  // The page shows every reward given (its row is rebuilt when they change: click after that).
  await page.waitForFunction((k) => (document.querySelector("#rewards").textContent.match(/success|failure/g) || []).length === k,
                             { timeout: 5000 }, k);
  if (flipFirst) {
    await click("flip-0");
    for (let i = 0; i < 50 && (await state()).rewards[0] === rewards[0]; ++i) await sleep(100);
    rewards[0] = 1 - rewards[0];
    if ((await state()).rewards[0] !== rewards[0]) await fail("the flip button did not correct episode 1's reward");
    const want = rewards[0] === 1 ? "success" : "failure";
    await page.waitForFunction((w) => document.querySelector("#reward-0").textContent.includes(w), { timeout: 5000 }, want);
  }
  await click("publish");
  console.log(JSON.stringify(rewards));
}

try {
  await page.goto(url, { waitUntil: "load" });
  if (shot) await emergencyStop();
  for (let g = 0; groups === 0 || g < groups; ++g) await judgeGroup();
} catch (e) {
  if (!(e instanceof Gone) || groups !== 0) await fail(String(e));
}
await browser.close();
