// The liotrack 3D viewer: the map point cloud, the ego trajectory and the tracked boxes with
// their ids over time, from window.LIOTRACK_VIEWER_DATA (viewer_data.js written by
// liotrack::report::write_report). Bundled with three.js into one IIFE script at set-up time
// (scripts/setup_viewer.sh), so the page opens from disk without a network.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DObject, CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';
import WebGL from 'three/addons/capabilities/WebGL.js';
import {
  bounds, buildBoxSegments, buildTrails, decodeBase64, decodeFloat32, hexToRgb, pointColors, toLinear,
} from './data.js';
import { buildPanel, injectStyle } from './ui.js';

function fail(root, message) {
  root.innerHTML = '';
  const div = document.createElement('div');
  div.className = 'lv-error';
  div.textContent = message;
  root.appendChild(div);
  window.liotrackViewer = { ready: false, error: message };
}

function start() {
  const root = document.getElementById('liotrack-viewer') || document.body;
  injectStyle();
  const data = window.LIOTRACK_VIEWER_DATA;
  if (!data) {
    console.error('liotrack viewer: viewer_data.js is missing or did not define LIOTRACK_VIEWER_DATA');
    fail(root, 'The viewer data (viewer_data.js) is missing.');
    return;
  }
  if (!WebGL.isWebGL2Available()) {
    fail(root, 'This browser cannot create a WebGL 2 context, which the 3D viewer needs.');
    return;
  }

  const renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0x14161a, 1);
  root.appendChild(renderer.domElement);
  const labelRenderer = new CSS2DRenderer();
  labelRenderer.domElement.className = 'lv-labels';
  root.appendChild(labelRenderer.domElement);

  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(50, 1, 0.05, 1e5);
  camera.up.set(0, 0, 1);  // the world frame is z-up
  const controls = new OrbitControls(camera, labelRenderer.domElement);
  controls.screenSpacePanning = true;

  const layers = {};  // key -> { name, objects: [THREE.Object3D], visible }
  const addLayer = (key, name, objects, visible = true) => {
    layers[key] = { name, objects, visible };
    for (const o of objects) {
      o.visible = visible;
      scene.add(o);
    }
  };

  // Maps.
  const maps = (data.maps || []).map((m) => {
    const positions = decodeFloat32(m.positions);
    const dynamic = m.dynamic ? decodeBase64(m.dynamic) : null;
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geom.setAttribute('color', new THREE.BufferAttribute(toLinear(pointColors(positions, dynamic, 'height', data.z_range)), 3));
    const mat = new THREE.PointsMaterial({ size: 2, sizeAttenuation: false, vertexColors: true });
    const points = new THREE.Points(geom, mat);
    return { key: 'map_' + m.key, name: m.name, positions, dynamic, points };
  });
  maps.forEach((m, i) => addLayer(m.key, m.name, [m.points], i === 0));
  const hasLabels = maps.some((m) => m.dynamic);

  // Trajectories and the ego marker.
  const trajectories = (data.trajectories || []).map((t) => {
    const positions = decodeFloat32(t.positions);
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    const dashed = t.key === 'ground_truth';
    const mat = dashed ? new THREE.LineDashedMaterial({ color: t.color, dashSize: 1.0, gapSize: 0.6 })
                       : new THREE.LineBasicMaterial({ color: t.key === 'estimate' ? '#4da3ff' : t.color });
    const line = new THREE.Line(geom, mat);
    if (dashed) {
      mat.color.set('#d0d0d0');
      line.computeLineDistances();
    }
    addLayer(t.key, t.name, [line]);
    return { key: t.key, positions };
  });
  const estimate = trajectories.find((t) => t.key === 'estimate');
  const ego = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), new THREE.MeshBasicMaterial({ color: '#4da3ff' }));
  ego.visible = false;
  scene.add(ego);

  // Boxes, trails and id labels (one buffer for all frames, a draw range per frame).
  const frames = data.frames || { t: [], ego: [], boxes: [] };
  const nFrames = frames.t.length;
  // Vertex colours are linear light in three.js; the ids' sRGB colours are converted so that the
  // screen shows exactly the index map's colours.
  const idRgb = new Map(Object.entries(data.ids || {}).map(([id, hex]) => [Number(id), toLinear(hexToRgb(hex))]));
  const idColor = (id) => idRgb.get(id) || [1, 1, 1];
  const idHex = (id) => data.ids[String(id)] || '#ffffff';
  const boxSeg = buildBoxSegments(frames.boxes, idColor);
  const boxGeom = new THREE.BufferGeometry();
  boxGeom.setAttribute('position', new THREE.BufferAttribute(boxSeg.positions, 3));
  boxGeom.setAttribute('color', new THREE.BufferAttribute(boxSeg.colors, 3));
  const boxLines = new THREE.LineSegments(boxGeom, new THREE.LineBasicMaterial({ vertexColors: true }));
  boxLines.frustumCulled = false;
  const trails = buildTrails(frames.boxes, idColor);
  const trailGeom = new THREE.BufferGeometry();
  trailGeom.setAttribute('position', new THREE.BufferAttribute(trails.positions, 3));
  trailGeom.setAttribute('color', new THREE.BufferAttribute(trails.colors, 3));
  const trailLines = new THREE.LineSegments(trailGeom, new THREE.LineBasicMaterial({
    vertexColors: true, transparent: true, opacity: 0.8 }));
  trailLines.frustumCulled = false;
  const labelGroup = new THREE.Group();
  if (nFrames > 0 && boxSeg.positions.length > 0) {
    addLayer('boxes', 'Tracked boxes', [boxLines]);
    addLayer('ids', 'Track ids', [labelGroup]);
    addLayer('trails', 'Trails (index map)', [trailLines]);
  }
  const labelPool = [];
  const label = (i) => {
    while (labelPool.length <= i) {
      const div = document.createElement('div');
      div.className = 'lv-id';
      const obj = new CSS2DObject(div);
      labelPool.push(obj);
      labelGroup.add(obj);
    }
    return labelPool[i];
  };

  let frame = 0;
  let colorMode = 'height';
  const setColorMode = (mode) => {
    colorMode = mode === 'label' ? 'label' : 'height';
    for (const m of maps) {
      m.points.geometry.setAttribute('color', new THREE.BufferAttribute(
        toLinear(pointColors(m.positions, m.dynamic, colorMode, data.z_range)), 3));
    }
    requestRender();
  };

  const setFrame = (f) => {
    frame = Math.max(0, Math.min(nFrames - 1, Math.round(f)));
    if (nFrames === 0) return;
    boxGeom.setDrawRange(boxSeg.start[frame], boxSeg.count[frame]);
    trailGeom.setDrawRange(0, trails.upTo[frame]);
    const boxes = frames.boxes[frame];
    boxes.forEach(([id, , x, y, z, , , h], i) => {
      const l = label(i);
      l.visible = true;
      l.element.textContent = String(id);
      l.element.style.color = idHex(id);
      l.position.set(x, y, z + 0.5 * h + 0.3);
    });
    for (let i = boxes.length; i < labelPool.length; ++i) labelPool[i].visible = false;
    const e = frames.ego[frame];
    if (estimate && e >= 0 && 3 * e + 2 < estimate.positions.length) {
      const p = estimate.positions.subarray(3 * e, 3 * e + 3);
      if (panel.follow() && ego.visible) {
        const d = new THREE.Vector3(p[0], p[1], p[2]).sub(ego.position);
        camera.position.add(d);
        controls.target.add(d);
        controls.update();
      }
      ego.position.set(p[0], p[1], p[2]);
      ego.visible = layers.estimate ? layers.estimate.visible : true;
    } else {
      ego.visible = false;
    }
    panel.showFrame(frame, frames.t[frame], boxes.length);
    requestRender();
  };

  const setLayer = (key, on) => {
    const l = layers[key];
    if (!l) return false;
    l.visible = !!on;
    for (const o of l.objects) o.visible = l.visible;
    if (key === 'estimate') ego.visible = l.visible && frames.ego[frame] >= 0;
    requestRender();
    return true;
  };

  // Fit the camera to everything there is.
  const all = maps.map((m) => m.positions).concat(trajectories.map((t) => t.positions), [boxSeg.positions]);
  const bb = bounds(all) || [[-10, -10, -1], [10, 10, 1]];
  const center = new THREE.Vector3().fromArray(bb[0]).add(new THREE.Vector3().fromArray(bb[1])).multiplyScalar(0.5);
  const radius = Math.max(5, new THREE.Vector3().fromArray(bb[1]).sub(new THREE.Vector3().fromArray(bb[0])).length() / 2);
  ego.scale.setScalar(Math.max(0.5, radius / 150));
  const home = () => {
    controls.target.copy(center);
    camera.position.copy(center).add(new THREE.Vector3(-0.35, -0.75, 0.75).multiplyScalar(1.6 * radius));
    camera.near = radius / 2000;
    camera.far = radius * 50;
    camera.updateProjectionMatrix();
    controls.update();
    requestRender();
  };

  let pending = false;
  function render() {
    pending = false;
    renderer.render(scene, camera);
    labelRenderer.render(scene, camera);
  }
  function requestRender() {
    if (!pending) {
      pending = true;
      requestAnimationFrame(render);
    }
  }
  const resize = () => {
    const w = root.clientWidth || window.innerWidth, h = root.clientHeight || window.innerHeight;
    renderer.setSize(w, h);
    labelRenderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    requestRender();
  };

  const panel = buildPanel(root, {
    title: data.title || 'liotrack',
    nFrames,
    layers: Object.entries(layers).map(([key, l]) => ({ key, name: l.name, visible: l.visible })),
    hasLabels,
    zRange: data.z_range,
    onFrame: setFrame,
    onLayer: setLayer,
    onColorMode: setColorMode,
    onPointSize: (s) => {
      for (const m of maps) m.points.material.size = s;
      requestRender();
    },
    onHome: home,
  });

  controls.addEventListener('change', requestRender);
  window.addEventListener('resize', resize);
  resize();
  home();
  setFrame(0);

  // For people scripting the page and for the browser test (viewer/test/browser_test.mjs).
  window.liotrackViewer = {
    ready: true,
    frameCount: nFrames,
    layers: () => Object.keys(layers),
    setFrame: (f) => { panel.setSlider(f); setFrame(f); },
    getFrame: () => frame,
    setLayer,
    setColorMode,
    render,
    canvas: renderer.domElement,
    stats: () => ({
      mapPoints: maps.reduce((s, m) => s + m.positions.length / 3, 0),
      boxes: nFrames ? frames.boxes[frame].length : 0,
      labels: labelPool.filter((l) => l.visible).length,
    }),
  };
}

if (document.readyState === 'loading') {
  document.addEventListener('DOMContentLoaded', start);
} else {
  start();
}
