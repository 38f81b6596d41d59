// DOM helpers. Every piece of text goes through textContent or
// createTextNode: nothing user-supplied is ever parsed as HTML.

const SVG_NS = 'http://www.w3.org/2000/svg';

// el('button', {class: 'x', onclick: f, dataset: {id: 3}}, 'text', child, ...)
// Attribute values are set with setAttribute (never `style`, which the CSP
// forbids); `on*` keys become event listeners; strings become text nodes.
export function el(tag, attrs = {}, ...children) {
  return build(document.createElement(tag), attrs, children);
}

export function svg(tag, attrs = {}, ...children) {
  return build(document.createElementNS(SVG_NS, tag), attrs, children);
}

function build(node, attrs, children) {
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key.startsWith('on') && typeof value === 'function') {
      node.addEventListener(key.slice(2), value);
    } else if (key === 'dataset') {
      for (const [k, v] of Object.entries(value)) node.dataset[k] = String(v);
    } else if (key === 'text') {
      node.textContent = String(value);
    } else if (key === 'style') {
      throw new Error('inline styles are not allowed under the page CSP');
    } else if (value === true) {
      node.setAttribute(key, '');
    } else {
      node.setAttribute(key, String(value));
    }
  }
  append(node, children);
  return node;
}

export function append(node, children) {
  for (const child of children.flat(Infinity)) {
    if (child === undefined || child === null || child === false) continue;
    node.appendChild(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

export function clear(node) {
  while (node.firstChild) node.removeChild(node.firstChild);
  return node;
}

export function replace(node, ...children) {
  return append(clear(node), children);
}

export function fmtP(p) {
  return typeof p === 'number' && Number.isFinite(p) ? p.toFixed(2) : '–';
}

export function fmtTime(iso) {
  if (!iso) return '–';
  const d = new Date(iso);
  return Number.isNaN(d.getTime()) ? String(iso) : d.toLocaleString();
}

// A labelled form control: <label for=id>text</label><control id=id>.
let nextId = 0;
export function field(labelText, control, hint) {
  if (!control.id) control.id = `f${++nextId}`;
  return el('div', {class: 'field'},
      el('label', {for: control.id}, labelText), control,
      hint ? el('small', {class: 'hint'}, hint) : null);
}

export function uid(prefix = 'id') {
  return `${prefix}${++nextId}`;
}
