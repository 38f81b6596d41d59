// The expert page in a real Chromium against a real `kenning serve`
// (issue 7, "Acceptance"). Run from ctest (tests/CMakeLists.txt) or by hand:
//
//   node tests/web/web_test.mjs            # KENNING_BINARY_DIR=build by default
//
// Exits 77 (ctest SKIP_RETURN_CODE) without chromium, without the npm
// packages (scripts/setup installs them), without the kenning binary's
// `serve`, or without the shared scene15 images. Screenshots of every view
// go to $KENNING_BINARY_DIR/web-artifacts/.
import {spawn, spawnSync} from 'node:child_process';
import {createRequire} from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

import {
  assert, assertNoInjection, freePort, sleep, view, viewReady as viewReadyWith,
} from './page_checks.mjs';
import {references} from './references.mjs';

const SKIP = 77;
const here = path.dirname(fileURLToPath(import.meta.url));
const source = process.env.KENNING_SOURCE_DIR || path.resolve(here, '../..');
const binaryDir = process.env.KENNING_BINARY_DIR || path.join(source, 'build');
const kenning = process.env.KENNING_BIN || path.join(binaryDir, 'kenning');
const shared = process.env.KENNING_SHARED || path.resolve(source, '../shared');
const chromiumPath = process.env.KENNING_CHROMIUM || '/usr/bin/chromium';
const npmDir = process.env.KENNING_WEB_NPM || path.join(source, 'var/web-npm');
const artifacts = process.env.KENNING_WEB_ARTIFACTS || path.join(binaryDir, 'web-artifacts');
const scene15 = path.join(shared, 'datasets/scene15');

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(SKIP);
}

if (!fs.existsSync(chromiumPath)) skip(`no chromium at ${chromiumPath} (apt-get install chromium)`);
if (!fs.existsSync(path.join(scene15, 'test/forest'))) skip(`no scene15 images under ${shared}`);
if (!fs.existsSync(kenning)) skip(`no kenning binary at ${kenning}`);
let chromium;
try {
  chromium = createRequire(path.join(npmDir, 'package.json'))('playwright-core').chromium;
} catch (e) {
  skip(`playwright-core is not installed in ${npmDir} (scripts/setup installs it)`);
}
const serveHelp = spawnSync(kenning, ['serve', '--help'], {encoding: 'utf8'});
const hasFlag = (flag) => (serveHelp.stdout || '').includes(flag);
if (serveHelp.status !== 0 || !hasFlag('--listen')) skip('this kenning binary has no `serve` command yet');
if (!fs.existsSync(path.join(source, 'web/vendor/uPlot.esm.js'))) {
  skip('web/vendor/ is empty (scripts/setup copies the vendored libraries)');
}

// ---------------------------------------------------------------- helpers
let passed = 0;
let failed = 0;
const failures = [];
async function check(name, fn) {
  try {
    await fn();
    passed++;
    console.log(`ok - ${name}`);
  } catch (e) {
    failed++;
    failures.push(name);
    console.log(`not ok - ${name}\n  ${String(e && e.stack || e).split('\n').slice(0, 6).join('\n  ')}`);
  }
}

function run(args) {
  const r = spawnSync(kenning, args, {encoding: 'utf8'});
  if (r.status !== 0) throw new Error(`kenning ${args.join(' ')}: ${r.stderr || r.stdout}`);
  return r.stdout.trim();
}

function image(cls, index) {
  const dir = path.join(scene15, 'test', cls);
  const files = fs.readdirSync(dir).filter((f) => f.endsWith('.jpg')).sort();
  return fs.readFileSync(path.join(dir, files[index % files.length]));
}

// ----------------------------------------------------------------- server
const data = fs.mkdtempSync(path.join(os.tmpdir(), 'kenning-web-'));
const port = await freePort();
const base = `http://127.0.0.1:${port}`;
const refs = references(run, scene15, binaryDir);
const args = ['serve', '--listen', `127.0.0.1:${port}`, '--data', data];
if (hasFlag('--web')) args.push('--web', path.join(source, 'web'));
if (hasFlag('--references')) args.push('--references', refs);
const vectors = path.join(source, 'var/vectors/wink-100d.kvec');
if (hasFlag('--vectors') && fs.existsSync(vectors)) args.push('--vectors', vectors);
if (hasFlag('--embedder')) args.push('--embedder', 'mobilenetv2');
if (process.env.KENNING_WEB_SERVE_ARGS) args.push(...process.env.KENNING_WEB_SERVE_ARGS.split(' '));

// Tokens first, so the server (which may print an admin token on an empty
// store) starts on a store that already has them.
fs.mkdirSync(data, {recursive: true});
const XSS_ROBOT = '<img src=x onerror=alert("robot")>';
const token = (role, name) => run(['token', 'create', '--data', data, '--role', role, '--name', name]);
const tokens = {
  expert: token('expert', 'alice'),
  expert2: token('expert', 'bob'),
  auditor: token('auditor', 'audrey'),
  admin: token('admin', 'root'),
  r1: token('robot', 'r1'),
  r2: token('robot', 'r2'),
};
let xssRobotToken = null;
let xssRobotRefusal = '';
try { xssRobotToken = token('robot', XSS_ROBOT); } catch (e) { xssRobotRefusal = e.message.trim(); }

console.log(`# kenning ${args.join(' ')}`);
const server = spawn(kenning, args, {stdio: ['ignore', 'pipe', 'pipe']});
let serverLog = '';
server.stdout.on('data', (d) => { serverLog += d; });
server.stderr.on('data', (d) => { serverLog += d; });
let exited = false;
server.on('exit', () => { exited = true; });

async function api(method, p, tok, body, headers = {}) {
  const init = {method, headers: {Authorization: `Bearer ${tok}`, ...headers}};
  if (body instanceof Buffer) init.body = body;
  else if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  const r = await fetch(base + p, init);
  const text = await r.text();
  let json = null;
  try { json = JSON.parse(text); } catch (_) { /* not JSON */ }
  return {status: r.status, json, text};
}

async function assess(robotToken, robot, img, session = 'drive-1') {
  const r = await api('POST', `/v1/assess?robot=${encodeURIComponent(robot)}&session=${session}`,
      robotToken, img, {'Content-Type': 'image/jpeg'});
  assert(r.status === 200, `assess ${robot}: HTTP ${r.status} ${r.text}`);
  return r.json;
}

let browser = null;
async function shutdown(code) {
  if (browser) await browser.close().catch(() => {});
  if (!exited) {
    server.kill('SIGTERM');
    for (let i = 0; i < 50 && !exited; i++) await sleep(100);
    if (!exited) server.kill('SIGKILL');
  }
  if (code !== 0) console.log(`# server log (last 3000 chars):\n${serverLog.slice(-3000)}`);
  fs.rmSync(data, {recursive: true, force: true});
  process.exit(code);
}

for (let i = 0; ; i++) {
  if (exited) {
    console.log(`not ok - kenning serve exited:\n${serverLog}`);
    await shutdown(1);
  }
  try {
    const r = await fetch(`${base}/readyz`);
    if (r.status === 200) break;
  } catch (_) { /* not listening yet */ }
  if (i > 1200) { console.log('not ok - kenning serve was not ready in 120 s'); await shutdown(1); }
  await sleep(100);
}

// ---------------------------------------------------------------- browser
fs.mkdirSync(artifacts, {recursive: true});
browser = await chromium.launch({executablePath: chromiumPath, headless: true,
  args: ['--no-sandbox']});

// Every page records dialogs (a script that ran), uncaught errors and console
// errors (a CSP violation is one); failed-resource lines for the API's own
// 4xx answers (422 parse errors, 409 conflicts) are expected and ignored.
const incidents = [];
async function openPage(tok, viewport = {width: 1280, height: 800}) {
  const context = await browser.newContext({viewport, acceptDownloads: true});
  const page = await context.newPage();
  page.on('dialog', async (d) => {
    incidents.push(`dialog ${d.type()}: ${d.message()}`);
    await d.dismiss().catch(() => {});
  });
  page.on('pageerror', (e) => incidents.push(`page error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (/Failed to load resource/.test(m.text())) return;
    incidents.push(`console error: ${m.text()}`);
  });
  await page.goto(base + '/');
  await page.fill('#token', tok);
  await page.click('#sign-in-form button[type=submit]');
  await page.waitForSelector('#who:not([hidden])', {timeout: 10000});
  return page;
}

// viewReady (tests/web/page_checks.mjs) with the expert token.
async function viewReady(page, id) {
  return viewReadyWith(page, id, async (p) => {
    const r = await api('GET', p, tokens.expert);
    assert(r.status === 200, `GET ${p}: HTTP ${r.status} ${r.text}`);
    return r.json;
  });
}

async function shot(page, name) {
  await page.screenshot({path: path.join(artifacts, `${name}.png`), fullPage: true});
}

const NATURAL = new Set(['coast', 'forest', 'mountain', 'opencountry']);

try {
  const page = await openPage(tokens.expert);

  await check('sign-in shows the name and role', async () => {
    const who = await page.textContent('#who-text');
    assert(who.includes('alice') && who.includes('expert'), `who: ${who}`);
  });

  // The default method lets an answer "not competent" cover its environment
  // (the environment overlap stops the robot there), while going on needs a
  // frame near a competent one: the page's answer stops the next kitchen photo.
  await check('an unknown frame raises a prompt live; the answer makes the next similar frame known',
      async () => {
        await view(page, 'inbox');
        await page.waitForSelector('#live.open', {timeout: 10000});
        const a = await assess(tokens.r1, 'r1', image('kitchen', 0));
        assert(a.action === 'ask_human' && a.prompt, `first kitchen frame: ${a.action}`);
        const card = `li[data-prompt-id="${a.prompt.id}"]`;
        await page.waitForSelector(card, {timeout: 10000});
        await page.waitForSelector(`${card} .thumb img[src^="blob:"]`, {timeout: 10000});
        await shot(page, 'inbox');
        await page.fill(`${card} textarea[name=comment]`, 'a kitchen: not for this detector');
        await page.click(`${card} button[name=not-competent]`);
        await page.waitForSelector(card, {state: 'detached', timeout: 10000});
        const b = await assess(tokens.r1, 'r1', image('kitchen', 1));
        assert(b.action === 'request_assistance' && b.known.p >= b.known.threshold,
            `next kitchen frame: action ${b.action}, P(known) ${b.known.p} (threshold ${b.known.threshold})`);
      });

  await check('a wrong answer is retracted from the page; the frame is asked again', async () => {
    // A session of its own: right after the kitchen's stop a frame nobody
    // knows could keep the stop (the stop hold).
    const a = await assess(tokens.r1, 'r1', image('coast', 0), 'drive-retract');
    assert(a.action === 'ask_human' && a.prompt, `first coast frame: ${a.action}`);
    const answered = await api('POST', `/v1/prompts/${a.prompt.id}/answer`, tokens.expert,
        {competent: true, comment: 'by mistake'});
    assert(answered.status === 200, `answer: ${answered.status} ${answered.text}`);
    const wrong = await assess(tokens.r1, 'r1', image('coast', 0), 'drive-retract');
    assert(wrong.action === 'continue', `after the wrong answer: ${wrong.action}`);
    await view(page, 'inbox');
    const item = `#answered-list li[data-answered-id="${a.prompt.id}"]`;
    await page.waitForSelector(item, {timeout: 10000});
    await page.click(`${item} button[name=retract]`);
    await page.waitForSelector(item, {state: 'detached', timeout: 10000});
    // The prompt waits again, as a card with its two answers.
    await page.waitForSelector(`#prompt-list li[data-prompt-id="${a.prompt.id}"]`,
        {timeout: 10000});
    const again = await assess(tokens.r1, 'r1', image('coast', 0), 'drive-retract');
    assert(again.action === 'ask_human' && again.prompt && again.prompt.id === a.prompt.id,
        `after the retraction: ${again.action}, prompt ${again.prompt && again.prompt.id}`);
    const rows = (await api('GET', '/v1/audit?action=prompt.retract', tokens.auditor)).json.rows;
    assert(rows.length === 1 && rows[0].details.before.competent === true,
        `retraction audit rows: ${JSON.stringify(rows)}`);
    // Answered again (not competent), it leaves the inbox as before.
    await page.click(`#prompt-list li[data-prompt-id="${a.prompt.id}"] button[name=not-competent]`);
    await page.waitForSelector(`#prompt-list li[data-prompt-id="${a.prompt.id}"]`,
        {state: 'detached', timeout: 10000});
  });

  let statementId = null;
  await check('"not competent in nature": live parse, preview ranks natural environments first, save',
      async () => {
        // The default graph seeded on first start says which scenes are
        // natural (the word vectors alone put "living room" near "nature").
        const graph = (await api('GET', '/v1/concepts', tokens.expert)).json;
        const nature = graph.concepts.find((x) => x.name === 'nature');
        assert(nature, 'the default graph has no "nature" concept');
        for (const env of NATURAL) {
          const c = graph.concepts.find((x) => x.name === env);
          assert(c, `no concept for the reference environment ${env}`);
          assert(graph.relations.some((r) => r.from === c.id && r.to === nature.id &&
              r.type === 'is_a'), `${env} is not is_a nature in the default graph`);
        }
        await view(page, 'statements');
        await page.fill('#statement-text', 'not competent in nature');
        await page.waitForSelector('#parse-result.ok', {timeout: 10000});
        await page.click('#statement-form button[name=preview]');
        await page.waitForSelector('#preview-table tbody tr', {timeout: 20000});
        const top = await page.$$eval('#preview-table tbody tr td.env',
            (cells) => cells.slice(0, 3).map((c) => c.textContent));
        assert(top.length === 3 && top.every((e) => NATURAL.has(e)), `top 3: ${top.join(', ')}`);
        const acts = await page.textContent('#preview-acts');
        assert(/send [1-9]\d* of \d+ reference images to request_assistance/.test(acts),
            `preview summary: ${acts}`);
        assert(!(await page.$('#preview-warning')), 'a warning for a statement that acts');
        await shot(page, 'statements-preview');
        await page.click('#statement-form button[name=save]');
        await page.waitForSelector('#statement-list td.text', {timeout: 10000});
        const list = await api('GET', '/v1/statements', tokens.expert);
        const s = list.json.statements.find((x) => x.text === 'not competent in nature');
        assert(s, 'the statement was not saved');
        statementId = s.id;
      });

  await check('a parse error shows the problem detail and the accepted forms inline', async () => {
    await page.fill('#statement-text', 'robots dream of electric sheep');
    await page.waitForSelector('#parse-result.error', {timeout: 10000});
    const text = await page.textContent('#parse-result');
    assert(text.length > 10, `parse error text: ${text}`);
    assert(await page.$('#parse-result ul.forms li'), 'no accepted forms listed');
    await shot(page, 'statements-parse-error');
    await page.fill('#statement-text', '');
  });

  await check('a forest frame gets request_assistance and the timeline shows it', async () => {
    const a = await assess(tokens.r2, 'r2', image('forest', 3));
    assert(a.action === 'request_assistance', `forest frame: ${a.action} (${JSON.stringify(a.expert)})`);
    await view(page, 'robots');
    await page.click('#robot-list tr[data-robot="r2"] button[name=pick-robot]');
    await page.waitForSelector('#timeline-table tr[data-action="request_assistance"]', {timeout: 10000});
    await page.waitForSelector('#timeline-chart .uplot canvas', {timeout: 10000});
    // Live: another frame appears without a reload.
    const before = await page.$$eval('#timeline-table tbody tr', (r) => r.length);
    await assess(tokens.r2, 'r2', image('mountain', 2));
    await page.waitForFunction((n) => document.querySelectorAll('#timeline-table tbody tr').length > n,
        before, {timeout: 10000});
    await shot(page, 'robots');
  });

  await check('a stale edit shows the conflict with both versions', async () => {
    assert(statementId, 'no statement to edit');
    await view(page, 'statements');
    await page.click(`#statement-list tr[data-statement-id="${statementId}"] button[name=edit]`);
    await page.waitForFunction(() => document.querySelector('#editor-title').textContent.includes('Edit'));
    const current = await api('GET', `/v1/statements/${statementId}`, tokens.expert2);
    const theirs = await api('PUT', `/v1/statements/${statementId}`, tokens.expert2,
        {text: 'not competent in forest', version: current.json.version});
    assert(theirs.status === 200, `bob's edit: ${theirs.status} ${theirs.text}`);
    await page.fill('#statement-text', 'not competent in mountains');
    await page.click('#statement-form button[name=save]');
    await page.waitForSelector('#conflict:not([hidden])', {timeout: 10000});
    const mine = await page.textContent('#conflict .version.mine');
    const other = await page.textContent('#conflict .version.theirs');
    assert(mine.includes('not competent in mountains'), `mine: ${mine}`);
    assert(other.includes('not competent in forest') && other.includes('bob'), `theirs: ${other}`);
    await shot(page, 'statements-conflict');
    await page.click('#conflict button[name=keep-theirs]');
  });

  await check('knowledge graph: add concepts and a relation, a cycle is refused with the reason',
      async () => {
        await view(page, 'graph');
        for (const name of ['hayfield', 'paddock']) {
          await page.fill('#concept-form input[name=name]', name);
          await page.click('#concept-form button[type=submit]');
          await page.waitForSelector(`#concept-list td:text-is("${name}")`, {timeout: 10000});
        }
        const relate = async (from, to) => {
          await page.selectOption('#relation-form select[name=from]', {label: from});
          await page.selectOption('#relation-form select[name=type]', 'is_a');
          await page.selectOption('#relation-form select[name=to]', {label: to});
          await page.click('#relation-form button[type=submit]');
          await page.waitForSelector('#relation-form .status:not([hidden])', {timeout: 10000});
          return page.textContent('#relation-form .status');
        };
        const first = await relate('hayfield', 'paddock');
        assert(/Added/.test(first), `hayfield is_a paddock: ${first}`);
        await page.waitForSelector('#relation-list td:text-is("paddock")', {timeout: 10000});
        await page.evaluate(() => document.querySelector('#relation-form .status').hidden = true);
        const second = await relate('paddock', 'hayfield');
        assert(await page.$('#relation-form .status.error'), `no error for the cycle: ${second}`);
        assert(/cycle/i.test(second), `the refusal names no cycle: ${second}`);
        await page.selectOption('#graph-center', {label: 'hayfield'});
        // The drawing around hayfield, not the one before it still on the page.
        await page.waitForFunction(() => {
          const center = document.querySelector('#graph-drawing svg g.node.center title');
          return center !== null && center.textContent === 'hayfield';
        }, null, {timeout: 10000});
        const labels = await page.$$eval('#graph-drawing .node-label', (t) => t.map((x) => x.textContent));
        assert(labels.includes('paddock'), `drawing labels: ${labels.join(', ')}`);
        await shot(page, 'graph');
      });

  await check('embedding map draws references and frames', async () => {
    await view(page, 'map');
    await page.waitForSelector('#map-drawing svg circle.ref', {timeout: 10000});
    await page.waitForSelector('#map-drawing svg circle.frame', {timeout: 10000});
    await shot(page, 'map');
  });

  await check('a prompt past its skill\'s timeout is marked in the inbox; about lists the settings',
      async () => {
        const made = await api('POST', '/v1/skills', tokens.expert, {name: 'inspection'});
        assert(made.status === 201, `skill: ${made.status} ${made.text}`);
        const set = await api('PATCH', '/v1/skills/inspection/settings', tokens.admin,
            {version: made.json.version, prompt_timeout_s: 2});
        assert(set.status === 200, `settings: ${set.status} ${set.text}`);
        const r = await api('POST', '/v1/assess?robot=r1&session=inspect&skill=inspection',
            tokens.r1, image('office', 0), {'Content-Type': 'image/jpeg'});
        assert(r.status === 200 && r.json.action === 'ask_human' && r.json.prompt,
            `inspection frame: ${r.status} ${r.text}`);
        assert(r.json.versions.settings.includes('prompt_timeout_s=2'),
            `versions.settings: ${r.json.versions.settings}`);
        await view(page, 'inbox');
        const card = `li[data-prompt-id="${r.json.prompt.id}"]`;
        await page.waitForSelector(`${card} .deadline`, {timeout: 10000});
        await page.waitForSelector(`${card}.timed-out`, {timeout: 10000});
        const text = await page.textContent(`${card} .deadline`);
        assert(text.includes('timed out') && text.includes('request_assistance'), `deadline: ${text}`);
        await shot(page, 'inbox-timed-out');
        await page.click(`${card} button[name=competent]`);
        await page.waitForSelector(card, {state: 'detached', timeout: 10000});
        await view(page, 'about');
        const row = '#skills-table tr[data-skill="inspection"]';
        await page.waitForSelector(row, {timeout: 10000});
        const timeout = await page.textContent(`${row} td[data-key="prompt_timeout_s"]`);
        assert(timeout.includes('2') && timeout.includes('(set)'), `timeout cell: ${timeout}`);
      });

  await check('about shows the calibration histogram with S* marked', async () => {
    await view(page, 'about');
    await page.waitForSelector('#about-body svg.histogram rect.bar', {state: 'attached', timeout: 10000});
    await page.waitForSelector('#s-star-marker', {timeout: 10000});
    await shot(page, 'about');
  });

  // ---------------------------------------------------------------- XSS
  const PAYLOADS = [
    '<img src=x onerror=alert("img")>',
    '<script>alert("script")</script>',
    '<a href="javascript:alert(\'link\')">click me</a>',
    '<svg onload=alert("svg")></svg>',
    '"><iframe src="javascript:alert(\'iframe\')"></iframe>',
    '{{constructor.constructor(\'alert("tpl")\')()}}',
  ];
  await check('XSS payloads in statements, comments, concepts and robot ids run no script', async () => {
    // Every payload must be stored and shown, or there is nothing to test.
    assert(xssRobotToken, `a robot named ${XSS_ROBOT} was refused: ${xssRobotRefusal}`);
    // Through the API: concepts, statements, a robot id and its prompt.
    for (const [i, p] of PAYLOADS.entries()) {
      const c = await api('POST', '/v1/concepts', tokens.expert, {name: `x${i} ${p}`});
      assert(c.status === 201, `concept x${i} ${p}: HTTP ${c.status} ${c.text}`);
      const s = await api('POST', '/v1/statements', tokens.expert, {text: `not competent in ${p}`});
      assert(s.status === 201, `statement about ${p}: HTTP ${s.status} ${s.text}`);
    }
    const a = await assess(xssRobotToken, XSS_ROBOT, image('store', 4), 'drive-x');
    assert(a.prompt, `the first frame of robot ${XSS_ROBOT} raised no prompt (${a.action})`);
    const xssPrompt = a.prompt.id;
    // Through the page: statements typed into the editor, a comment typed
    // into the inbox, a concept name typed into the form.
    await view(page, 'statements');
    if (await page.isVisible('#statement-form button[name=cancel]')) {
      await page.click('#statement-form button[name=cancel]');
    }
    const typed = [];  // ids; "competent in", unlike the API's, so none is a duplicate
    for (const p of PAYLOADS) {
      await page.evaluate(() => { document.querySelector('#statement-form .status').hidden = true; });
      await page.fill('#statement-text', `competent in ${p}`);
      await page.click('#statement-form button[name=save]');
      await page.waitForSelector('#statement-form .status:not([hidden])', {timeout: 10000});
      const saved = await page.textContent('#statement-form .status.ok');
      const id = /Added statement (\d+)/.exec(saved || '');
      assert(id, `the page did not save "competent in ${p}": ${await page.textContent('#statement-form .status')}`);
      typed.push(Number(id[1]));
    }
    await shot(page, 'xss-statements');
    await view(page, 'graph');
    await page.fill('#concept-form input[name=name]', PAYLOADS[0]);
    await page.click('#concept-form button[type=submit]');
    await page.waitForSelector('#concept-form .status:not([hidden])', {timeout: 10000});
    assert(await page.$('#concept-form .status.ok'),
        `the page did not add the concept ${PAYLOADS[0]}: ${await page.textContent('#concept-form .status')}`);
    await view(page, 'inbox');
    const card = `li[data-prompt-id="${xssPrompt}"]`;
    await page.waitForSelector(card, {timeout: 10000});
    const robotText = await page.textContent(`${card} h3 .robot`);
    assert(robotText === XSS_ROBOT, `robot id rendered as ${robotText}`);
    await assertNoInjection(page, 'inbox card');
    await shot(page, 'xss-inbox');
    await page.fill(`${card} textarea[name=comment]`, PAYLOADS.join(' '));
    await page.click(`${card} button[name=not-competent]`);
    await page.waitForSelector(card, {state: 'detached', timeout: 10000});
    // Stored as sent: the statements typed into the page, the concept, the
    // answer's comment.
    const statements = (await api('GET', '/v1/statements', tokens.expert)).json.statements;
    for (const [i, id] of typed.entries()) {
      const s = statements.find((x) => x.id === id);
      assert(s && s.text === `competent in ${PAYLOADS[i]}`, `statement ${id}: ${JSON.stringify(s)}`);
    }
    const concepts = (await api('GET', '/v1/concepts', tokens.expert)).json.concepts;
    assert(concepts.some((c) => c.name === PAYLOADS[0]), `no concept named ${PAYLOADS[0]}`);
    const answered = await api('GET', `/v1/prompts/${xssPrompt}`, tokens.expert);
    assert(answered.json && answered.json.answer && answered.json.answer.comment === PAYLOADS.join(' '),
        `prompt ${xssPrompt}: ${answered.text}`);
    // Each view once it shows them.
    for (const v of ['robots', 'map', 'graph', 'statements', 'inbox']) {
      await view(page, v);
      await viewReady(page, v);
      await assertNoInjection(page, v);
    }
    await page.click(`#nav-robots`);
    const sel = `#robot-list button[name=pick-robot]`;
    await page.waitForSelector(sel, {timeout: 10000});
    const names = await page.$$eval(sel, (b) => b.map((x) => x.textContent));
    assert(names.includes(XSS_ROBOT), `robot list: ${names.join(' | ')}`);
    assert(incidents.length === 0, `incidents: ${incidents.join('; ')}`);
  });

  await check('tablet width renders every view in one column', async () => {
    const tablet = await openPage(tokens.expert, {width: 820, height: 1180});
    for (const v of ['inbox', 'statements', 'robots']) {
      await view(tablet, v);
      await viewReady(tablet, v);
      const overflow = await tablet.evaluate(() =>
        document.documentElement.scrollWidth - document.documentElement.clientWidth);
      assert(overflow <= 4, `${v} overflows horizontally by ${overflow}px at 820 px`);
      await shot(tablet, `tablet-${v}`);
    }
    await tablet.context().close();
  });

  // ------------------------------------------------------------ auditor
  await check('an auditor sees the audit trail, verifies and exports, and has no edit controls',
      async () => {
        const ap = await openPage(tokens.auditor);
        const nav = await ap.$$eval('#nav a', (a) => a.map((x) => x.id));
        assert(nav.includes('nav-audit'), `auditor nav: ${nav.join(', ')}`);
        await view(ap, 'audit');
        await ap.waitForSelector('#audit-table tbody tr[data-seq]', {timeout: 10000});
        await ap.click('#verify');
        await ap.waitForSelector('#verify-result.ok', {timeout: 20000});
        const v = await ap.textContent('#verify-result');
        assert(/intact/.test(v), `verify: ${v}`);
        await ap.fill('#audit-filters input[name=actor]', 'alice');
        await ap.click('#audit-filters button[type=submit]');
        await ap.waitForFunction(() => [...document.querySelectorAll('#audit-table tbody tr[data-seq]')]
            .every((r) => r.children[2].textContent === 'alice'), null, {timeout: 10000});
        const [download] = await Promise.all([ap.waitForEvent('download', {timeout: 10000}),
          ap.click('button[name=export-ndjson]')]);
        const file = path.join(artifacts, 'audit-export.ndjson');
        await download.saveAs(file);
        const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
        assert(lines.length > 0 && JSON.parse(lines[0]).actor === 'alice', 'export is not ndjson of alice');
        await shot(ap, 'audit');
        const editControls = ['#statement-form', 'button[name=edit]', 'button[name=delete]',
          'button[name=competent]', 'button[name=not-competent]', '#concept-form', '#relation-form',
          'button[name=delete-concept]', 'button[name=delete-relation]'];
        for (const v of ['inbox', 'statements', 'graph', 'robots']) {
          await view(ap, v);
          await viewReady(ap, v);
          for (const sel of editControls) {
            assert(!(await ap.$(sel)), `auditor sees ${sel} in ${v}`);
          }
          await assertNoInjection(ap, `auditor ${v}`);
        }
        await view(ap, 'statements');
        await ap.waitForSelector('#statement-list td.text', {timeout: 10000});
        await shot(ap, 'auditor-statements');
        await ap.context().close();
        assert(incidents.length === 0, `incidents: ${incidents.join('; ')}`);
      });

  await check('an expert has no audit view and the API refusal is shown as its detail', async () => {
    const nav = await page.$$eval('#nav a', (a) => a.map((x) => x.id));
    assert(!nav.includes('nav-audit'), 'the expert sees the audit view');
    await page.goto(base + '/#statements');
    await page.waitForSelector('#view-statements');
    await page.evaluate(() => sessionStorage.setItem('kenning.token', 'kn_not_a_token'));
    await page.reload();
    await page.waitForSelector('#sign-in-status:not([hidden])', {timeout: 10000});
    const text = await page.textContent('#sign-in-status');
    assert(text.length > 12, `sign-in error: ${text}`);
    await shot(page, 'sign-in-error');
  });
} catch (e) {
  failed++;
  console.log(`not ok - the test run stopped: ${e.stack || e}`);
}

console.log(`# screenshots in ${artifacts}`);
console.log(`${passed} passed, ${failed} failed`);
if (failures.length) console.log(`# failed: ${failures.join('; ')}`);
await shutdown(failed ? 1 : 0);
