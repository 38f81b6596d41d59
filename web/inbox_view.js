// Feedback inbox: pending prompts, live from the event stream, each with
// the robot's frame, what kenning thought, and the two answers; below them
// the latest answers, each of which can be retracted.
import * as api from './api.js';
import {el, field, fmtP, fmtTime, replace} from './dom.js';
import {canWrite, on, showError, showOk, statusBox} from './ui.js';

function explanationText(expl) {
  if (!expl) return 'no statement relates to this frame';
  const parts = [`“${expl.statement}”: looks like ${expl.environment} ${fmtP(expl.visual)} × ` +
    `${expl.environment} relates ${fmtP(expl.semantic)} = ${fmtP(expl.p)}`];
  if (expl.path) parts.push(` (${expl.path})`);
  return parts.join('');
}

function details(prompt) {
  const a = prompt.assessment || {};
  const nearest = a.known && a.known.nearest;
  const expert = a.expert || {};
  const rows = [
    ['Robot', prompt.robot],
    ['Skill', prompt.skill],
    ['Session', prompt.session || '–'],
    ['Raised', fmtTime(prompt.created_at)],
    ['Answer by', deadline(prompt)],
    ['P(known)', fmtP(prompt.p_known)],
    ['Nearest memory', nearest ? `${nearest.label} at distance ${fmtP(nearest.distance)}` :
      'none (the memory is empty)'],
  ];
  if (a.expert) {
    rows.push(['CA-expert', `P(incompetent) ${fmtP(expert.p_incompetent)}, ` +
      `P(competent) ${fmtP(expert.p_competent)}`]);
    rows.push(['Because', explanationText(expert.explanation)]);
  }
  return el('dl', {class: 'facts'}, rows.map(([k, v]) => [el('dt', {}, k), el('dd', {}, v)]));
}

// The prompt's deadline (its skill's prompt timeout); the view marks it
// timed out when the time comes (markTimedOut).
function deadline(prompt) {
  if (!prompt.deadline) return 'no time limit';
  return el('span', {class: 'deadline', dataset: {deadline: prompt.deadline,
    fallback: prompt.fallback || 'request_assistance'}}, fmtTime(prompt.deadline));
}

function markTimedOut(card) {
  const span = card.querySelector('.deadline');
  if (!span || card.classList.contains('timed-out')) return;
  if (Date.parse(span.dataset.deadline) > Date.now()) return;
  card.classList.add('timed-out');
  span.textContent = `${fmtTime(span.dataset.deadline)}: timed out, its robot is told ` +
    `${span.dataset.fallback}; an answer still teaches the memory`;
}

function suggestion(prompt, competent) {
  const env = prompt.assessment && prompt.assessment.expert && prompt.assessment.expert.explanation ?
    prompt.assessment.expert.explanation.environment : '';
  return `${competent ? 'competent' : 'not competent'} in ${env || '…'}`;
}

export function mount(root) {
  const status = statusBox();
  const list = el('ul', {class: 'cards', id: 'prompt-list', 'aria-live': 'polite'});
  const empty = el('p', {class: 'empty', id: 'inbox-empty'}, 'No prompts are waiting.');
  const cards = new Map();
  const answeredList = el('ul', {class: 'answered', id: 'answered-list'});
  const answered = new Map();
  root.append(el('p', {class: 'lead'}, 'Frames of environments the robots do not know. ' +
    'Your answer goes into their memory; the robot\'s next similar frame is then known.'),
  status, empty, list,
  el('h3', {}, 'Latest answers'),
  el('p', {class: 'hint'}, 'A wrong answer can be retracted: what it taught leaves the memory ' +
    'and the prompt waits for a new answer.'),
  answeredList);

  function removeAnswered(id) {
    const item = answered.get(id);
    if (!item) return;
    item.remove();
    answered.delete(id);
  }

  function addAnswered(prompt) {
    if (!prompt || prompt.status !== 'answered' || !prompt.answer || answered.has(prompt.id)) {
      return;
    }
    const a = prompt.answer;
    const retract = canWrite() ? el('button', {type: 'button', name: 'retract'}, 'Retract') : null;
    const item = el('li', {dataset: {answeredId: prompt.id}},
        `Prompt ${prompt.id} · ${prompt.robot} · ${a.competent ? 'competent' : 'not competent'}` +
        ` · ${a.by} · ${fmtTime(a.at)} `, retract);
    if (retract) {
      retract.addEventListener('click', async () => {
        retract.disabled = true;
        try {
          const res = await api.post(`/v1/prompts/${prompt.id}/retract`,
              {reason: 'retracted on the page'});
          showOk(status, `Answer to prompt ${prompt.id} retracted; ${res.retracted} memory ` +
            'entries removed. The prompt waits for a new answer.');
          removeAnswered(prompt.id);
          add(res.prompt);
        } catch (err) {
          showError(status, err);
          retract.disabled = false;
        }
      });
    }
    answered.set(prompt.id, item);
    answeredList.prepend(item);
    while (answered.size > 20) removeAnswered(answered.keys().next().value);
  }

  function refreshEmpty() { empty.hidden = cards.size > 0; }

  function removeCard(id) {
    const card = cards.get(id);
    if (!card) return;
    card.remove();
    cards.delete(id);
    api.revokeFrames(`prompt-${id}`);
    refreshEmpty();
  }

  function card(prompt) {
    const thumb = el('div', {class: 'thumb'}, el('span', {}, prompt.frame_url ? 'loading…' :
      'no image (embedding only)'));
    if (prompt.frame_url) {
      api.frameUrl(prompt.frame_url, `prompt-${prompt.id}`).then((url) => {
        replace(thumb, el('img', {src: url, alt: `frame from robot ${prompt.robot}`}));
      }).catch((err) => replace(thumb, el('span', {class: 'error'}, err.message)));
    }
    const item = el('li', {class: 'card prompt', dataset: {promptId: prompt.id}},
        thumb, el('div', {class: 'body'},
            el('h3', {}, `Prompt ${prompt.id} · `, el('span', {class: 'robot'}, prompt.robot)),
            details(prompt),
            canWrite() ? answerForm(prompt) : null));
    return item;
  }

  function answerForm(prompt) {
    const comment = el('textarea', {name: 'comment', rows: 2, maxlength: 2000});
    const make = el('input', {type: 'checkbox', name: 'make-statement'});
    const stmt = el('input', {type: 'text', name: 'statement', value: suggestion(prompt, false)});
    const stmtField = field('Statement', stmt,
        'saved after the answer, e.g. “not competent in lab rooms”');
    stmtField.hidden = true;
    make.addEventListener('change', () => { stmtField.hidden = !make.checked; });
    const box = statusBox();
    const answer = async (competent, button) => {
      for (const b of form.querySelectorAll('button')) b.disabled = true;
      try {
        const res = await api.post(`/v1/prompts/${prompt.id}/answer`,
            {competent, comment: comment.value});
        if (make.checked && stmt.value.trim()) {
          try {
            await api.post('/v1/statements', {text: stmt.value.trim(), skill: prompt.skill});
          } catch (err) {
            showError(box, err);
            for (const b of form.querySelectorAll('button')) b.disabled = true;
            setTimeout(() => removeCard(prompt.id), 4000);
            return;
          }
        }
        showOk(status, `Prompt ${prompt.id} answered ${competent ? 'competent' :
          'not competent'}; ${res.propagated || 0} frames between feedback points labelled too.`);
        removeCard(prompt.id);
      } catch (err) {
        showError(box, err);
        for (const b of form.querySelectorAll('button')) b.disabled = false;
        button.focus();
      }
    };
    const yes = el('button', {type: 'button', class: 'good', name: 'competent'}, 'Competent');
    const no = el('button', {type: 'button', class: 'bad', name: 'not-competent'}, 'Not competent');
    yes.addEventListener('click', () => answer(true, yes));
    no.addEventListener('click', () => answer(false, no));
    const form = el('form', {class: 'answer', onsubmit: (e) => e.preventDefault()},
        field('Comment (optional)', comment),
        el('div', {class: 'check'}, el('label', {}, make, ' Make this a statement')),
        stmtField,
        el('div', {class: 'buttons'}, yes, no), box);
    return form;
  }

  function add(prompt) {
    if (!prompt || prompt.status !== 'pending' || cards.has(prompt.id)) return;
    const c = card(prompt);
    cards.set(prompt.id, c);
    list.prepend(c);
    markTimedOut(c);
    refreshEmpty();
  }
  const clock = setInterval(() => { for (const c of cards.values()) markTimedOut(c); }, 1000);

  async function load() {
    try {
      const res = await api.get('/v1/prompts?status=pending&limit=100');
      const prompts = (res.prompts || []).slice().sort((a, b) => a.id - b.id);
      for (const p of prompts) add(p);
      const done = await api.get('/v1/prompts?status=answered&limit=20');
      for (const p of (done.prompts || []).slice().sort((a, b) => a.id - b.id)) addAnswered(p);
    } catch (err) {
      showError(status, err);
    }
    refreshEmpty();
  }

  const offs = [
    on('prompt.raised', (p) => add(p)),
    on('prompt.answered', (d) => {
      removeCard(d && d.prompt ? d.prompt.id : undefined);
      addAnswered(d && d.prompt);
    }),
    on('prompt.retracted', (d) => {
      removeAnswered(d && d.prompt ? d.prompt.id : undefined);
      add(d && d.prompt);
    }),
  ];
  load();
  return () => {
    clearInterval(clock);
    offs.forEach((off) => off());
    for (const id of cards.keys()) api.revokeFrames(`prompt-${id}`);
  };
}
