// Page-wide state and small UI pieces shared by the views.
import {el, replace} from './dom.js';

export const session = {name: '', role: ''};

// Roles that may change things (statements, knowledge, answers).
export function canWrite() {
  return session.role === 'expert' || session.role === 'admin';
}

// A tiny event bus: the SSE stream publishes, views subscribe while shown.
const listeners = new Map();
export function on(name, fn) {
  if (!listeners.has(name)) listeners.set(name, new Set());
  listeners.get(name).add(fn);
  return () => listeners.get(name).delete(fn);
}
export function emit(name, data) {
  for (const fn of listeners.get(name) || []) fn(data);
  for (const fn of listeners.get('*') || []) fn(name, data);
}

// Shows an error (an ApiError's problem detail) in a status element.
export function showError(box, err) {
  const p = err && err.problem ? err.problem : {};
  const parts = [el('strong', {}, p.title || 'Error'), ': ', err.message || String(err)];
  if (p.field) parts.push(el('span', {class: 'field-name'}, ` (field: ${p.field})`));
  box.classList.remove('ok');
  box.classList.add('error');
  box.hidden = false;
  replace(box, ...parts);
}

export function showOk(box, text) {
  box.classList.remove('error');
  box.classList.add('ok');
  box.hidden = false;
  replace(box, text);
}

export function statusBox() {
  return el('div', {class: 'status', role: 'status', 'aria-live': 'polite', hidden: true});
}

export function verdictClass(verdict) {
  return ['competent', 'incompetent', 'unknown'].includes(verdict) ? `v-${verdict}` : 'v-unknown';
}
