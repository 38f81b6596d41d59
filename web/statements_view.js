// Statements editor: the list by skill; a sentence parsed live as it is
// typed; a preview of the reference environments it would affect; save,
// edit, delete; a stale edit shows both versions.
import * as api from './api.js';
import {el, field, fmtP, fmtTime, replace} from './dom.js';
import {canWrite, on, showError, showOk, statusBox} from './ui.js';

const PARSE_DELAY_MS = 250;

function statementFacts(s) {
  return el('dl', {class: 'facts'},
      [['Text', s.text], ['Polarity', s.polarity], ['Concept', s.concept], ['Skill', s.skill],
        ['Version', s.version], ['Updated by', s.updated_by || s.author || '–'],
        ['Updated', fmtTime(s.updated_at)]]
          .map(([k, v]) => [el('dt', {}, k), el('dd', {}, v === undefined ? '–' : v)]));
}

export function mount(root) {
  const write = canWrite();
  const status = statusBox();
  const skillFilter = el('select', {name: 'skill-filter'}, el('option', {value: ''}, 'all skills'));
  const table = el('table', {class: 'list', id: 'statement-list'});
  let statements = [];
  let editing = null;  // the Statement being edited, or null for a new one
  let parseSeq = 0;
  let parseTimer = 0;

  // The editor (experts and admins only).
  const text = el('input', {type: 'text', name: 'text', id: 'statement-text',
    placeholder: 'not competent in nature', autocomplete: 'off', maxlength: 500});
  const skill = el('input', {type: 'text', name: 'skill', id: 'statement-skill',
    placeholder: 'default', list: 'skill-names', autocomplete: 'off'});
  const skillNames = el('datalist', {id: 'skill-names'});
  const parsed = el('div', {class: 'parse', id: 'parse-result', 'aria-live': 'polite'});
  const preview = el('div', {class: 'preview', id: 'preview-result', 'aria-live': 'polite'});
  const conflict = el('div', {class: 'conflict', id: 'conflict', role: 'alert', hidden: true});
  const formStatus = statusBox();
  const heading = el('h3', {id: 'editor-title'}, 'New statement');
  const saveBtn = el('button', {type: 'submit', name: 'save'}, 'Save');
  const previewBtn = el('button', {type: 'button', name: 'preview'}, 'Preview');
  const cancelBtn = el('button', {type: 'button', name: 'cancel', hidden: true}, 'Cancel edit');
  const form = el('form', {class: 'editor', id: 'statement-form'},
      heading,
      field('Statement', text, 'e.g. “not competent in nature”, “competent in corridors”'),
      field('Skill', skill, 'empty: the sentence\'s skill, else default'), skillNames,
      parsed,
      el('div', {class: 'buttons'}, previewBtn, saveBtn, cancelBtn),
      formStatus, conflict, preview);

  root.append(el('p', {class: 'lead'}, 'Competence statements attach a polarity to a concept. ' +
    'Before saving, the preview ranks the reference environments by what the statement would do.'),
  status, write ? form : null,
  el('h3', {}, 'Saved statements'), field('Show', skillFilter), table);

  function body() {
    const b = {text: text.value.trim()};
    if (skill.value.trim()) b.skill = skill.value.trim();
    return b;
  }

  function renderParse(result) {
    replace(parsed, el('span', {class: 'ok'}, 'Understood: '),
        el('span', {class: 'chip'}, result.polarity), ' in ',
        el('span', {class: 'chip'}, result.concept), ' for skill ',
        el('span', {class: 'chip'}, result.skill || 'default'));
    parsed.className = 'parse ok';
  }

  function renderParseError(err) {
    const p = err.problem || {};
    const forms = Array.isArray(p.accepted_forms) ? p.accepted_forms : [];
    replace(parsed, el('p', {class: 'detail'}, err.message),
        forms.length ? [el('p', {}, 'Accepted forms:'),
          el('ul', {class: 'forms'}, forms.map((f) => el('li', {}, el('code', {}, f))))] : null);
    parsed.className = 'parse error';
  }

  async function parseNow() {
    const seq = ++parseSeq;
    if (!text.value.trim()) { replace(parsed); parsed.className = 'parse'; return null; }
    try {
      const res = await api.post('/v1/statements/parse', {text: text.value.trim()});
      if (seq === parseSeq) renderParse(res);
      return res;
    } catch (err) {
      if (seq === parseSeq) renderParseError(err);
      return null;
    }
  }

  async function runPreview() {
    replace(preview, el('p', {}, 'Previewing…'));
    try {
      const res = await api.post('/v1/statements/preview', body());
      const envs = res.environments || [];
      const s = res.statement || {};
      const warnings = (res.warnings || []).map((w) =>
        el('p', {class: 'warning', role: 'alert', id: 'preview-warning'}, w));
      const acts = el('p', {id: 'preview-acts'},
          `At the threshold ${fmtP(res.threshold)} this statement alone would send ` +
          `${res.acted_on ?? 0} of ${res.images ?? 0} reference images to ${res.action || ''}.`);
      replace(preview,
          el('h4', {}, `Preview: ${s.polarity || ''} in ${s.concept || ''}`),
          acts, ...warnings,
          el('table', {class: 'list', id: 'preview-table'},
              el('thead', {}, el('tr', {}, ['#', 'Environment', 'Visual', '×', 'Semantic', '=',
                'p', 'Acted on', 'Path'].map((h) => el('th', {scope: 'col'}, h)))),
              el('tbody', {}, envs.map((e, i) => el('tr', {dataset: {environment: e.environment}},
                  el('td', {}, i + 1), el('td', {class: 'env'}, e.environment),
                  el('td', {class: 'num'}, fmtP(e.visual)), el('td', {}, '×'),
                  el('td', {class: 'num'}, fmtP(e.semantic)), el('td', {}, '='),
                  el('td', {class: 'num'}, el('meter', {min: 0, max: 1, value: e.p || 0,
                    'aria-label': `p for ${e.environment}`}), ' ', fmtP(e.p)),
                  el('td', {class: 'num acted'}, `${e.acted_on ?? 0} / ${e.images ?? 0}`),
                  el('td', {}, e.path || ''))))));
    } catch (err) {
      replace(preview);
      showError(formStatus, err);
    }
  }

  function startEdit(s) {
    editing = s;
    text.value = s.text;
    skill.value = s.skill || '';
    heading.textContent = `Edit statement ${s.id} (version ${s.version})`;
    cancelBtn.hidden = false;
    conflict.hidden = true;
    formStatus.hidden = true;
    replace(preview);
    parseNow();
    text.focus();
  }

  function resetEditor() {
    editing = null;
    text.value = '';
    skill.value = '';
    heading.textContent = 'New statement';
    cancelBtn.hidden = true;
    conflict.hidden = true;
    replace(parsed);
    replace(preview);
  }

  function showConflict(mine, current) {
    conflict.hidden = false;
    const keepTheirs = el('button', {type: 'button', name: 'keep-theirs'}, 'Keep theirs');
    const overwrite = el('button', {type: 'button', name: 'overwrite'}, 'Save mine over theirs');
    keepTheirs.addEventListener('click', () => { startEdit(current); load(); });
    overwrite.addEventListener('click', () => {
      editing = current;
      save(mine);
    });
    replace(conflict,
        el('h4', {}, 'Conflict: someone else saved this statement first'),
        el('div', {class: 'versions'},
            el('div', {class: 'version mine'}, el('h5', {}, 'Yours (not saved)'),
                statementFacts({...editing, ...mine, version: `${editing.version} (edited)`})),
            el('div', {class: 'version theirs'}, el('h5', {}, `Theirs (version ${current.version})`),
                statementFacts(current))),
        el('div', {class: 'buttons'}, keepTheirs, overwrite));
    keepTheirs.focus();
  }

  async function save(b = body()) {
    formStatus.hidden = true;
    conflict.hidden = true;
    try {
      let saved;
      if (editing) {
        saved = await api.put(`/v1/statements/${editing.id}`, {...b, version: editing.version});
        showOk(formStatus, `Saved statement ${saved.id} (version ${saved.version}).`);
      } else {
        saved = await api.post('/v1/statements', b);
        showOk(formStatus, `Added statement ${saved.id}: ${saved.text}`);
      }
      resetEditor();
      load();
    } catch (err) {
      if (err.status === 409 && err.problem.current) {
        showError(formStatus, err);
        showConflict(b, err.problem.current);
      } else if (err.status === 422 && err.type.endsWith('unparseable-statement')) {
        renderParseError(err);
        showError(formStatus, err);
      } else {
        showError(formStatus, err);
      }
    }
  }

  // Two clicks delete: the first arms the button (no blocking dialogs).
  async function remove(s, button) {
    if (button.dataset.armed !== '1') {
      button.dataset.armed = '1';
      button.textContent = 'Confirm delete';
      setTimeout(() => { button.dataset.armed = ''; button.textContent = 'Delete'; }, 5000);
      return;
    }
    try {
      await api.del(`/v1/statements/${s.id}?version=${s.version}`);
      showOk(status, `Deleted statement ${s.id}.`);
      if (editing && editing.id === s.id) resetEditor();
      load();
    } catch (err) {
      showError(status, err);
    }
  }

  function renderList() {
    const rows = statements.map((s) => el('tr', {dataset: {statementId: s.id}},
        el('td', {class: 'text'}, s.text), el('td', {}, s.polarity), el('td', {}, s.concept),
        el('td', {}, s.skill), el('td', {class: 'num'}, s.version),
        el('td', {}, s.updated_by || s.author || ''), el('td', {}, fmtTime(s.updated_at)),
        write ? el('td', {class: 'actions'},
            el('button', {type: 'button', name: 'edit', onclick: () => startEdit(s),
              'aria-label': `Edit statement ${s.id}`}, 'Edit'),
            el('button', {type: 'button', name: 'delete', class: 'bad', onclick: (e) => remove(s, e.currentTarget),
              'aria-label': `Delete statement ${s.id}`}, 'Delete')) : null));
    replace(table,
        el('thead', {}, el('tr', {}, ['Statement', 'Polarity', 'Concept', 'Skill', 'Version',
          'By', 'Updated', write ? 'Actions' : null].filter(Boolean)
            .map((h) => el('th', {scope: 'col'}, h)))),
        el('tbody', {}, rows.length ? rows : el('tr', {}, el('td', {colspan: 8, class: 'empty'},
            'No statements yet.'))));
  }

  async function load() {
    try {
      const res = await api.get(`/v1/statements${api.query({skill: skillFilter.value})}`);
      statements = res.statements || [];
      renderList();
    } catch (err) {
      showError(status, err);
    }
  }

  async function loadSkills() {
    try {
      const res = await api.get('/v1/skills');
      const names = (res.skills || []).map((s) => (typeof s === 'string' ? s : s.name));
      const chosen = skillFilter.value;
      replace(skillFilter, el('option', {value: ''}, 'all skills'),
          names.map((n) => el('option', {value: n, selected: n === chosen}, n)));
      replace(skillNames, names.map((n) => el('option', {value: n})));
    } catch (err) {
      showError(status, err);
    }
  }

  text.addEventListener('input', () => {
    clearTimeout(parseTimer);
    parseTimer = setTimeout(parseNow, PARSE_DELAY_MS);
  });
  form.addEventListener('submit', (e) => { e.preventDefault(); save(); });
  previewBtn.addEventListener('click', runPreview);
  cancelBtn.addEventListener('click', resetEditor);
  skillFilter.addEventListener('change', load);
  const off = on('statement.changed', () => load());
  loadSkills();
  load();
  return () => { off(); clearTimeout(parseTimer); };
}
