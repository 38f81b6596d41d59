// Knowledge graph: concepts and their is_a / related_to relations, add and
// remove (a cycle is refused with the server's reason), and an SVG drawing
// of the graph around one concept.
import * as api from './api.js';
import {el, field, replace, svg} from './dom.js';
import {canWrite, on, showError, showOk, statusBox} from './ui.js';

const W = 720;
const H = 460;

// Rings by hop distance from the centre, spread evenly on each ring.
function layout(center, nodes, edges) {
  const adj = new Map(nodes.map((n) => [n.id, []]));
  for (const e of edges) {
    if (adj.has(e.from)) adj.get(e.from).push(e.to);
    if (adj.has(e.to)) adj.get(e.to).push(e.from);
  }
  const depth = new Map([[center, 0]]);
  const queue = [center];
  while (queue.length) {
    const id = queue.shift();
    for (const next of adj.get(id) || []) {
      if (!depth.has(next)) { depth.set(next, depth.get(id) + 1); queue.push(next); }
    }
  }
  const rings = new Map();
  for (const n of nodes) {
    const d = depth.has(n.id) ? depth.get(n.id) : 3;
    if (!rings.has(d)) rings.set(d, []);
    rings.get(d).push(n.id);
  }
  const pos = new Map();
  const maxRing = Math.max(1, ...rings.keys());
  const step = Math.min(W, H) / 2 / (maxRing + 0.6);
  for (const [d, ids] of rings) {
    ids.forEach((id, i) => {
      const a = (2 * Math.PI * i) / ids.length - Math.PI / 2 + d * 0.4;
      pos.set(id, d === 0 ? {x: W / 2, y: H / 2} :
        {x: W / 2 + Math.cos(a) * step * d * 1.35, y: H / 2 + Math.sin(a) * step * d});
    });
  }
  return pos;
}

function drawing(center, graph) {
  const nodes = graph.nodes || [];
  const edges = graph.edges || [];
  const pos = layout(center, nodes, edges);
  const defs = svg('defs', {}, ['is_a', 'related_to'].map((t) =>
    svg('marker', {id: `arrow-${t}`, viewBox: '0 0 10 10', refX: 22, refY: 5, markerWidth: 7,
      markerHeight: 7, orient: 'auto-start-reverse', class: `marker-${t}`},
    svg('path', {d: 'M 0 0 L 10 5 L 0 10 z'}))));
  const lines = edges.filter((e) => pos.has(e.from) && pos.has(e.to)).map((e) => {
    const a = pos.get(e.from);
    const b = pos.get(e.to);
    return svg('g', {class: `edge ${e.type === 'is_a' ? 'is-a' : 'related'}`},
        svg('line', {x1: a.x, y1: a.y, x2: b.x, y2: b.y, 'marker-end': `url(#arrow-${e.type})`}),
        svg('text', {x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 - 4, class: 'edge-label'}, e.type));
  });
  const dots = nodes.filter((n) => pos.has(n.id)).map((n) => {
    const p = pos.get(n.id);
    return svg('g', {class: `node${n.id === center ? ' center' : ''}`, dataset: {conceptId: n.id}},
        svg('title', {}, n.name),
        svg('circle', {cx: p.x, cy: p.y, r: n.id === center ? 14 : 10}),
        svg('text', {x: p.x, y: p.y + 26, class: 'node-label'}, n.name));
  });
  return svg('svg', {viewBox: `0 0 ${W} ${H}`, class: 'graph', role: 'img',
    'aria-label': `knowledge graph around concept ${center}`}, defs, lines, dots);
}

export function mount(root) {
  const write = canWrite();
  const status = statusBox();
  const conceptTable = el('table', {class: 'list', id: 'concept-list'});
  const relationTable = el('table', {class: 'list', id: 'relation-list'});
  const around = el('select', {name: 'around', id: 'graph-center'});
  const depth = el('select', {name: 'depth'}, [1, 2, 3].map((d) =>
    el('option', {value: d, selected: d === 2}, d)));
  const picture = el('div', {class: 'drawing', id: 'graph-drawing'});
  let concepts = [];
  let relations = [];

  const name = el('input', {type: 'text', name: 'name', required: true, autocomplete: 'off'});
  const phrase = el('input', {type: 'text', name: 'phrase', autocomplete: 'off'});
  const aliases = el('input', {type: 'text', name: 'aliases', autocomplete: 'off'});
  const kind = el('input', {type: 'text', name: 'kind', autocomplete: 'off',
    placeholder: 'environment'});
  const conceptStatus = statusBox();
  const conceptForm = el('form', {class: 'inline-form', id: 'concept-form'},
      el('h3', {}, 'Add a concept'), field('Name', name), field('Phrase', phrase,
          'words looked up in the vectors, default: the name'),
      field('Aliases', aliases, 'comma-separated'), field('Kind', kind),
      el('div', {class: 'buttons'}, el('button', {type: 'submit'}, 'Add concept')), conceptStatus);

  const from = el('select', {name: 'from', required: true});
  const type = el('select', {name: 'type'}, el('option', {value: 'is_a'}, 'is_a'),
      el('option', {value: 'related_to'}, 'related_to'));
  const to = el('select', {name: 'to', required: true});
  const weight = el('input', {type: 'number', name: 'weight', min: 0, max: 1, step: 0.05});
  const relationStatus = statusBox();
  const relationForm = el('form', {class: 'inline-form', id: 'relation-form'},
      el('h3', {}, 'Add a relation'), field('From', from), field('Type', type), field('To', to),
      field('Weight (optional)', weight),
      el('div', {class: 'buttons'}, el('button', {type: 'submit'}, 'Add relation')),
      relationStatus);

  root.append(el('p', {class: 'lead'}, 'Explicit relations fix what the word vectors get wrong ' +
    '(“park is_a nature”); explanations then name the path.'), status,
  el('div', {class: 'columns'},
      el('div', {}, el('h3', {}, 'Around a concept'),
          el('div', {class: 'row'}, field('Concept', around), field('Depth', depth)), picture),
      write ? el('div', {}, conceptForm, relationForm) : null),
  el('h3', {}, 'Concepts'), conceptTable, el('h3', {}, 'Relations'), relationTable);

  const nameOf = (id) => (concepts.find((c) => c.id === id) || {name: `#${id}`}).name;

  function options(select, chosen) {
    replace(select, concepts.map((c) => el('option', {value: c.id,
      selected: String(c.id) === String(chosen)}, c.name)));
  }

  function render() {
    replace(conceptTable,
        el('thead', {}, el('tr', {}, ['Name', 'Phrase', 'Aliases', 'Kind', write ? '' : null]
            .filter((h) => h !== null).map((h) => el('th', {scope: 'col'}, h)))),
        el('tbody', {}, concepts.map((c) => el('tr', {dataset: {conceptId: c.id}},
            el('td', {}, c.name), el('td', {}, c.phrase || ''),
            el('td', {}, (c.aliases || []).join(', ')), el('td', {}, c.kind || ''),
            write ? el('td', {}, el('button', {type: 'button', class: 'bad', name: 'delete-concept',
              'aria-label': `Delete concept ${c.name}`,
              onclick: () => removeConcept(c)}, 'Delete')) : null))));
    replace(relationTable,
        el('thead', {}, el('tr', {}, ['From', 'Type', 'To', 'Weight', write ? '' : null]
            .filter((h) => h !== null).map((h) => el('th', {scope: 'col'}, h)))),
        el('tbody', {}, relations.map((r) => el('tr', {dataset: {relationId: r.id}},
            el('td', {}, nameOf(r.from)), el('td', {}, r.type), el('td', {}, nameOf(r.to)),
            el('td', {class: 'num'}, r.weight === undefined ? '' : r.weight),
            write ? el('td', {}, el('button', {type: 'button', class: 'bad', name: 'delete-relation',
              'aria-label': `Delete relation ${nameOf(r.from)} ${r.type} ${nameOf(r.to)}`,
              onclick: () => removeRelation(r)}, 'Delete')) : null))));
    const chosen = around.value;
    options(around, chosen || (concepts.find((c) => c.name === 'nature') || concepts[0] || {}).id);
    options(from, from.value);
    options(to, to.value);
  }

  async function draw() {
    if (!around.value) { replace(picture, el('p', {class: 'empty'}, 'No concepts yet.')); return; }
    try {
      const g = await api.get(`/v1/concepts/${around.value}/graph?depth=${depth.value}`);
      replace(picture, drawing(Number(around.value), g));
    } catch (err) {
      replace(picture);
      showError(status, err);
    }
  }

  async function load() {
    try {
      const res = await api.get('/v1/concepts');
      concepts = (res.concepts || []).slice().sort((a, b) => a.name.localeCompare(b.name));
      relations = res.relations || [];
      render();
      draw();
    } catch (err) {
      showError(status, err);
    }
  }

  async function removeConcept(c) {
    try {
      await api.del(`/v1/concepts/${c.id}`);
      showOk(status, `Deleted concept ${c.name}.`);
      load();
    } catch (err) { showError(status, err); }
  }

  async function removeRelation(r) {
    try {
      await api.del(`/v1/relations/${r.id}`);
      showOk(status, 'Deleted the relation.');
      load();
    } catch (err) { showError(status, err); }
  }

  conceptForm.addEventListener('submit', async (e) => {
    e.preventDefault();
    const b = {name: name.value.trim()};
    if (phrase.value.trim()) b.phrase = phrase.value.trim();
    if (aliases.value.trim()) b.aliases = aliases.value.split(',').map((a) => a.trim()).filter(Boolean);
    if (kind.value.trim()) b.kind = kind.value.trim();
    try {
      const c = await api.post('/v1/concepts', b);
      showOk(conceptStatus, `Added concept ${c.name}.`);
      conceptForm.reset();
      load();
    } catch (err) { showError(conceptStatus, err); }
  });

  relationForm.addEventListener('submit', async (e) => {
    e.preventDefault();
    const b = {type: type.value, to: Number(to.value)};
    if (weight.value !== '') b.weight = Number(weight.value);
    try {
      await api.post(`/v1/concepts/${from.value}/relations`, b);
      showOk(relationStatus, `Added ${nameOf(Number(from.value))} ${b.type} ${nameOf(b.to)}.`);
      load();
    } catch (err) { showError(relationStatus, err); }
  });

  around.addEventListener('change', draw);
  depth.addEventListener('change', draw);
  const off = on('knowledge.changed', () => load());
  load();
  return off;
}
