// Audit: filter the hash-chained trail, page through it, export it as
// NDJSON or CSV, and verify the chain.
import * as api from './api.js';
import {el, field, fmtTime, replace} from './dom.js';
import {showError, showOk, statusBox} from './ui.js';

const FILTERS = ['actor', 'action', 'entity', 'entity_id'];

// datetime-local gives local wall time without a zone; the API wants UTC.
function isoOf(local) {
  if (!local) return '';
  const d = new Date(local);
  return Number.isNaN(d.getTime()) ? '' : d.toISOString();
}

export function mount(root) {
  const status = statusBox();
  const since = el('input', {type: 'datetime-local', name: 'since', step: 1});
  const until = el('input', {type: 'datetime-local', name: 'until', step: 1});
  const inputs = Object.fromEntries(FILTERS.map((f) => [f, el('input', {type: 'text', name: f,
    autocomplete: 'off'})]));
  const limit = el('select', {name: 'limit'}, [25, 50, 100, 500].map((n) =>
    el('option', {value: n, selected: n === 50}, n)));
  const table = el('table', {class: 'list audit', id: 'audit-table'});
  const pageInfo = el('span', {class: 'page-info', id: 'audit-page'});
  const prev = el('button', {type: 'button', name: 'prev'}, 'Previous page');
  const next = el('button', {type: 'button', name: 'next'}, 'Next page');
  const verifyBtn = el('button', {type: 'button', name: 'verify', id: 'verify'}, 'Verify chain');
  const verifyResult = el('div', {class: 'status', id: 'verify-result', role: 'status',
    'aria-live': 'polite', hidden: true});
  const exportNd = el('button', {type: 'button', name: 'export-ndjson'}, 'Export NDJSON');
  const exportCsv = el('button', {type: 'button', name: 'export-csv'}, 'Export CSV');
  const form = el('form', {class: 'filters', id: 'audit-filters'},
      field('Since', since), field('Until', until),
      FILTERS.map((f) => field(f.replace('_', ' '), inputs[f])), field('Rows per page', limit),
      el('div', {class: 'buttons'}, el('button', {type: 'submit'}, 'Apply filters')));
  root.append(el('p', {class: 'lead'}, 'Every assessment, answer and edit, append-only and ' +
    'hash-chained.'), form,
  el('div', {class: 'buttons'}, verifyBtn, exportNd, exportCsv), verifyResult, status,
  el('div', {class: 'pager'}, prev, pageInfo, next), table);

  // Cursor stack: pages[i] is the after_seq that page i starts from.
  let pages = [''];
  let nextAfter = null;

  function params(extra = {}) {
    const p = {since: isoOf(since.value), until: isoOf(until.value)};
    for (const f of FILTERS) p[f] = inputs[f].value.trim();
    return {...p, ...extra};
  }

  async function load() {
    const after = pages[pages.length - 1];
    try {
      const res = await api.get(`/v1/audit${api.query(params({after_seq: after,
        limit: limit.value}))}`);
      nextAfter = res.next_after_seq === undefined ? null : res.next_after_seq;
      render(res.rows || []);
    } catch (err) {
      showError(status, err);
    }
  }

  function render(rows) {
    status.hidden = true;
    replace(table,
        el('thead', {}, el('tr', {}, ['Seq', 'Time', 'Actor', 'Role', 'Action', 'Entity', 'Id',
          'Outcome', 'Details', 'Hash'].map((h) => el('th', {scope: 'col'}, h)))),
        el('tbody', {}, rows.length ? rows.map((r) => el('tr', {dataset: {seq: r.seq}},
            el('td', {class: 'num'}, r.seq), el('td', {}, fmtTime(r.time)), el('td', {}, r.actor),
            el('td', {}, r.role), el('td', {}, r.action), el('td', {}, r.entity),
            el('td', {}, r.entity_id === undefined ? '' : r.entity_id), el('td', {}, r.outcome),
            el('td', {class: 'details'}, typeof r.details === 'string' ? r.details :
              JSON.stringify(r.details)),
            el('td', {class: 'hash', title: r.hash || ''}, (r.hash || '').slice(0, 12)))) :
          el('tr', {}, el('td', {colspan: 10, class: 'empty'}, 'No rows match.'))));
    pageInfo.textContent = `page ${pages.length}`;
    prev.disabled = pages.length <= 1;
    next.disabled = nextAfter === null;
  }

  async function exportAs(format) {
    try {
      const data = await api.blob(`/v1/audit${api.query(params({format}))}`);
      const url = URL.createObjectURL(data);
      const a = el('a', {href: url, download: `kenning-audit.${format}`, class: 'hidden'});
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 10000);
      showOk(status, `Exported ${data.size} bytes as ${format.toUpperCase()}.`);
    } catch (err) {
      showError(status, err);
    }
  }

  async function verify() {
    verifyBtn.disabled = true;
    try {
      const v = await api.get('/v1/audit/verify');
      if (v.ok) showOk(verifyResult, `Chain intact: ${v.rows} rows verified.`);
      else {
        showError(verifyResult, {message: `Chain broken at row ${v.first_bad}: ${v.message}`,
          problem: {title: 'Verification failed'}});
      }
    } catch (err) {
      showError(verifyResult, err);
    } finally {
      verifyBtn.disabled = false;
    }
  }

  form.addEventListener('submit', (e) => { e.preventDefault(); pages = ['']; load(); });
  next.addEventListener('click', () => { if (nextAfter !== null) { pages.push(nextAfter); load(); } });
  prev.addEventListener('click', () => { if (pages.length > 1) { pages.pop(); load(); } });
  verifyBtn.addEventListener('click', verify);
  exportNd.addEventListener('click', () => exportAs('ndjson'));
  exportCsv.addEventListener('click', () => exportAs('csv'));
  load();
  return () => {};
}
