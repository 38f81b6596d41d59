// About: versions, vectors, embedder, reference set and the calibration
// report, with the histogram of nearest-neighbour distances and S* marked.
import * as api from './api.js';
import {el, fmtTime, replace, svg} from './dom.js';
import {session, showError, statusBox} from './ui.js';

const W = 640;
const H = 240;
const PAD = {l: 44, r: 12, t: 14, b: 34};

function text(v) {
  if (v === null || v === undefined) return '–';
  if (Array.isArray(v)) return v.map(text).join(', ');
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

function facts(obj) {
  return el('dl', {class: 'facts'}, Object.entries(obj || {}).map(([k, v]) =>
    [el('dt', {}, k), el('dd', {}, text(v))]));
}

function histogram(h, sStar) {
  const edges = h.edges || [];
  const counts = h.counts || [];
  if (edges.length < 2 || !counts.length) return el('p', {class: 'empty'}, 'No histogram.');
  const lo = Math.min(edges[0], sStar ?? edges[0]);
  const hi = Math.max(edges[edges.length - 1], sStar ?? edges[0]);
  const maxC = Math.max(1, ...counts);
  const sx = (x) => PAD.l + ((x - lo) / (hi - lo || 1)) * (W - PAD.l - PAD.r);
  const sy = (c) => H - PAD.b - (c / maxC) * (H - PAD.t - PAD.b);
  const bars = counts.map((c, i) => svg('rect', {class: 'bar', x: sx(edges[i]), y: sy(c),
    width: Math.max(1, sx(edges[i + 1]) - sx(edges[i]) - 1), height: H - PAD.b - sy(c)},
  svg('title', {}, `${edges[i].toFixed(3)}–${edges[i + 1].toFixed(3)}: ${c}`)));
  const ticks = [lo, (lo + hi) / 2, hi].map((x) => svg('text', {x: sx(x), y: H - PAD.b + 16,
    class: 'tick'}, x.toFixed(2)));
  const marker = Number.isFinite(sStar) ? svg('g', {class: 's-star', id: 's-star-marker'},
      svg('line', {x1: sx(sStar), x2: sx(sStar), y1: PAD.t, y2: H - PAD.b}),
      svg('text', {x: sx(sStar) > W * 0.8 ? sx(sStar) - 4 : sx(sStar) + 4, y: PAD.t + 12,
        class: sx(sStar) > W * 0.8 ? 'end' : ''}, `S* = ${sStar.toFixed(3)}`)) : null;
  return svg('svg', {viewBox: `0 0 ${W} ${H}`, class: 'histogram', role: 'img',
    'aria-label': `histogram of nearest-neighbour distances, S* ${text(sStar)}`},
  svg('line', {class: 'axis', x1: PAD.l, x2: W - PAD.r, y1: H - PAD.b, y2: H - PAD.b}),
  svg('text', {x: PAD.l - 6, y: PAD.t + 4, class: 'tick end'}, String(maxC)),
  bars, ticks, marker,
  svg('text', {x: W / 2, y: H - 4, class: 'axis-label'}, 'distance to the nearest other reference image'));
}

// Each skill's settings in force; "set" marks the ones its admin changed
// (the others are the method's or the defaults).
function skillsTable(skills) {
  const cols = [['known_threshold', 'known threshold'], ['expert_threshold', 'expert threshold'],
    ['continue_weight', 'continue weight'], ['prompt_timeout_s', 'prompt timeout (s)'],
    ['fallback', 'fallback']];
  const cell = (s, key) => {
    const set = s.settings && s.settings[key] !== null && s.settings[key] !== undefined;
    return el('td', {class: set ? 'set' : '', dataset: {key}},
        text(s.effective ? s.effective[key] : null), set ? ' (set)' : '');
  };
  return el('table', {class: 'table', id: 'skills-table'},
      el('thead', {}, el('tr', {}, el('th', {}, 'skill'), el('th', {}, 'version'),
          cols.map(([, label]) => el('th', {}, label)))),
      el('tbody', {}, skills.map((s) => el('tr', {dataset: {skill: s.name}},
          el('td', {}, s.name), el('td', {}, text(s.version)),
          cols.map(([key]) => cell(s, key))))));
}

export function mount(root) {
  const status = statusBox();
  const body = el('div', {id: 'about-body'});
  root.append(status, body);
  (async () => {
    try {
      const info = await api.get('/v1/info');
      const cal = info.calibration || {};
      replace(body,
          el('div', {class: 'columns'},
              el('div', {}, el('h3', {}, 'Service'), facts({version: info.version,
                method: info.method, embedder: info.embedder, vectors: info.vectors,
                'started at': fmtTime(info.started_at)}),
              el('h3', {}, 'Versions'), facts(info.versions)),
              el('div', {}, el('h3', {}, 'Reference set'), facts(info.references),
                  el('h3', {}, 'Counts'), facts(info.counts))),
          el('h3', {}, 'Calibration'),
          facts({'S*': cal.s_star, scale: cal.scale, 'kernel width': cal.kernel_width}),
          histogram(cal.histogram || {}, cal.s_star),
          cal.report ? [el('h4', {}, 'Report'), typeof cal.report === 'object' ?
            facts(cal.report) : el('pre', {}, text(cal.report))] : null);
      if (session.role !== 'robot') {
        const res = await api.get('/v1/skills');
        body.append(el('h3', {}, 'Skills'),
            el('p', {class: 'hint'}, 'An admin changes these with PATCH ' +
              '/v1/skills/{name}/settings; every answer names them in versions.settings.'),
            skillsTable(res.skills || []));
      }
    } catch (err) {
      showError(status, err);
    }
  })();
  return () => {};
}
