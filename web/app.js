// The page shell: sign-in, the role, the navigation between views and
// the one event stream that feeds them.
import * as api from './api.js';
import {el, replace} from './dom.js';
import {session, emit, showError} from './ui.js';
import * as inbox from './inbox_view.js';
import * as statements from './statements_view.js';
import * as graph from './graph_view.js';
import * as robots from './robots_view.js';
import * as map from './map_view.js';
import * as audit from './audit_view.js';
import * as about from './about_view.js';

// Who sees what: the roles of each view, in one place (the server checks
// the same roles on every call). A view module exports
// mount(container) -> unmount().
const READERS = ['expert', 'auditor', 'admin'];
const VIEWS = [
  {id: 'inbox', title: 'Feedback inbox', roles: READERS, module: inbox},
  {id: 'statements', title: 'Statements', roles: READERS, module: statements},
  {id: 'graph', title: 'Knowledge graph', roles: READERS, module: graph},
  {id: 'robots', title: 'Robots', roles: READERS, module: robots},
  {id: 'map', title: 'Embedding map', roles: READERS, module: map},
  {id: 'audit', title: 'Audit', roles: ['auditor', 'admin'], module: audit},
  {id: 'about', title: 'About', roles: ['robot', ...READERS], module: about},
];
const EVENT_ROLES = READERS;

const $ = (id) => document.getElementById(id);
let current = null;
let events = null;

function visibleViews() {
  return VIEWS.filter((v) => v.roles.includes(session.role));
}

function renderNav() {
  const nav = $('nav');
  replace(nav, el('ul', {}, visibleViews().map((v) =>
    el('li', {}, el('a', {href: `#${v.id}`, id: `nav-${v.id}`}, v.title)))));
  nav.hidden = false;
}

function show(id) {
  const views = visibleViews();
  const view = views.find((v) => v.id === id) || views[0];
  if (!view) return;
  if (current && current.unmount) current.unmount();
  const container = $('view');
  replace(container);
  container.dataset.view = view.id;
  container.hidden = false;
  for (const a of document.querySelectorAll('#nav a')) {
    if (a.id === `nav-${view.id}`) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
  const section = el('section', {class: 'panel', id: `view-${view.id}`,
    'aria-labelledby': `title-${view.id}`},
  el('h2', {id: `title-${view.id}`}, view.title));
  container.appendChild(section);
  current = {view, unmount: view.module.mount(section)};
  document.title = `kenning — ${view.title}`;
}

function setLive(state, detail) {
  const live = $('live');
  live.className = `live ${state}`;
  live.textContent = state === 'open' ? 'live' : state === 'retrying' ? 'reconnecting…' : 'offline';
  live.title = detail || '';
}

async function signIn() {
  const whoami = await api.get('/v1/whoami');
  session.name = whoami.name;
  session.role = whoami.role;
  document.body.dataset.role = session.role;
  $('who-text').textContent = `${session.name} (${session.role})`;
  $('who').hidden = false;
  $('sign-in').hidden = true;
  renderNav();
  if (EVENT_ROLES.includes(session.role)) {
    events = api.openEvents((name, data) => emit(name, data), setLive);
  } else {
    setLive('closed', 'this role has no event stream');
  }
  show(location.hash.slice(1));
}

function signOut() {
  if (events) events.stop();
  events = null;
  if (current && current.unmount) current.unmount();
  current = null;
  api.setToken('');
  session.name = session.role = '';
  delete document.body.dataset.role;
  $('who').hidden = true;
  $('nav').hidden = true;
  $('view').hidden = true;
  replace($('view'));
  $('sign-in').hidden = false;
  $('token').value = '';
  $('token').focus();
}

async function start() {
  $('sign-in-form').addEventListener('submit', async (e) => {
    e.preventDefault();
    const box = $('sign-in-status');
    box.hidden = true;
    api.setToken($('token').value.trim());
    try {
      await signIn();
    } catch (err) {
      api.setToken('');
      showError(box, err);
    }
  });
  $('sign-out').addEventListener('click', signOut);
  window.addEventListener('hashchange', () => {
    if (session.role) show(location.hash.slice(1));
  });
  if (api.token()) {
    try {
      await signIn();
    } catch (err) {
      api.setToken('');
      showError($('sign-in-status'), err);
    }
  }
}

start();
