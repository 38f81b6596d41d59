// Robots: per robot, a live timeline of P(known) and signed P(competent)
// over its frames with the asks and answers marked (the paper's figures
// 7–13), and the latest frame with its verdict.
import uPlot from './vendor/uPlot.esm.js';
import * as api from './api.js';
import {el, field, fmtP, fmtTime, replace} from './dom.js';
import {on, showError, statusBox, verdictClass} from './ui.js';

const TABLE_ROWS = 12;

// uPlot's columns: x = frame sequence; P(known); signed competence;
// asks (at their P(known)); answers (+1 competent, −1 not competent).
function columns(points) {
  const x = [];
  const known = [];
  const comp = [];
  const asks = [];
  const answers = [];
  for (const p of points) {
    x.push(p.seq);
    if (p.kind === 'answer') {
      known.push(null);
      comp.push(null);
      asks.push(null);
      answers.push(p.answer === true ? 1 : p.answer === false ? -1 : 0);
    } else {
      known.push(typeof p.p_known === 'number' ? p.p_known : null);
      comp.push(typeof p.competence === 'number' ? p.competence : null);
      asks.push(p.asked ? (typeof p.p_known === 'number' ? p.p_known : 0) : null);
      answers.push(null);
    }
  }
  return [x, known, comp, asks, answers];
}

function chartOptions(width) {
  const noLine = () => null;
  return {
    width, height: 300,
    title: 'P(known) and signed P(competent) per frame',
    scales: {x: {time: false}, y: {range: [-1.05, 1.05]}},
    axes: [{label: 'frame (sequence)'}, {label: 'probability'}],
    series: [
      {label: 'seq'},
      {label: 'P(known)', stroke: '#2563eb', width: 2, spanGaps: true},
      {label: 'signed P(competent)', stroke: '#059669', width: 2, spanGaps: true},
      {label: 'asked', stroke: '#d97706', paths: noLine, points: {show: true, size: 11,
        fill: '#d97706'}},
      {label: 'answer (+1 / −1)', stroke: '#7c3aed', paths: noLine, points: {show: true, size: 11,
        fill: '#7c3aed'}},
    ],
  };
}

export function mount(root) {
  const status = statusBox();
  const picker = el('select', {name: 'robot', id: 'robot-select'});
  const robotTable = el('table', {class: 'list', id: 'robot-list'});
  const chartBox = el('div', {class: 'chart', id: 'timeline-chart'});
  const latest = el('div', {class: 'latest', id: 'robot-latest'});
  const pointTable = el('table', {class: 'list', id: 'timeline-table'});
  let robots = [];
  let points = [];
  let chart = null;
  let selected = '';

  root.append(el('p', {class: 'lead'}, 'What each robot saw and what kenning answered.'), status,
      robotTable, el('div', {class: 'row'}, field('Robot', picker)),
      el('div', {class: 'columns wide-left'}, chartBox, latest),
      el('h3', {}, 'Latest frames'), pointTable);

  function renderRobots() {
    replace(robotTable,
        el('thead', {}, el('tr', {}, ['Robot', 'Assessments', 'Last seen', 'Verdict', 'Action']
            .map((h) => el('th', {scope: 'col'}, h)))),
        el('tbody', {}, robots.length ? robots.map((r) => el('tr', {dataset: {robot: r.robot}},
            el('td', {}, el('button', {type: 'button', class: 'link', name: 'pick-robot',
              onclick: () => select(r.robot)}, r.robot)),
            el('td', {class: 'num'}, r.assessments), el('td', {}, fmtTime(r.last_seen)),
            el('td', {class: r.last ? verdictClass(r.last.verdict) : ''},
                r.last ? r.last.verdict : '–'),
            el('td', {}, r.last ? r.last.action : '–'))) :
          el('tr', {}, el('td', {colspan: 5, class: 'empty'}, 'No robot has sent a frame yet.'))));
    replace(picker, robots.map((r) => el('option', {value: r.robot, selected: r.robot === selected},
        r.robot)));
  }

  function renderChart() {
    const width = Math.max(320, chartBox.clientWidth || 640);
    const data = columns(points);
    if (!chart) {
      replace(chartBox);
      chart = new uPlot(chartOptions(width), data, chartBox);
    } else {
      chart.setData(data);
    }
  }

  function renderPoints() {
    const recent = points.slice(-TABLE_ROWS).reverse();
    replace(pointTable,
        el('thead', {}, el('tr', {}, ['Seq', 'Time', 'Kind', 'P(known)', 'Competence', 'Verdict',
          'Action', 'Source', 'Prompt'].map((h) => el('th', {scope: 'col'}, h)))),
        el('tbody', {}, recent.map((p) => el('tr', {dataset: {seq: p.seq, kind: p.kind,
          action: p.action || ''}},
        el('td', {class: 'num'}, p.seq), el('td', {}, fmtTime(p.time)),
        el('td', {}, p.kind === 'answer' ?
            `answer: ${p.answer ? 'competent' : 'not competent'}` : p.asked ? 'asked' : 'frame'),
        el('td', {class: 'num'}, fmtP(p.p_known)), el('td', {class: 'num'}, fmtP(p.competence)),
        el('td', {class: verdictClass(p.verdict)}, p.verdict || ''),
        el('td', {class: `action ${p.action || ''}`}, p.action || ''), el('td', {}, p.source || ''),
        el('td', {}, p.prompt_id ? String(p.prompt_id) : '')))));
  }

  async function renderLatest() {
    const robot = robots.find((r) => r.robot === selected);
    api.revokeFrames('robot');
    if (!robot) { replace(latest); return; }
    const last = robot.last;
    const img = el('div', {class: 'thumb large'}, robot.frame_url ? 'loading…' : 'no image');
    replace(latest, el('h3', {}, 'Latest frame'), img,
        last ? el('p', {class: `verdict ${verdictClass(last.verdict)}`, id: 'latest-verdict'},
            `${last.verdict} · ${last.action} · P(known) ${fmtP(last.p_known)} · ` +
            `competence ${fmtP(last.competence)}`) : null);
    if (robot.frame_url) {
      try {
        const url = await api.frameUrl(robot.frame_url, 'robot');
        replace(img, el('img', {src: url, alt: `latest frame of robot ${robot.robot}`}));
      } catch (err) {
        replace(img, el('span', {class: 'error'}, err.message));
      }
    }
  }

  async function select(robot) {
    selected = robot;
    picker.value = robot;
    if (chart) { chart.destroy(); chart = null; }
    points = [];
    renderRobots();
    try {
      const res = await api.get(`/v1/robots/${encodeURIComponent(robot)}/timeline?limit=1000`);
      points = res.points || [];
    } catch (err) {
      showError(status, err);
    }
    renderChart();
    renderPoints();
    renderLatest();
  }

  async function loadRobots() {
    try {
      const res = await api.get('/v1/robots');
      robots = res.robots || [];
      if (!selected && robots.length) selected = robots[0].robot;
      renderRobots();
      return true;
    } catch (err) {
      showError(status, err);
      return false;
    }
  }

  let reloadTimer = 0;
  const offs = [
    on('assessment', (d) => {
      if (!d || !d.robot) return;
      if (d.robot === selected && d.point && !points.some((p) => p.seq === d.point.seq)) {
        points.push(d.point);
        points.sort((a, b) => a.seq - b.seq);
        renderChart();
        renderPoints();
      }
      clearTimeout(reloadTimer);
      reloadTimer = setTimeout(async () => {
        const known = robots.some((r) => r.robot === d.robot);
        await loadRobots();
        if (!selected || (!known && robots.length === 1)) select(robots[0].robot);
        else if (d.robot === selected) renderLatest();
      }, 300);
    }),
  ];
  const onResize = () => { if (chart) chart.setSize({width: Math.max(320, chartBox.clientWidth),
    height: 300}); };
  window.addEventListener('resize', onResize);
  picker.addEventListener('change', () => select(picker.value));
  loadRobots().then(() => { if (selected) select(selected); });
  return () => {
    offs.forEach((off) => off());
    window.removeEventListener('resize', onResize);
    clearTimeout(reloadTimer);
    if (chart) chart.destroy();
    api.revokeFrames('robot');
  };
}
