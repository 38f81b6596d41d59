// What the page test asks of a view, apart from the test's own steps: that
// a view shows what the API holds before it is checked, and that no markup
// from stored text turned into script.
import net from 'node:net';

// A free local TCP port for the server under test.
export function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => { const {port} = s.address(); s.close(() => resolve(port)); });
  });
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export function assert(cond, message) {
  if (!cond) throw new Error(message);
}

export async function view(page, id) {
  await page.click(`#nav-${id}`);
  await page.waitForSelector(`#view-${id}`, {timeout: 10000});
}

// Waits until view `id` of `page` shows what the API holds now (every
// statement, concept, robot, map point or pending prompt), so a check of the
// view runs on its content, never on a view still loading. Read with the
// expert token: every role is shown the same data. `get(path)` reads the API
// and returns the parsed answer.
export async function viewReady(page, id, get) {
  const conditions = {
    statements: async () => [(await get('/v1/statements')).statements.map((x) => x.text), (texts) => {
      const shown = new Set([...document.querySelectorAll('#statement-list td.text')]
          .map((td) => td.textContent));
      return texts.every((t) => shown.has(t));
    }],
    graph: async () => [(await get('/v1/concepts')).concepts.map((c) => c.name), (names) => {
      const shown = new Set([...document.querySelectorAll('#concept-list tbody td:first-child')]
          .map((td) => td.textContent));
      return names.every((n) => shown.has(n)) &&
        document.querySelector('#graph-drawing svg, #graph-drawing .empty') !== null;
    }],
    robots: async () => [(await get('/v1/robots')).robots.map((r) => r.robot), (robots) => {
      const shown = new Set([...document.querySelectorAll('#robot-list button[name=pick-robot]')]
          .map((b) => b.textContent));
      // With a robot, the first one's timeline is loaded too.
      return robots.every((r) => shown.has(r)) &&
        (robots.length === 0 || document.querySelector('#timeline-table thead') !== null);
    }],
    map: async () => {
      const m = await get('/v1/map');
      return [[m.references.length, m.frames.length], ([refs, frames]) => (refs + frames === 0 ?
        document.querySelector('#map-drawing .empty') !== null :
        document.querySelectorAll('#map-drawing circle.ref').length === refs &&
          document.querySelectorAll('#map-drawing circle.frame').length === frames)];
    },
    inbox: async () => [(await get('/v1/prompts?status=pending&limit=100')).prompts.map((p) => p.id),
      (ids) => ids.every((id) => document.querySelector(`#prompt-list li[data-prompt-id="${id}"]`)) &&
        document.querySelectorAll('#prompt-list li.card').length === ids.length],
  };
  assert(conditions[id], `no condition for view ${id}`);
  const [arg, condition] = await conditions[id]();
  await page.waitForFunction(condition, arg, {timeout: 10000});
}

export async function assertNoInjection(page, where) {
  const found = await page.evaluate(() => {
    const bad = [];
    const scripts = [...document.scripts].filter((s) => !/\/app\.js$/.test(s.src));
    if (scripts.length) bad.push(`${scripts.length} script elements`);
    for (const sel of ['img[src="x"]', 'iframe', 'svg[onload]', 'a[href^="javascript:" i]',
      '[onerror]', '[onload]', '[onclick]']) {
      const n = document.querySelectorAll(sel).length;
      if (n) bad.push(`${n} × ${sel}`);
    }
    return bad;
  });
  assert(found.length === 0, `${where}: injected markup: ${found.join(', ')}`);
}
