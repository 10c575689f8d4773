// The viewer's control panel: time slider with play/pause, colour mode, layer toggles, point
// size, camera reset and follow. Plain DOM, styled by injectStyle().
import { viridis } from './data.js';

const CSS = `
#liotrack-viewer{position:fixed;inset:0}
#liotrack-viewer canvas{display:block}
.lv-labels{position:absolute;inset:0}
.lv-id{font:600 12px system-ui,sans-serif;text-shadow:0 0 3px #000,0 0 2px #000;pointer-events:none}
.lv-panel{position:absolute;top:10px;left:10px;width:260px;background:rgba(24,27,33,.88);
  border:1px solid #333a44;border-radius:6px;padding:10px 12px;color:#e8e8e8;z-index:2}
.lv-panel h1{font-size:14px;margin:0 0 6px}
.lv-panel .row{margin:6px 0}
.lv-panel label{display:block;margin:2px 0;cursor:pointer}
.lv-panel input[type=range]{width:100%}
.lv-panel button{background:#2d3440;color:#eee;border:1px solid #47505e;border-radius:4px;padding:3px 10px;cursor:pointer}
.lv-panel a{color:#9fd0ff}
.lv-ramp{height:8px;border-radius:2px;margin-top:3px}
.lv-muted{color:#9aa3ad;font-size:12px}
.lv-time{position:absolute;left:290px;right:12px;bottom:12px;background:rgba(24,27,33,.88);
  border:1px solid #333a44;border-radius:6px;padding:8px 12px;z-index:2;display:flex;gap:10px;align-items:center}
.lv-time input{flex:1}
.lv-error{margin:40px;padding:16px;background:#3a2224;border:1px solid #8a3b3f;border-radius:6px;color:#fff}
`;

export function injectStyle() {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);
}

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.appendChild(c);
  return e;
}

export function buildPanel(root, opts) {
  const panel = el('div', { class: 'lv-panel' });
  panel.appendChild(el('h1', { text: opts.title }));
  panel.appendChild(el('div', { class: 'lv-muted' },
    el('a', { href: 'index.html', text: 'back to the report' })));

  // Colour mode.
  const mode = el('select', { id: 'lv-color' },
    el('option', { value: 'height', text: 'height' }),
    el('option', { value: 'label', text: 'static / dynamic label' }));
  const ramp = el('div', { class: 'lv-ramp' });
  const stops = [0, 0.25, 0.5, 0.75, 1].map((t) => {
    const c = viridis(t).map((v) => Math.round(255 * v));
    return `rgb(${c.join(',')}) ${100 * t}%`;
  });
  ramp.style.background = `linear-gradient(90deg, ${stops.join(',')})`;
  const rampText = el('div', { class: 'lv-muted',
    text: `${opts.zRange[0].toFixed(1)} m .. ${opts.zRange[1].toFixed(1)} m (2nd-98th percentile)` });
  const labelText = el('div', { class: 'lv-muted',
    text: opts.hasLabels ? 'grey: static, red: dynamic (label > 0)' : 'this map has no labels: all grey' });
  const showLegend = () => {
    const h = mode.value === 'height';
    ramp.style.display = rampText.style.display = h ? '' : 'none';
    labelText.style.display = h ? 'none' : '';
  };
  mode.addEventListener('change', () => { showLegend(); opts.onColorMode(mode.value); });
  panel.appendChild(el('div', { class: 'row' }, el('span', { text: 'Colour points by ' }), mode, ramp, rampText, labelText));
  showLegend();

  // Layers.
  const layerBox = el('div', { class: 'row' });
  for (const l of opts.layers) {
    const cb = el('input', { type: 'checkbox', 'data-layer': l.key });
    cb.checked = l.visible;
    cb.addEventListener('change', () => opts.onLayer(l.key, cb.checked));
    layerBox.appendChild(el('label', {}, cb, document.createTextNode(' ' + l.name)));
  }
  panel.appendChild(layerBox);

  // Point size, camera.
  const size = el('input', { type: 'range', min: '1', max: '6', step: '0.5', value: '2' });
  size.addEventListener('input', () => opts.onPointSize(Number(size.value)));
  panel.appendChild(el('div', { class: 'row' }, el('span', { text: 'Point size' }), size));
  const follow = el('input', { type: 'checkbox' });
  const home = el('button', { text: 'Reset view' });
  home.addEventListener('click', opts.onHome);
  panel.appendChild(el('div', { class: 'row' }, home,
    el('label', {}, follow, document.createTextNode(' follow the ego vehicle'))));
  panel.appendChild(el('div', { class: 'lv-muted',
    text: 'Drag: orbit. Right-drag or shift-drag: pan. Wheel: zoom. Space: play/pause, arrows: step.' }));
  root.appendChild(panel);

  // Time bar.
  const slider = el('input', { type: 'range', min: '0', max: String(Math.max(0, opts.nFrames - 1)), value: '0',
    id: 'lv-slider' });
  const play = el('button', { text: 'Play' });
  const speed = el('select', {}, ...[1, 2, 5, 10, 20].map((v) =>
    el('option', { value: String(v), text: v + ' fps' })));
  speed.value = '10';
  const info = el('span', { class: 'lv-muted', text: '' });
  const bar = el('div', { class: 'lv-time' }, play, speed, slider, info);
  if (opts.nFrames > 1) root.appendChild(bar);
  slider.addEventListener('input', () => opts.onFrame(Number(slider.value)));

  let timer = null;
  const stop = () => { clearInterval(timer); timer = null; play.textContent = 'Play'; };
  const toggle = () => {
    if (timer) return stop();
    play.textContent = 'Pause';
    timer = setInterval(() => {
      const next = (Number(slider.value) + 1) % opts.nFrames;
      slider.value = String(next);
      opts.onFrame(next);
    }, 1000 / Number(speed.value));
  };
  play.addEventListener('click', toggle);
  speed.addEventListener('change', () => { if (timer) { stop(); toggle(); } });
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'SELECT') return;
    if (e.code === 'Space') { e.preventDefault(); toggle(); }
    const step = e.code === 'ArrowRight' ? 1 : e.code === 'ArrowLeft' ? -1 : 0;
    if (step && opts.nFrames > 0) {
      const f = Math.max(0, Math.min(opts.nFrames - 1, Number(slider.value) + step));
      slider.value = String(f);
      opts.onFrame(f);
    }
  });

  return {
    showFrame: (f, t, boxes) => {
      info.textContent = `frame ${f + 1} / ${opts.nFrames}   t = ${Number(t).toFixed(2)} s   ${boxes} boxes`;
    },
    setSlider: (f) => { slider.value = String(f); },
    follow: () => follow.checked,
  };
}
