// The flapbody viewer: plays the motions of motion.js (window.FLAPBODY_MOTION, written by
// `flapbody view` and `flapbody report`) with three.js (three.min.js, global THREE).
// Ground frame: z up, as in the model files. Links are groups posed every frame by
// interpolating the recorded poses (position linearly, orientation by slerp); stroke reversals
// are recorded as frames of their own, so the wing pitch flips at its located time.
// URL parameters fix a view for tests and stills: ?motion=1&t=0.25&paused=1 (t in periods).
(function () {
  'use strict';
  // The viewer starts once the page has loaded: while a page loads the browser keeps compositing
  // frames (its loading indicator), and where WebGL runs on the CPU they delay the first frame.
  window.addEventListener('load', () => setTimeout(start, 0));

  function start() {
    // Marks of the opening's phases (scripts/viewer_open_time.js reads them).
    const mark = (phase) => performance.mark('flapbody:' + phase).startTime;
    const startedAt = mark('scripts');
    const D = window.FLAPBODY_MOTION;
    const info = document.getElementById('info');
    const fail = (msg) => { info.textContent = msg; throw new Error(msg); };
    // Names come from the model file: shown as text, never as markup.
    const esc = (text) => String(text).replace(/[&<>"]/g, (c) => `&#${c.charCodeAt(0)};`);
    if (!D) fail('motion.js did not load: open index.html from its own folder');
    if (typeof THREE === 'undefined') fail('three.min.js did not load');
    const G = D.geometry;
    const L = G.length_scale;
    const params = new URLSearchParams(window.location.search);

    // ---- scene ----
    // Two shader programs draw everything: one lit material (Lambert, every surface double-sided
    // and blended) and one line material. Where WebGL runs on the CPU (SwiftShader), compiling a
    // program is most of the time to the first frame, and a physically based one takes longest.
    const host = document.getElementById('view');
    const pixelRatio = window.devicePixelRatio || 1;
    const viewSize = () => [host.clientWidth || 800, host.clientHeight || 536];
    // The canvas has its size before the context exists: a resize reallocates the drawing buffer.
    const canvas = host.appendChild(document.createElement('canvas'));
    [canvas.width, canvas.height] = viewSize().map((n) => Math.floor(n * pixelRatio));
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    mark('context');
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf4f5f7);
    const camera = new THREE.PerspectiveCamera(35, 1, L * 0.01, L * 200);
    camera.up.set(0, 0, 1);
    camera.position.set(1.3 * L, -1.9 * L, 1.3 * L);
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.set(0, 0, 0);
    controls.update();
    scene.add(new THREE.HemisphereLight(0xffffff, 0x888899, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, -2, 3);
    scene.add(sun);

    const setQuat = (q, a, i) => q.set(a[i + 1], a[i + 2], a[i + 3], a[i]);  // stored (w,x,y,z)
    const place = (obj, pose) => {
      obj.position.set(pose[0], pose[1], pose[2]);
      setQuat(obj.quaternion, pose, 3);
    };
    const lit = (color, opacity = 1) => new THREE.MeshLambertMaterial(
      { color, opacity, side: THREE.DoubleSide, transparent: true });
    const lineMaterial = new THREE.LineBasicMaterial({ color: 0x777777 });
    const geometryOf = (points) => new THREE.BufferGeometry().setFromPoints(points);
    const lineOf = (points, material) => new THREE.Line(geometryOf(points), material || lineMaterial);
    addGrid(4 * L, 16, -1.2 * L);

    // A grid in the x-y plane (z up) below the model, its centre lines darker.
    function addGrid(size, divisions, z) {
      const minor = [], centre = [];
      for (let k = 0; k <= divisions; ++k) {
        const u = size * (k / divisions - 0.5), into = 2 * k === divisions ? centre : minor;
        into.push(new THREE.Vector3(u, -size / 2, z), new THREE.Vector3(u, size / 2, z),
                  new THREE.Vector3(-size / 2, u, z), new THREE.Vector3(size / 2, u, z));
      }
      for (const [points, color] of [[minor, 0xd6d8dd], [centre, 0xb0b4bc]])
        scene.add(new THREE.LineSegments(geometryOf(points), new THREE.LineBasicMaterial({ color })));
    }

    // ---- geometry in the link frames ----
    const links = G.links.map(() => {
      const g = new THREE.Group();
      scene.add(g);
      return g;
    });
    addShapes(links);
    addWings(links);
    addLines(links);

    function addShapes(links) {
      // Double-sided also because mesh files do not all wind their triangles outward.
      const bodyMaterial = lit(0x8a6d4b);
      for (const s of G.shapes) {
        let geo;
        if (s.kind === 'mesh') {
          geo = new THREE.BufferGeometry();
          geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(s.triangles), 3));
          geo.computeVertexNormals();
        } else if (s.kind === 'box') geo = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
        else if (s.kind === 'cylinder') {
          geo = new THREE.CylinderGeometry(s.size[0], s.size[0], s.size[2], 32);
          geo.rotateX(Math.PI / 2);  // three's cylinder runs along y, URDF's along z
        } else geo = new THREE.SphereGeometry(1, 40, 20);
        const mesh = new THREE.Mesh(geo, bodyMaterial);
        if (s.kind === 'ellipsoid' || s.kind === 'sphere') mesh.scale.set(s.size[0], s.size[1], s.size[2]);
        const holder = new THREE.Group();
        place(holder, s.origin);
        holder.add(mesh);
        links[s.link].add(holder);
      }
    }

    function addWings(links) {
      const wingColors = [0x3b7dd8, 0xd8893b, 0x3bb07a, 0x9b59b6];
      G.wings.forEach((w, i) => {
        const outline = w.leading.map((p) => new THREE.Vector2(p[0], p[1]))
          .concat(w.trailing.slice().reverse().map((p) => new THREE.Vector2(p[0], p[1])));
        const material = lit(wingColors[i % wingColors.length], 0.8);
        links[w.link].add(new THREE.Mesh(new THREE.ShapeGeometry(new THREE.Shape(outline)), material));
        const edge = outline.map((p) => new THREE.Vector3(p.x, p.y, 0));
        edge.push(edge[0].clone());
        links[w.link].add(lineOf(edge, new THREE.LineBasicMaterial({ color: 0x223344 })));
        // The leading edge in red: the pitch flip at a reversal is then easy to see.
        links[w.link].add(lineOf(w.leading.map((p) => new THREE.Vector3(p[0], p[1], 0)),
                                 new THREE.LineBasicMaterial({ color: 0xc0392b })));
      });
    }

    // Hinge axes through their child frames, stroke planes as dashed circles about the flap axes.
    function addLines(links) {
      for (const a of G.axes) {
        const p = new THREE.Vector3(...a.point), d = new THREE.Vector3(...a.direction);
        const half = (a.translation ? 0.3 : 0.6) * L;
        links[a.link].add(lineOf([p.clone().addScaledVector(d, -half), p.clone().addScaledVector(d, half)]));
      }
      const dashed = new THREE.LineBasicMaterial({ color: 0x999999 });
      for (const sp of G.stroke_planes) {
        // Dashes of L/20 with gaps of L/30, each dash drawn as its chord.
        const n = Math.max(12, Math.round((2 * Math.PI * sp.radius) / (L / 20 + L / 30)));
        const at = (phi) => new THREE.Vector3(sp.radius * Math.cos(phi), sp.radius * Math.sin(phi), 0);
        const dashes = [];
        for (let k = 0; k < n; ++k) dashes.push(at((2 * Math.PI * k) / n), at((2 * Math.PI * (k + 0.6)) / n));
        const holder = new THREE.Group();
        holder.position.set(...sp.center);
        holder.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1),
                                             new THREE.Vector3(...sp.normal).normalize());
        holder.add(new THREE.LineSegments(geometryOf(dashes), dashed));
        links[sp.link].add(holder);
      }
    }

    // ---- per-wing overlays in ground: tip trails and lift arrows ----
    const TRAIL = 80;
    const LIFT_SPAN = 0.4;  // arrow length, in spans, of a lift of half the weight
    const trails = G.wings.map(() => {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * TRAIL), 3));
      const line = new THREE.Line(geo, new THREE.LineBasicMaterial({ color: 0x2a5db0 }));
      line.frustumCulled = false;
      scene.add(line);
      return line;
    });
    const liftHead = lit(0xc0392b);
    const arrows = G.wings.map(() => {
      const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), L, 0xc0392b,
                                      0.12 * L, 0.06 * L);
      a.cone.material = liftHead;  // lit, as the other surfaces: no program of its own
      scene.add(a);
      return a;
    });

    // ---- playback ----
    const motions = D.motions;
    let current = 0;
    let t = 0;  // time since the motion's first frame [s]
    let stale = true;  // the picture no longer shows t, the camera or the size
    const M = () => motions[current];
    const duration = (m) => m.frames.time[m.frames.time.length - 1] - m.frames.time[0];
    const locate = (m, time) => {  // i with time[i] <= time < time[i + 1], and the fraction
      const ts = m.frames.time;
      let lo = 0, hi = ts.length - 1;
      if (time <= ts[0]) return [0, 0];
      if (time >= ts[hi]) return [hi - 1, 1];
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (ts[mid] <= time) lo = mid; else hi = mid;
      }
      const dt = ts[lo + 1] - ts[lo];
      return [lo, dt > 0 ? (time - ts[lo]) / dt : 0];
    };
    // Posing runs every frame: it writes into these instead of allocating.
    const lerp3 = (out, a, b, i, f) => out.set(a[i] + f * (b[i] - a[i]), a[i + 1] + f * (b[i + 1] - a[i + 1]),
                                               a[i + 2] + f * (b[i + 2] - a[i + 2]));
    const tip = new THREE.Vector3(), delta = new THREE.Vector3();
    const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
    const UP = new THREE.Vector3(0, 0, 1), DOWN = new THREE.Vector3(0, 0, -1);
    const tipAt = (m, time, w) => {
      const [i, f] = locate(m, time);
      return lerp3(tip, m.frames.tips[i], m.frames.tips[i + 1] || m.frames.tips[i], 3 * w, f);
    };

    // The camera follows the first drawn body, which a growing mode may carry away.
    const followed = links[G.shapes.length ? G.shapes[0].link : 0];
    const followedAt = new THREE.Vector3();
    function follow() {
      delta.subVectors(followed.position, followedAt);
      camera.position.add(delta);
      controls.target.add(delta);
      followedAt.copy(followed.position);
    }

    function pose(time) {
      const m = M();
      const [i, f] = locate(m, time);
      const fr = m.frames, j = Math.min(i + 1, fr.time.length - 1);
      links.forEach((g, k) => {
        lerp3(g.position, fr.poses[i], fr.poses[j], 7 * k, f);
        g.quaternion.slerpQuaternions(setQuat(qa, fr.poses[i], 7 * k + 3), setQuat(qb, fr.poses[j], 7 * k + 3), f);
      });
      poseOverlays(m, time, i, j, f);
      follow();
      describe(m, time, i);
    }

    // Tip trails over the last wingbeat and the lift arrows, interpolated like the poses.
    function poseOverlays(m, time, i, j, f) {
      const fr = m.frames, T = m.period, t0 = fr.time[0];
      G.wings.forEach((w, k) => {
        const pos = trails[k].geometry.attributes.position;
        for (let n = 0; n < TRAIL; ++n) {
          const p = tipAt(m, Math.max(t0, time - (T * n) / (TRAIL - 1)), k);
          pos.setXYZ(n, p.x, p.y, p.z);
        }
        pos.needsUpdate = true;
        const lift = fr.force[i][3 * k + 2] + f * (fr.force[j][3 * k + 2] - fr.force[i][3 * k + 2]);
        const len = (Math.abs(lift) / (0.5 * D.weight)) * LIFT_SPAN * L;
        arrows[k].visible = len > 1e-3 * L;
        lerp3(arrows[k].position, fr.force_at[i], fr.force_at[j], 3 * k, f);
        arrows[k].setDirection(lift >= 0 ? UP : DOWN);
        arrows[k].setLength(Math.max(len, 1e-6), Math.min(0.12 * L, 0.5 * len), Math.min(0.06 * L, 0.25 * len));
      });
    }

    function describe(m, time, i) {
      const fr = m.frames, n = (time - fr.time[0]) / m.period;
      const branches = fr.branches[i].map((b, k) => ' &middot; ' + esc(G.wings[k].name) + (b > 0 ? ' down' : ' up')).join('');
      let growth = '';
      if (m.multiplier) {
        const mod = Math.hypot(m.multiplier[0], m.multiplier[1]);
        growth = ` &middot; |mu| = ${mod.toFixed(3)} per period, |mu|^n = ${Math.pow(mod, Math.floor(n)).toFixed(2)}`;
      }
      info.innerHTML = `<b>${esc(D.geometry.model)}</b> (${esc(D.model)}): ${esc(m.description)}<br>` +
        `t = ${(1e3 * time).toFixed(2)} ms &middot; wingbeat ${Math.floor(n) + 1}, t/T = ${(n % 1).toFixed(3)}${branches}${growth}`;
    }

    function resize() {
      const [w, h] = viewSize();
      renderer.setSize(Math.floor(w * pixelRatio), Math.floor(h * pixelRatio), false);
      canvas.style.width = w + 'px';
      canvas.style.height = h + 'px';
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    window.addEventListener('resize', () => { resize(); redraw(); });
    resize();

    // ---- controls ----
    const playButton = document.getElementById('play');
    const scrub = document.getElementById('scrub');
    const speed = document.getElementById('speed');
    let playing = params.get('paused') !== '1';
    playButton.textContent = playing ? 'pause' : 'play';
    playButton.onclick = () => { playing = !playing; playButton.textContent = playing ? 'pause' : 'play'; };
    scrub.oninput = () => { t = (scrub.value / 1000) * duration(M()); redraw(); };
    const motionBar = document.getElementById('motions');
    const buttons = motions.map((m, k) => {
      const b = document.createElement('button');
      b.textContent = m.name;
      b.title = m.description;
      b.onclick = () => select(k);
      motionBar.appendChild(b);
      return b;
    });
    function select(k) {
      current = k;
      t = Math.min(t, duration(M()));
      buttons.forEach((b, i) => b.classList.toggle('on', i === k));
      redraw();
    }
    const wanted = params.get('motion');
    let start = 0;
    motions.forEach((m, k) => { if (wanted === m.name || wanted === String(k)) start = k; });
    select(start);
    t = Math.min((parseFloat(params.get('t')) || 0) * M().period, duration(M()));

    // Drawn only when something changed (playing, the slider, the camera, a motion, the size): a
    // paused view then costs nothing, and a CPU renderer is free for the rest.
    let last = null;
    function redraw() { stale = true; }
    controls.addEventListener('change', redraw);
    function draw() {
      stale = false;
      scrub.value = String(Math.round((1000 * t) / (duration(M()) || 1)));
      pose(M().frames.time[0] + t);
      controls.update();
      renderer.render(scene, camera);
    }
    function frame(now) {
      if (last !== null && playing) {
        const dur = duration(M());
        t += ((now - last) / 1000) * parseFloat(speed.value) * M().period;
        if (t > dur) t = dur > 0 ? t % dur : 0;
        stale = true;
      }
      last = now;
      if (stale) draw();
      window.requestAnimationFrame(frame);
    }
    const builtAt = mark('scene');
    draw();
    const renderedAt = mark('render');
    // By the second animation frame the first one has been composited.
    window.requestAnimationFrame(() => window.requestAnimationFrame(() => mark('presented')));
    window.requestAnimationFrame(frame);

    // ---- what a test reads: the viewer's own count of frames and reversals per motion ----
    const report = motions.map((m) => {
      const rev = [];
      const b = m.frames.branches;
      for (let i = 1; i < b.length; ++i)
        for (let w = 0; w < b[i].length; ++w) if (b[i][w] !== b[i - 1][w]) rev.push(m.frames.time[i]);
      return { name: m.name, frames: m.frames.time.length, reversal_times: rev };
    });
    document.getElementById('selftest').textContent = JSON.stringify(
      { three: THREE.REVISION, webgl: !!renderer.getContext(), motions: report,
        ms: { scripts_loaded: startedAt, scene_built: builtAt - startedAt,
              first_render: renderedAt - builtAt } });
    window.flapbodyViewer = { report, setTime: (s) => { t = s; redraw(); }, select };
  }
})();
