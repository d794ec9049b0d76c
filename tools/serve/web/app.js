// The motiondb page: browse captures, play one, select frames and a node, find
// similar motions, watch them side by side, and see the evaluation.
const $ = (id) => document.getElementById(id);
const state = { body: null, colors: {}, nodes: {}, take: null, seq: null, stage: null, main: null,
                playing: true, frame: 0, results: [], phase: 0, last: 0, figure: null };

async function api(path) {
  const res = await fetch(path);
  const body = await res.json().catch(() => ({ error: `${res.status} ${res.statusText}` }));
  if (!res.ok) throw new Error(body.error || `${res.status}`);
  return body;
}

function banner(text) { const b = $('banner'); b.textContent = text; b.hidden = false; }

function element(tag, props = {}, children = []) {
  const e = document.createElement(tag);
  Object.assign(e, props);
  for (const c of children) e.append(c);
  return e;
}

// ---- the list ----

async function loadList() {
  const params = new URLSearchParams();
  if ($('filter-name').value) params.set('name', $('filter-name').value);
  if ($('filter-tag').value) params.set('tag', $('filter-tag').value);
  params.set('limit', '2000');
  const list = await api('/api/sequences?' + params);
  const ul = $('sequences');
  ul.replaceChildren();
  for (const s of list.sequences) {
    const li = element('li', { title: Object.entries(s.tags).map(([k, v]) => `${k}=${v}`).join('  ') },
                       [element('span', { className: 'frames', textContent: `${s.frames}` }), s.name]);
    li.dataset.id = s.id;
    if (state.seq && state.seq.id === s.id) li.classList.add('selected');
    li.addEventListener('click', () => select(s));
    ul.append(li);
  }
  $('count').textContent = `${list.sequences.length} of ${list.total} shown`;
}

// ---- the player ----

async function loadTake(id, from, to) {
  const info = await api(`/api/sequences/${id}`);
  const step = Math.max(1, Math.ceil(((to ?? info.frames) - (from ?? 0)) / 20000));
  const q = new URLSearchParams({ step });
  if (from !== undefined) q.set('from', from);
  if (to !== undefined) q.set('to', to);
  return api(`/api/sequences/${id}/positions?${q}`);
}

function highlight() {
  const name = $('node').value;
  return { name, leaves: state.nodes[name] ? state.nodes[name].leaves : [] };
}

async function select(s) {
  state.seq = s;
  for (const li of $('sequences').children) li.classList.toggle('selected', Number(li.dataset.id) === s.id);
  $('main-title').textContent = `${s.name} · ${s.frames} frames at ${s.fps.toFixed(1)} fps`;
  const json = await loadTake(s.id);
  state.json = json;
  $('frame').max = Math.max(0, json.frames.length - 1);
  $('from').value = 0;
  $('to').value = s.frames;
  $('from').max = $('to').max = s.frames;
  $('query').disabled = false;
  state.frame = 0;
  showMain();
  document.body.dataset.state = 'playing';
}

function showMain() {
  if (!state.figure || !state.json) return;
  if (state.main) state.stage.remove(state.main);
  state.take = new state.figure.Take(state.json, state.colors);
  state.main = new state.figure.View(state.stage, $('main-view'), state.take, highlight(), true);
}

function frameLabel() {
  if (!state.json) return '';
  const f = state.json.first_frame + Math.floor(state.frame) * state.json.step;
  return `frame ${f} of ${state.json.frame_count}`;
}

function tick(t) {
  const dt = state.last ? Math.min(0.1, (t - state.last) / 1000) : 0;
  state.last = t;
  if (state.json && state.playing) {
    const fps = state.json.fps / state.json.step;
    state.frame = (state.frame + dt * fps) % Math.max(1, state.json.frames.length);
    $('frame').value = Math.floor(state.frame);
  }
  if (state.main) state.main.show(Math.floor(state.frame));
  $('frame-label').textContent = frameLabel();
  // The example and its hits play in sync: each through its own range in the example's time.
  if (state.results.length) {
    const ex = state.results[0].take;
    const seconds = Math.max(0.5, ex.count / (ex.json.fps / ex.json.step));
    if (state.playing) state.phase = (state.phase + dt / seconds) % 1;
    for (const r of state.results) r.view.show(Math.floor(state.phase * r.take.count));
  }
}

// ---- queries ----

function scoreBars(hit, node) {
  const bars = element('div', { className: 'bars' });
  for (const n of state.body.nodes) {
    const score = hit.node_scores ? hit.node_scores[n.name] : undefined;
    const bar = element('span', { title: `${n.name}: ${score === undefined ? 'not scored' : score.toFixed(3)}` });
    bar.style.height = `${Math.max(2, Math.round(34 * Math.max(0, Math.min(1, score || 0))))}px`;
    bar.style.background = n.leaf ? n.color : '#9a9a9a';
    if (n.name === node) bar.classList.add('queried');
    bars.append(bar);
  }
  return bars;
}

function clearResults() {
  for (const r of state.results) state.stage.remove(r.view);
  state.results = [];
  $('hits').replaceChildren();
}

async function runQuery() {
  const node = $('node').value, from = Number($('from').value), to = Number($('to').value), top = Number($('top').value);
  $('query').disabled = true;
  $('query-status').textContent = 'searching…';
  document.body.dataset.state = 'querying';
  try {
    const q = new URLSearchParams({ seq: state.seq.id, frames: `${from}:${to}`, node, top });
    const answer = await api('/api/query?' + q);
    clearResults();
    $('results').hidden = false;
    $('results-title').textContent = `${answer.hits.length} hits for ${state.seq.name} [${from}, ${to}) on ${node} · ` +
      `${answer.stages.index.passed} candidates, ${answer.stages.exact.considered} aligned, ${(answer.seconds * 1000).toFixed(1)} ms`;
    const rows = [{ example: true, id: state.seq.id, name: state.seq.name, frames: [from, Math.min(to, state.seq.frames)] },
                  ...answer.hits];
    const takes = await Promise.all(rows.map((h) => loadTake(h.id, h.frames[0], h.frames[1])));
    rows.forEach((hit, i) => {
      const view = element('div', { className: 'view' });
      const card = element('div', { className: hit.example ? 'hit example' : 'hit' }, [view]);
      const label = element('div', { className: 'label' });
      if (hit.example) label.append(element('b', { textContent: 'example ' }), `${hit.name} [${hit.frames[0]}, ${hit.frames[1]})`);
      else label.append(element('b', { textContent: `#${i} ` }), `${hit.name} · score ${hit.score.toFixed(3)} · [${hit.frames[0]}, ${hit.frames[1]})`);
      card.append(label);
      if (!hit.example) card.append(scoreBars(hit, node));
      const links = element('div');
      links.append(element('a', { href: `/api/sequences/${hit.id}/export.bvh?from=${hit.frames[0]}&to=${hit.frames[1]}`,
                                  textContent: 'BVH', download: '' }));
      card.append(links);
      $('hits').append(card);
      if (state.figure) {
        const take = new state.figure.Take(takes[i], state.colors);
        state.results.push({ take, view: new state.figure.View(state.stage, view, take, highlight(), false) });
      }
    });
    $('hits').dataset.count = answer.hits.length;
    state.phase = 0;
    $('query-status').textContent = '';
    document.body.dataset.state = 'results';
  } catch (e) {
    $('query-status').textContent = e.message;
    document.body.dataset.state = 'error';
  } finally {
    $('query').disabled = false;
  }
}

// ---- evaluation ----

async function runEval() {
  const column = $('eval-column').value, node = $('eval-node').value;
  $('eval-status').textContent = 'evaluating (leave-one-out)…';
  try {
    const q = new URLSearchParams({ column, node });
    const r = await api('/api/eval?' + q);
    const rows = [element('tr', {}, ['class', 'queries', 'P@1', 'P@10', 'R-prec', 'AP'].map((h) => element('th', { textContent: h })))];
    const row = (name, m) => element('tr', {}, [name, m.queries, m.p_at_1.toFixed(3), m.p_at_10.toFixed(3),
                                                 m.r_precision.toFixed(3), m.map.toFixed(3)].map((v) => element('td', { textContent: v })));
    for (const [label, m] of Object.entries(r.classes)) rows.push(row(label, m));
    rows.push(row('all (mAP)', r.overall));
    $('eval-table').replaceChildren(...rows);
    $('eval-plot').src = '/api/eval/plot.svg?' + q;
    $('eval-plot').hidden = false;
    $('eval-status').textContent = `${r.overall.queries} queries` + (r.every > 1 ? ` (every ${r.every}th)` : '') +
      `, median ${r.latency_ms.median.toFixed(1)} ms`;
  } catch (e) {
    $('eval-status').textContent = e.message;
  }
}

// ---- start ----

async function start() {
  const [info, body, tags] = await Promise.all([api('/api/info'), api('/api/body'), api('/api/tags')]);
  state.body = body;
  for (const n of body.nodes) { state.colors[n.name] = n.color; state.nodes[n.name] = n; }
  $('info').textContent = `${info.database} · ${info.sequences} captures · ${info.index ? 'indexed' : 'no index: queries need `motiondb index build`'}`;
  for (const sel of [$('node'), $('eval-node')])
    for (const n of body.nodes) sel.append(element('option', { value: n.name, textContent: n.name }));
  for (const [k, values] of Object.entries(tags)) {
    $('eval-column').append(element('option', { value: k, textContent: k }));
    for (const v of values) $('filter-tag').append(element('option', { value: `${k}=${v}`, textContent: `${k} = ${v}` }));
  }
  if ([...$('eval-column').options].some((o) => o.value === 'content')) $('eval-column').value = 'content';
  try {
    if (!info.three) throw new Error('three.js was not fetched when motiondb was built');
    state.figure = await import('/static/figure.js');
    state.stage = new state.figure.Stage($('gl'));
    state.stage.onFrame = tick;
  } catch (e) {
    banner(`No 3D view: ${e.message}. Lists, queries and downloads still work.`);
    const loop = (t) => { tick(t); requestAnimationFrame(loop); };
    requestAnimationFrame(loop);
  }
  $('filter-name').addEventListener('input', () => loadList().catch((e) => banner(e.message)));
  $('filter-tag').addEventListener('change', () => loadList().catch((e) => banner(e.message)));
  $('play').addEventListener('click', () => { state.playing = !state.playing; $('play').innerHTML = state.playing ? '&#10074;&#10074;' : '&#9654;'; });
  $('play').innerHTML = '&#10074;&#10074;';
  $('frame').addEventListener('input', () => { state.playing = false; state.frame = Number($('frame').value); $('play').innerHTML = '&#9654;'; });
  const here = () => (state.json ? state.json.first_frame + Math.floor(state.frame) * state.json.step : 0);
  $('set-from').addEventListener('click', () => { $('from').value = here(); });
  $('set-to').addEventListener('click', () => { $('to').value = here() + 1; });
  $('node').addEventListener('change', () => { showMain(); });
  $('query').addEventListener('click', () => runQuery());
  $('eval-run').addEventListener('click', () => runEval());
  for (const [tab, section] of [['tab-browse', 'browse'], ['tab-eval', 'evaluation']])
    $(tab).addEventListener('click', () => {
      for (const t of document.querySelectorAll('.tab')) t.classList.toggle('active', t.id === tab);
      $('browse').hidden = section !== 'browse';
      $('evaluation').hidden = section !== 'evaluation';
    });
  await loadList();
  document.body.dataset.state = 'ready';
}

start().catch((e) => { banner(`The page could not start: ${e.message}`); document.body.dataset.state = 'error'; });
