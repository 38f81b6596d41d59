// Embedding map: the reference images and recent frames in the plane of
// the reference set's first two principal components (computed by the
// server), frames coloured by verdict, like the paper's figure 3.
import * as api from './api.js';
import {el, replace, svg} from './dom.js';
import {showError, statusBox} from './ui.js';

const W = 760;
const H = 520;
const PAD = 30;
const PALETTE = 16;  // environment colour classes env-0 … env-15 in app.css

export function mount(root) {
  const status = statusBox();
  const picture = el('div', {class: 'drawing', id: 'map-drawing'});
  const legend = el('ul', {class: 'legend', id: 'map-legend'});
  const reload = el('button', {type: 'button', name: 'reload'}, 'Reload');
  root.append(el('p', {class: 'lead'}, 'Reference environments (small dots, one colour per ' +
    'environment) and the robots\' recent frames (rings coloured by verdict).'), status,
  el('div', {class: 'buttons'}, reload), el('div', {class: 'columns wide-left'}, picture, legend));

  async function load() {
    try {
      const m = await api.get('/v1/map');
      draw(m.references || [], m.frames || []);
    } catch (err) {
      showError(status, err);
    }
  }

  function draw(refs, frames) {
    const all = refs.concat(frames).filter((p) => Number.isFinite(p.x) && Number.isFinite(p.y));
    if (!all.length) { replace(picture, el('p', {class: 'empty'}, 'Nothing to show yet.')); return; }
    const xs = all.map((p) => p.x);
    const ys = all.map((p) => p.y);
    const [x0, x1] = [Math.min(...xs), Math.max(...xs)];
    const [y0, y1] = [Math.min(...ys), Math.max(...ys)];
    const sx = (x) => PAD + ((x - x0) / (x1 - x0 || 1)) * (W - 2 * PAD);
    const sy = (y) => H - PAD - ((y - y0) / (y1 - y0 || 1)) * (H - 2 * PAD);
    const envs = [...new Set(refs.map((r) => r.environment))].sort();
    const envClass = (e) => `env-${envs.indexOf(e) % PALETTE}`;
    const centroids = envs.map((e) => {
      const pts = refs.filter((r) => r.environment === e);
      return {e, x: pts.reduce((s, p) => s + p.x, 0) / pts.length,
        y: pts.reduce((s, p) => s + p.y, 0) / pts.length};
    });
    replace(picture, svg('svg', {viewBox: `0 0 ${W} ${H}`, class: 'map', role: 'img',
      'aria-label': `${refs.length} reference images and ${frames.length} frames`},
    svg('rect', {x: 0, y: 0, width: W, height: H, class: 'map-bg'}),
    svg('g', {class: 'refs'}, refs.map((r) => svg('circle', {cx: sx(r.x), cy: sy(r.y), r: 2.5,
      class: `ref ${envClass(r.environment)}`}, svg('title', {}, r.environment)))),
    svg('g', {class: 'labels'}, centroids.map((c) =>
      svg('text', {x: sx(c.x), y: sy(c.y), class: 'env-label'}, c.e))),
    svg('g', {class: 'frames'}, frames.map((f) => svg('circle', {cx: sx(f.x), cy: sy(f.y), r: 6,
      class: `frame v-${['competent', 'incompetent'].includes(f.verdict) ? f.verdict : 'unknown'}`},
    svg('title', {}, `${f.robot}: ${f.verdict}`))))));
    replace(legend,
        ['competent', 'incompetent', 'unknown'].map((v) => el('li', {},
            el('span', {class: `swatch ring v-${v}`}), ` frame: ${v}`)),
        envs.map((e) => el('li', {}, el('span', {class: `swatch ${envClass(e)}`}), ` ${e}`)));
  }

  reload.addEventListener('click', load);
  load();
  return () => {};
}
