// The scripted person of a sim rehearsal and of the page's browser test: drives the robot
// actor's page in Debian's headless chromium (through puppeteer-core, which downloads no
// browser). Every wait is on the page's state (the actor's /api/state), never a fixed sleep, so
// a slow machine only makes it slower.
//
// Group after group, for every episode it brings the arm home when it is away (Move home, then
// the page's confirmation), clicks Reset done, and when the episode is over clicks Success or
// Failure as the sim's verdict says (ROBOT_DIR/pending/ep<i>/sim_verdict); an episode the actor
// aborted (a stop, the watchdog) is simply rolled again. Then Publish group; it prints each
// group's rewards as a JSON line.
//   --estop SHOT.png  first presses the emergency stop during an episode, checks the page says
//                     so and refuses Reset done and Move home, screenshots it, and releases it
//   --checks          also asserts what a person relies on: the live views advance while the
//                     arm waits for the scene, a key pressed when it can do nothing is answered
//                     with the reason, and each episode's video plays (readyState >= 2, its
//                     time advancing)
//   --groups N        stop after N groups (0, the default: until the page goes away)
//   --flip-first      corrects the first episode's reward with its flip button before publishing
//   --then-offline    after the groups, waits for the page's "not answering" banner (the test
//                     then kills the actor) and checks the stop button shows it
//   --take-over       during the first episode it judges, takes the arm over (t), drives it
//                     forward with the arrow key for a moment, and gives it back (t)
// URL is the one the actor wrote to ROBOT_DIR/page_url (with its token).
// Usage: node person.mjs URL ROBOT_DIR [--estop SHOT.png] [--checks] [--groups N] [--flip-first] [--then-offline]
import fs from "node:fs";
import puppeteer from "puppeteer-core";

const [url, robotDir, ...rest] = process.argv.slice(2);
const option = (name, def) => (rest.indexOf(name) >= 0 ? rest[rest.indexOf(name) + 1] : def);
const shot = option("--estop", "");
const groups = Number(option("--groups", "0"));
const flipFirst = rest.includes("--flip-first");
const checks = rest.includes("--checks");
const thenOffline = rest.includes("--then-offline");
let takeOver = rest.includes("--take-over");
const token = new URL(url).searchParams.get("token") || "";
const api = (path) => new URL(path, url).toString();
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const LONG = 600;  // s: the longest any one wait may take on a loaded machine

// Chromium's profile is a fresh folder per run, removed when the person exits however it ends.
const profile = fs.mkdtempSync("/tmp/lfh-chromium-");
process.on("exit", () => fs.rmSync(profile, { recursive: true, force: true }));
const browser = await puppeteer.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--autoplay-policy=no-user-gesture-required",
         "--user-data-dir=" + profile],
});
const page = await browser.newPage();
page.setDefaultTimeout(LONG * 1000);

class Gone extends Error {}
async function fail(why) {
  console.error("person: " + why);
  await browser.close();
  process.exit(1);
}
async function state() {
  try {
    const r = await fetch(api("api/state"), { headers: { "X-LFH-Token": token } });
    if (!r.ok) throw new Error("HTTP " + r.status + ": " + (await r.text()));
    return await r.json();
  } catch (e) {
    throw new Gone(String(e));
  }
}
// Until `ok(state)` holds; fails naming `what` after `seconds`.
async function until(ok, what, seconds = LONG) {
  const end = Date.now() + seconds * 1000;
  let s;
  while (Date.now() < end) {
    s = await state();
    if (ok(s)) return s;
    await sleep(100);
  }
  await fail("the page never reached " + what + " (now " + (s ? s.phase : "?") + ")");
}
const waitPhase = (phase, seconds) => until((s) => s.phase === phase, "phase " + phase, seconds);
// Clicks through the DOM once the button is enabled: a click at screen coordinates misses a
// button the page is re-rendering ("Node is either not clickable").
async function click(id) {
  await page.waitForSelector("#" + id + ":not([disabled]):not([hidden])");
  await page.$eval("#" + id, (b) => b.click());
}
async function refusalShown(text) {
  await page.waitForFunction((t) => !document.querySelector("#refusal").hidden &&
                                    document.querySelector("#refusal").textContent.includes(t), { timeout: 30000 }, text);
}

// The scene for the next episode: the arm home (asked for and confirmed), then Reset done.
async function prepareScene() {
  let s = await until((s) => s.phase === "waiting_reset" && !s.estop, "the scene for an episode");
  if (!s.arm.at_home) {
    if (checks) {  // a key that can do nothing now is answered with the reason, not dropped
      await page.keyboard.press("r");
      await refusalShown("Move home first");
    }
    await click("home");
    await click("confirm-yes");
    s = await until((s) => s.phase === "waiting_reset" && s.arm.at_home, "the arm at home");
  }
  if (checks) await viewsAdvance();
  const episode = s.episode;
  await click("reset");
  return episode;
}

// While the arm waits for the scene the live views still come, at the camera's rate.
async function viewsAdvance() {
  const frame = () => page.$eval("#view-third_person", (i) => Number(i.dataset.frame || 0));
  const f0 = await frame();
  await page.waitForFunction((f) => Number(document.querySelector("#view-third_person").dataset.frame || 0) > f + 3,
                             { timeout: 60000 }, f0);
}

// The episode's video plays in the browser: decodable (readyState >= 2) and its time moving.
async function videoPlays() {
  await page.waitForFunction(() => document.querySelector("#video").src.includes(".mp4"));
  const v = await page.waitForFunction(() => {
    const el = document.querySelector("#video");
    if (el.error) return "error " + el.error.code;
    return el.readyState >= 2 && el.currentTime > 0.2 ? "playing" : false;
  }, { timeout: 60000 });
  const how = await v.jsonValue();
  if (how !== "playing") await fail("the episode's video does not play: " + how);
}

// The emergency stop mid-episode: engaged, shown, Reset done and Move home refused until released.
async function emergencyStop() {
  await prepareScene();
  await until((s) => s.phase === "running" && s.elapsed_s > 1, "an episode a second in");
  await click("estop");
  await until((s) => s.estop, "the emergency stop engaged", 30);
  await page.waitForFunction(
      () => document.querySelector("#estop-state").textContent.includes("Emergency stop engaged"));
  await until((s) => s.phase === "waiting_reset", "the aborted episode's scene");  // rolled again
  if (!(await page.$eval("#reset", (b) => b.disabled))) await fail("Reset done is enabled while the stop is engaged");
  if (!(await page.$eval("#home", (b) => b.disabled))) await fail("Move home is enabled while the stop is engaged");
  await page.screenshot({ path: shot });
  await click("release");
  await until((s) => !s.estop, "the stop released", 30);
}

// One group: every episode prepared and judged from the sim's verdict (aborted ones rolled
// again), then published.
async function judgeGroup() {
  const rewards = [];
  const k = (await until((s) => s.phase === "waiting_reset", "a group's first scene")).k;
  while (rewards.length < k) {
    const episode = await prepareScene();
    if (episode !== rewards.length) await fail("preparing episode " + episode + ", expected " + rewards.length);
    if (takeOver) {  // an intervention: the person drives for a moment, then gives the arm back
      takeOver = false;
      await until((s) => s.phase === "running", "the episode running", 60);
      await page.keyboard.press("t");
      await until((s) => s.intervening, "the person driving", 10);
      await page.keyboard.down("ArrowUp");
      await sleep(700);  // driving time (the page sends the command ten times a second)
      await page.keyboard.up("ArrowUp");
      await page.keyboard.press("t");
      await until((s) => !s.intervening || s.phase !== "running", "the policy driving again", 10);
    }
    const s = await until((s) => s.phase === "waiting_reward" || (s.phase === "waiting_reset" && s.episode === episode &&
                                                                   !s.arm.at_home),
                          "episode " + (episode + 1) + "'s end");
    if (s.phase !== "waiting_reward") continue;  // aborted: rolled again
    if (checks) await videoPlays();
    else await page.waitForFunction(() => document.querySelector("#video").src.includes(".mp4"));
    const verdict = fs.readFileSync(robotDir + "/pending/ep" + episode + "/sim_verdict", "utf8").trim() === "1";
    await click(verdict ? "success" : "failure");
    rewards.push(verdict ? 1 : 0);
  }
  await waitPhase("waiting_publish", LONG);
  // The page shows every reward given (its row is rebuilt when they change: click after that).
  await page.waitForFunction((k) => (document.querySelector("#rewards").textContent.match(/success|failure/g) || []).length === k,
                             {}, k);
  if (flipFirst) {
    await click("flip-0");
    rewards[0] = 1 - rewards[0];
    await until((s) => s.rewards[0] === rewards[0], "episode 1's corrected reward", 30);
    const want = rewards[0] === 1 ? "success" : "failure";
    await page.waitForFunction((w) => document.querySelector("#reward-0").textContent.includes(w), {}, want);
  }
  await click("publish");
  console.log(JSON.stringify(rewards));
}

try {
  await page.goto(url, { waitUntil: "load" });
  if (shot) await emergencyStop();
  for (let g = 0; groups === 0 || g < groups; ++g) await judgeGroup();
  if (thenOffline) {
    await page.waitForFunction(() => !document.querySelector("#offline").hidden &&
                                     document.querySelector("#offline").textContent.includes("NOT ANSWERING"),
                               { timeout: LONG * 1000 });
    if (!(await page.$eval("#estop", (b) => b.classList.contains("offline"))))
      await fail("the stop button does not show that the actor is unreachable");
    console.log("offline shown");
  }
} catch (e) {
  if (!(e instanceof Gone) || groups !== 0 || thenOffline) await fail(String(e));
}
await browser.close();
