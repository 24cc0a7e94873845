// src/analysis/view/BedView.js: the interactive 3-D view of report.html (docs/analysis.md,
// "The 3-D view"). Compiled into the library (src/analysis/ReportView.cpp) and inlined in
// every report: it reads the meta block (#bv-meta), the deflated data block (#bv-data)
// and three.js r111 (#bv-three, deflated), then draws every pellet from its shape at its
// pose, one THREE.InstancedMesh per pellet kind. Coordinates are the bed's: mm, z up, the
// column axis x = y = 0, the base at z = 0.
//
// window.vdbpackView is what tools/check-report-view.py reads: firstFrameMs (ms after the
// navigation started, when the first frame is drawn), frames (frames drawn), error, and
// benchmark(frames) (turns the bed once and resolves with the frames per second).
(function () {
  'use strict';
  var view = window.vdbpackView = { firstFrameMs: null, frames: 0, error: null, benchmark: null,
                                    stages: { script: performance.now() } };
  var message = document.getElementById('bv-message');
  var stage = document.getElementById('bv-stage');

  function fail(text) {
    view.error = text;
    message.textContent = 'The interactive view is not available: ' + text + ' The pictures below show the bed.';
    message.style.display = '';
  }

  // null without WebGL, else whether it is drawn in software (SwiftShader, llvmpipe):
  // there the view draws without multisampling, at one pixel per CSS pixel.
  function webglKind() {
    try {
      var gl = window.WebGLRenderingContext && document.createElement('canvas').getContext('webgl');
      if (!gl) return null;
      var ext = gl.getExtension('WEBGL_debug_renderer_info');
      var name = ext ? String(gl.getParameter(ext.UNMASKED_RENDERER_WEBGL)) : '';
      var lose = gl.getExtension('WEBGL_lose_context');
      if (lose) lose.loseContext();
      return { software: /swiftshader|llvmpipe|software/i.test(name), renderer: name };
    } catch (e) {
      return null;
    }
  }

  // The bytes of a base64, zlib-deflated script element.
  async function inflate(id) {
    var b64 = document.getElementById(id).textContent.trim();
    var response = await fetch('data:application/octet-stream;base64,' + b64);
    var stream = response.body.pipeThrough(new DecompressionStream('deflate'));
    return new Uint8Array(await new Response(stream).arrayBuffer());
  }

  // Colour ramp (viridis, 5 stops) at t in [0, 1].
  var RAMP = [[0x44, 0x01, 0x54], [0x3b, 0x52, 0x8b], [0x21, 0x91, 0x8c], [0x5e, 0xc9, 0x62], [0xfd, 0xe7, 0x25]];
  function ramp(t, out) {
    t = Math.min(1, Math.max(0, isFinite(t) ? t : 0)) * (RAMP.length - 1);
    var i = Math.min(RAMP.length - 2, Math.floor(t)), f = t - i;
    for (var c = 0; c < 3; ++c) out[c] = (RAMP[i][c] * (1 - f) + RAMP[i + 1][c] * f) / 255;
    return out;
  }
  function rampCss() {
    return 'linear-gradient(to right, ' + RAMP.map(function (c) { return 'rgb(' + c.join(',') + ')'; }).join(', ') + ')';
  }
  function hex(c) { return '#' + ('00000' + c.toString(16)).slice(-6); }
  function fmt(v, d) { return isFinite(v) ? Number(v).toFixed(d) : '–'; }
  function esc(s) { return String(s).replace(/[&<>"]/g, function (c) { return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]; }); }

  // --- Tessellation: one geometry per kind, in its body frame (COM at the origin). ---

  // A polygon of n sides with the area of the circle of radius r has circumradius
  // r sqrt(2 pi / (n sin(2 pi / n))): prisms keep their true volume.
  function equalAreaRadius(r, n) { return r * Math.sqrt(2 * Math.PI / (n * Math.sin(2 * Math.PI / n))); }

  function prismGeometry(k, segments) {
    var n = 2 * segments; // points of a full circle (three.js puts 2 x curveSegments on an arc)
    var shape = new THREE.Shape();
    shape.absarc(0, 0, equalAreaRadius(k.diameter / 2, n), 0, 2 * Math.PI, false);
    k.holes.forEach(function (h) {
      var p = new THREE.Path();
      p.absarc(h.x, h.y, equalAreaRadius(h.diameter / 2, n), 0, 2 * Math.PI, true);
      shape.holes.push(p);
    });
    var g = new THREE.ExtrudeBufferGeometry(shape, { depth: k.height, bevelEnabled: false, curveSegments: segments });
    g.translate(0, 0, -k.height / 2);
    return g;
  }

  // The outline of n lobes of diameter dl on the circle rc, united with the polygon
  // through their centres: each lobe's outer arc, joined to the next at the point where
  // the two circles cross, or along the polygon edge when they do not reach each other.
  function lobedGeometry(k, segments) {
    var n = k.lobes, r = k.lobe_diameter / 2, rc = k.centre_radius;
    var s = 2 * rc * Math.sin(Math.PI / n); // distance of neighbouring centres
    var c = [];
    for (var i = 0; i < n; ++i) c.push([rc * Math.cos(2 * Math.PI * i / n), rc * Math.sin(2 * Math.PI * i / n)]);
    // the arc of lobe i ends at angle endA[i] and lobe i + 1's starts at startA[i + 1]
    var endA = [], startA = [];
    for (i = 0; i < n; ++i) {
      var a = c[i], b = c[(i + 1) % n];
      if (s <= 2 * r) {
        var out = 2 * Math.PI * i / n + Math.PI / n, d = Math.sqrt(r * r - s * s / 4);
        var px = (a[0] + b[0]) / 2 + d * Math.cos(out), py = (a[1] + b[1]) / 2 + d * Math.sin(out);
        endA[i] = Math.atan2(py - a[1], px - a[0]);
        startA[(i + 1) % n] = Math.atan2(py - b[1], px - b[0]);
      } else {
        endA[i] = Math.atan2(b[1] - a[1], b[0] - a[0]);
        startA[(i + 1) % n] = Math.atan2(a[1] - b[1], a[0] - b[0]);
      }
    }
    var shape = new THREE.Shape();
    for (i = 0; i < n; ++i) {
      var e = endA[i];
      while (e <= startA[i]) e += 2 * Math.PI;
      shape.absarc(c[i][0], c[i][1], r, startA[i], e, false);
    }
    var g = new THREE.ExtrudeBufferGeometry(shape, { depth: k.length, bevelEnabled: false, curveSegments: segments });
    g.translate(0, 0, -k.length / 2);
    return g;
  }

  function meshGeometry(k, block) {
    var g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(block, k.points.offset, k.points.count), 3));
    g.setIndex(new THREE.BufferAttribute(new Uint32Array(block, k.indices.offset, k.indices.count), 1));
    g.computeVertexNormals();
    return g;
  }

  // The same triangles on shared vertices (equal position and normal): the vertex shader
  // then runs once per vertex rather than three times per triangle, for every instance.
  function indexed(g) {
    var p = g.attributes.position.array, nrm = g.attributes.normal.array, key = new Map();
    var pos = [], nor = [], idx = [];
    for (var v = 0; v < p.length / 3; ++v) {
      var k = [0, 1, 2, 3, 4, 5].map(function (c) {
        return Math.round((c < 3 ? p[3 * v + c] : nrm[3 * v + c - 3]) * (c < 3 ? 1e4 : 1e3));
      }).join(',');
      var at = key.get(k);
      if (at === undefined) {
        at = pos.length / 3;
        key.set(k, at);
        pos.push(p[3 * v], p[3 * v + 1], p[3 * v + 2]);
        nor.push(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]);
      }
      idx.push(at);
    }
    var out = new THREE.BufferGeometry();
    out.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
    out.setAttribute('normal', new THREE.Float32BufferAttribute(nor, 3));
    out.setIndex(idx);
    g.dispose();
    return out;
  }

  function kindGeometry(k, segments, block) {
    if (k.shape === 'sphere') return new THREE.SphereBufferGeometry(k.diameter / 2, 2 * segments, segments);
    if (k.shape === 'prism') return indexed(prismGeometry(k, segments));
    if (k.shape === 'lobed') return indexed(lobedGeometry(k, segments));
    if (k.shape === 'mesh') return meshGeometry(k, block);
    throw new Error('unknown pellet shape "' + k.shape + '"');
  }

  // Volume of a closed triangle geometry (mm^3), to check the tessellation against the shape.
  function geometryVolume(g) {
    var p = g.attributes.position.array, idx = g.index ? g.index.array : null;
    var n = idx ? idx.length : p.length / 3, v = 0;
    for (var t = 0; t < n; t += 3) {
      var a = 3 * (idx ? idx[t] : t), b = 3 * (idx ? idx[t + 1] : t + 1), c = 3 * (idx ? idx[t + 2] : t + 2);
      v += p[a] * (p[b + 1] * p[c + 2] - p[b + 2] * p[c + 1]) - p[a + 1] * (p[b] * p[c + 2] - p[b + 2] * p[c]) +
           p[a + 2] * (p[b] * p[c + 1] - p[b + 1] * p[c]);
    }
    return Math.abs(v / 6);
  }

  // A material whose colour is the attribute instColor of each instance (r111's
  // InstancedMesh has no instance colours of its own).
  function instanceColoured(material) {
    material.vertexColors = THREE.VertexColors;
    material.onBeforeCompile = function (shader) {
      shader.vertexShader = 'attribute vec3 instColor;\n' +
        shader.vertexShader.replace('#include <color_vertex>', '#include <color_vertex>\n\tvColor.xyz = instColor;');
    };
    return material;
  }

  function build(meta, block, gpu) {
    var N = meta.pellets, R = meta.column.radius, H = meta.packing_height;
    var ids = new Int32Array(block, meta.sections.id.offset, meta.sections.id.count);
    var kindOf = new Int32Array(block, meta.sections.kind.offset, meta.sections.kind.count);
    var pos = new Float32Array(block, meta.sections.position.offset, meta.sections.position.count);
    var quat = new Float32Array(block, meta.sections.quaternion.offset, meta.sections.quaternion.count);
    var touching = new Int32Array(block, meta.sections.touching.offset, meta.sections.touching.count);

    // Per pellet: its tilt, its ring, its neighbours.
    var indexOfId = new Map(), tilt = new Float32Array(N), ring = new Int32Array(N), zTop = 0;
    var rings = meta.rings.voidage, ringWidth = meta.rings.width;
    var radius = meta.kinds.map(function (k) {
      if (k.shape === 'sphere') return k.diameter / 2;
      if (k.shape === 'prism') return Math.hypot(k.diameter / 2, k.height / 2);
      if (k.shape === 'lobed') return Math.hypot(k.centre_radius + k.lobe_diameter / 2, k.length / 2);
      var p = new Float32Array(block, k.points.offset, k.points.count), m = 0;
      for (var i = 0; i < p.length; i += 3) m = Math.max(m, Math.hypot(p[i], p[i + 1], p[i + 2]));
      return m;
    });
    for (var i = 0; i < N; ++i) {
      indexOfId.set(ids[i], i);
      var qx = quat[4 * i + 1], qy = quat[4 * i + 2];
      var az = 1 - 2 * (qx * qx + qy * qy); // z of the body z axis in the world
      tilt[i] = Math.acos(Math.min(1, Math.abs(az))) * 180 / Math.PI;
      var r = Math.hypot(pos[3 * i], pos[3 * i + 1]);
      ring[i] = ringWidth > 0 ? Math.min(rings.length - 1, Math.max(0, Math.floor((R - r) / ringWidth))) : -1;
      zTop = Math.max(zTop, pos[3 * i + 2] + radius[kindOf[i]]);
    }
    var neighbours = new Array(N);
    for (i = 0; i < N; ++i) neighbours[i] = [];
    for (i = 0; i + 1 < touching.length; i += 2) {
      var a = indexOfId.get(touching[i]), b = indexOfId.get(touching[i + 1]);
      if (a === undefined || b === undefined) continue;
      neighbours[a].push(touching[i + 1]);
      neighbours[b].push(touching[i]);
    }

    // Renderer, camera, controls.
    document.getElementById('bv-view').style.display = '';
    var renderer = new THREE.WebGLRenderer({ antialias: !gpu.software, powerPreference: 'high-performance' });
    renderer.setPixelRatio(gpu.software ? 1 : window.devicePixelRatio || 1);
    view.renderer = gpu.renderer;
    renderer.setClearColor(0xf7f7f7);
    renderer.localClippingEnabled = true;
    stage.insertBefore(renderer.domElement, stage.firstChild);
    var scene = new THREE.Scene();
    var camera = new THREE.PerspectiveCamera(35, 1, 0.1, 100000);
    camera.up.set(0, 0, 1);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    var zView = Math.max(H > 0 ? H : zTop, 1e-3);
    var target0 = new THREE.Vector3(0, 0, 0.5 * Math.min(zView, zTop));
    function resetView() {
      // the bed's bounding sphere fills the view, seen from above and to the side
      var dist = 1.1 * Math.hypot(R, target0.z) / Math.sin(35 * Math.PI / 360);
      var d = new THREE.Vector3(0.5, -0.8, 0.6).normalize().multiplyScalar(dist);
      controls.target.copy(target0);
      camera.position.copy(target0).add(d);
      controls.update();
    }
    // Lit faces stay below their full colour (0.35 + 0.5 at most), which the unlit cut
    // faces show.
    scene.add(new THREE.AmbientLight(0xffffff, 0.35));
    var sun = new THREE.DirectionalLight(0xffffff, 0.5);
    sun.position.set(0.4, -0.6, 1);
    camera.add(sun);
    scene.add(camera);

    // The clipping plane, set on every material while a cut is shown (a plane costs the
    // software renderer a third of its frame rate); three.js keeps both shader variants.
    var plane = new THREE.Plane(new THREE.Vector3(0, 0, -1), 1e9);
    var planes = [], clipped = [];
    function clipping(on) {
      clipped.forEach(function (m) {
        if ((m.clippingPlanes.length > 0) === on) return;
        m.clippingPlanes = on ? [plane] : [];
        m.needsUpdate = true;
      });
    }

    // Pellets: per kind an instanced mesh lit from the camera, and the same instances'
    // back faces unlit in their colours, which show where the plane cuts a pellet.
    var segments = N > 2000 ? 6 : N > 500 ? 10 : 16;

    // Software WebGL (SwiftShader) spends tens of microseconds on every instance of an
    // instanced draw and about a microsecond on every triangle: there a bed of more than
    // 500 pellets turns as discs, one point of its kind's size at each centre of mass, and
    // is drawn in full again when it stops.
    var disc = (function () {
      var c = document.createElement('canvas');
      c.width = c.height = 64;
      var g = c.getContext('2d');
      g.fillStyle = '#ffffff';
      g.beginPath();
      g.arc(32, 32, 30, 0, 2 * Math.PI);
      g.fill();
      return new THREE.CanvasTexture(c);
    })();
    function proxyPoints(k, members, size) {
      var P = new Float32Array(3 * members.length), C = new Float32Array(P.length);
      members.forEach(function (i, slot) { P.set([pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]], 3 * slot); });
      var g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(P, 3));
      g.setAttribute('color', new THREE.BufferAttribute(C, 3));
      var points = new THREE.Points(g, new THREE.PointsMaterial({ size: size, map: disc, alphaTest: 0.5,
        vertexColors: THREE.VertexColors, clippingPlanes: planes }));
      points.visible = false;
      points.userData.vertices = 1;
      scene.add(points);
      return points;
    }

    var kinds = meta.kinds.map(function (k, kn) {
      var g = kindGeometry(k, segments, block);
      var v = geometryVolume(g);
      if (!(k.shape === 'mesh' && k.decimated) && Math.abs(v - k.volume) > 0.03 * k.volume)
        throw new Error('the tessellation of kind ' + k.name + ' has volume ' + v.toFixed(3) + ' mm^3, the shape ' +
                        k.volume.toFixed(3) + ' mm^3');
      var members = [];
      for (var i = 0; i < N; ++i) if (kindOf[i] === kn) members.push(i);
      var colours = new THREE.InstancedBufferAttribute(new Float32Array(3 * Math.max(1, members.length)), 3);
      g.setAttribute('instColor', colours);

      var front = new THREE.InstancedMesh(g, instanceColoured(new THREE.MeshLambertMaterial({ clippingPlanes: planes })), members.length);
      var back = new THREE.InstancedMesh(g, instanceColoured(new THREE.MeshBasicMaterial({ side: THREE.BackSide, clippingPlanes: planes })), members.length);
      var m = new THREE.Matrix4(), q = new THREE.Quaternion(), p = new THREE.Vector3(), one = new THREE.Vector3(1, 1, 1);
      members.forEach(function (i, slot) {
        p.set(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
        q.set(quat[4 * i + 1], quat[4 * i + 2], quat[4 * i + 3], quat[4 * i]);
        front.setMatrixAt(slot, m.compose(p, q, one));
      });
      back.instanceMatrix = front.instanceMatrix;
      back.visible = false;
      front.frustumCulled = back.frustumCulled = false; // the geometry's sphere is not the instances'
      front.userData.members = members;
      scene.add(front);
      scene.add(back);
      var kind = { meta: k, front: front, back: back, colours: colours, members: members, full: g, proxy: null,
                   triangles: (g.index ? g.index.count : g.attributes.position.count) / 3 };
      if (gpu.software && N > 500) kind.proxy = proxyPoints(k, members, 1.6 * radius[kn] / Math.tan(35 * Math.PI / 360));
      return kind;
    });

    // The column, the tubes and the base as a transparent shell.
    var colH = meta.column.height > 0 ? meta.column.height : 1.05 * zTop;
    // The near half of the wall would veil the bed: the wall shows its far half (its
    // inner faces seen from outside) and its rims; the tubes show both halves.
    var shellMaterial = new THREE.MeshLambertMaterial({ color: 0x8fa3b8, transparent: true, opacity: 0.18, side: THREE.BackSide, depthWrite: false, clippingPlanes: planes });
    var lineMaterial = new THREE.LineBasicMaterial({ color: 0x7a8a9a, clippingPlanes: planes });
    function shellCylinder(x, y, rad, opacity, side) {
      var g = new THREE.CylinderBufferGeometry(rad, rad, colH, 64, 1, true);
      g.rotateX(Math.PI / 2);
      g.translate(x, y, colH / 2);
      var mat = shellMaterial.clone();
      mat.opacity = opacity;
      mat.side = side;
      scene.add(new THREE.Mesh(g, mat));
      [0, colH].forEach(function (z) {
        var pts = [];
        for (var a = 0; a <= 64; ++a) pts.push(new THREE.Vector3(x + rad * Math.cos(a * Math.PI / 32), y + rad * Math.sin(a * Math.PI / 32), z));
        scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), lineMaterial));
      });
    }
    shellCylinder(0, 0, R, 0.18, THREE.BackSide);
    meta.column.tubes.forEach(function (t) { shellCylinder(t.x, t.y, t.diameter / 2, 0.35, THREE.DoubleSide); });
    var base = new THREE.Mesh(new THREE.CircleBufferGeometry(R, 64), new THREE.MeshBasicMaterial({ color: 0x8fa3b8, transparent: true, opacity: 0.25, depthWrite: false, side: THREE.DoubleSide, clippingPlanes: planes }));
    scene.add(base);

    scene.traverse(function (o) {
      if (o.material && clipped.indexOf(o.material) < 0) clipped.push(o.material);
    });

    // Colours and legend.
    var legend = document.getElementById('bv-legend');
    var picked = -1;
    function colourOf(i, mode, out) {
      if (i === picked) { out[0] = 1; out[1] = 0; out[2] = 1; return out; } // magenta: in no palette
      if (mode === 'tilt') return ramp(tilt[i] / 90, out);
      if (mode === 'height') return ramp(pos[3 * i + 2] / zView, out);
      if (mode === 'ring') return ramp(ring[i] >= 0 ? (rings[ring[i]] - vMin) / Math.max(1e-9, vMax - vMin) : NaN, out);
      var c = meta.kinds[kindOf[i]].colour;
      out[0] = (c >> 16 & 255) / 255; out[1] = (c >> 8 & 255) / 255; out[2] = (c & 255) / 255;
      return out;
    }
    var vMin = Infinity, vMax = -Infinity;
    for (i = 0; i < N; ++i) if (ring[i] >= 0) { vMin = Math.min(vMin, rings[ring[i]]); vMax = Math.max(vMax, rings[ring[i]]); }
    var colourSelect = document.getElementById('bv-colour');
    function recolour() {
      var mode = colourSelect.value, c = [0, 0, 0];
      kinds.forEach(function (k) {
        var proxy = k.proxy && k.proxy.geometry.attributes.color, nv = k.proxy && k.proxy.userData.vertices;
        k.members.forEach(function (i, slot) {
          k.colours.setXYZ(slot, colourOf(i, mode, c)[0], c[1], c[2]);
          if (proxy) for (var j = 0; j < nv; ++j) proxy.setXYZ(slot * nv + j, c[0], c[1], c[2]);
        });
        k.colours.needsUpdate = true;
        if (proxy) proxy.needsUpdate = true;
      });
      function bar(lo, hi, title) {
        return '<b>' + title + '</b><div class="bar" style="background:' + rampCss() + '"></div>' +
               '<div style="display:flex;justify-content:space-between"><span>' + lo + '</span><span>' + hi + '</span></div>';
      }
      if (mode === 'tilt') legend.innerHTML = bar('0° upright', '90° lying', 'tilt of the pellet axis');
      else if (mode === 'height') legend.innerHTML = bar('0', fmt(zView, 1) + ' mm (H) and above', 'height of the centre of mass');
      else if (mode === 'ring') legend.innerHTML = bar(fmt(vMin, 3), fmt(vMax, 3), 'voidage of the pellet\'s ring (' + rings.length + ' rings)');
      else legend.innerHTML = '<b>pellet kind</b><br>' + kinds.map(function (k) {
        return '<span class="sw" style="background:' + hex(k.meta.colour) + '"></span>' + esc(k.meta.name) + ' (' + k.members.length + ')';
      }).join('<br>');
      requestRender();
    }
    colourSelect.addEventListener('change', recolour);

    // The cut.
    var cutSelect = document.getElementById('bv-cut'), cutPos = document.getElementById('bv-cut-pos');
    var cutLabel = document.getElementById('bv-cut-label');
    var defaultPos = { horizontal: Math.round(1000 * Math.min(1, 0.5 * zView / zTop)), vertical: 500 };
    var lastMode = 'none';
    function updateCut() {
      var mode = cutSelect.value, t = cutPos.value / 1000;
      if (mode !== lastMode && mode !== 'none') cutPos.value = defaultPos[mode];
      lastMode = mode;
      t = cutPos.value / 1000;
      cutPos.disabled = mode === 'none';
      if (mode === 'horizontal') {
        var z = t * zTop;
        plane.normal.set(0, 0, -1);
        plane.constant = z;
        cutLabel.textContent = 'z = ' + fmt(z, 1) + ' mm';
      } else if (mode === 'vertical') {
        var y = (2 * t - 1) * R;
        plane.normal.set(0, 1, 0);
        plane.constant = -y;
        cutLabel.textContent = 'y = ' + fmt(y, 1) + ' mm';
      } else {
        plane.normal.set(0, 0, -1);
        plane.constant = 1e9;
        cutLabel.textContent = '';
      }
      kinds.forEach(function (k) { k.back.visible = mode !== 'none'; });
      clipping(mode !== 'none');
      requestRender();
    }
    cutSelect.addEventListener('change', updateCut);
    cutPos.addEventListener('input', updateCut);

    // Click: the pellet under the pointer (the first hit on the kept side of the cut;
    // a back face hit first means the ray entered the pellet through its cut face).
    var info = document.getElementById('bv-info');
    var raycaster = new THREE.Raycaster(), down = null;
    renderer.domElement.addEventListener('pointerdown', function (e) { down = [e.clientX, e.clientY]; });
    renderer.domElement.addEventListener('pointerup', function (e) {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
      var rect = renderer.domElement.getBoundingClientRect();
      pick(new THREE.Vector2((e.clientX - rect.left) / rect.width * 2 - 1, -(e.clientY - rect.top) / rect.height * 2 + 1));
    });
    // Every hit of every instance (r111's InstancedMesh.raycast keeps only the first hit
    // it meets of each instance, not the nearest), nearest first.
    var probe = new THREE.Mesh(undefined, new THREE.MeshBasicMaterial({ side: THREE.DoubleSide }));
    var local = new THREE.Matrix4();
    function pick(ndc) {
      raycaster.setFromCamera(ndc, camera);
      var hits = [];
      kinds.forEach(function (k) {
        probe.geometry = k.full;
        k.members.forEach(function (i, slot) {
          var found = [];
          k.front.getMatrixAt(slot, local);
          probe.matrixWorld.copy(local);
          probe.raycast(raycaster, found);
          found.forEach(function (h) { h.pellet = i; hits.push(h); });
        });
      });
      hits.sort(function (a, b) { return a.distance - b.distance; });
      var hit = hits.find(function (h) { return plane.distanceToPoint(h.point) >= 0; });
      var prev = picked;
      picked = hit ? hit.pellet : -1;
      if (prev !== picked) recolour();
      showInfo(picked);
      return picked >= 0 ? ids[picked] : null;
    }
    function showInfo(i) {
      if (i < 0) { info.style.display = 'none'; return; }
      var k = meta.kinds[kindOf[i]], x = pos[3 * i], y = pos[3 * i + 1], z = pos[3 * i + 2];
      var nb = neighbours[i].slice().sort(function (a, b) { return a - b; });
      var rows = [
        ['pellet', ids[i]], ['kind', esc(k.name) + ' <span style="color:#666">' + esc(k.describe) + '</span>'],
        ['centre of mass', '(' + fmt(x, 2) + ', ' + fmt(y, 2) + ', ' + fmt(z, 2) + ') mm'],
        ['from the wall', fmt(R - Math.hypot(x, y), 2) + ' mm' + (meta.dpv > 0 ? ' = ' + fmt((R - Math.hypot(x, y)) / meta.dpv, 2) + ' d_pv' : '')],
        ['quaternion w, x, y, z', [0, 1, 2, 3].map(function (c) { return fmt(quat[4 * i + c], 4); }).join(', ')],
        ['tilt of the axis', fmt(tilt[i], 1) + '°'],
        ['ring', ring[i] >= 0 ? (ring[i] + 1) + ' from the wall, voidage ' + fmt(rings[ring[i]], 4) : '–'],
        ['touching', meta.contacts ? nb.length + (nb.length ? ': ' + nb.slice(0, 40).join(', ') + (nb.length > 40 ? ', …' : '') : '') : 'not known']
      ];
      info.innerHTML = '<table>' + rows.map(function (r) { return '<tr><th>' + r[0] + '</th><td>' + r[1] + '</td></tr>'; }).join('') + '</table>';
      info.style.display = 'block';
    }

    // Drawing on demand.
    var pending = false, gl = renderer.getContext(), pixel = new Uint8Array(4);
    function draw() {
      pending = false;
      renderer.render(scene, camera);
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel); // wait for the frame
      view.frames++;
      if (view.firstFrameMs === null) view.firstFrameMs = view.stages.frame = performance.now();
    }
    function requestRender() {
      if (!pending) { pending = true; requestAnimationFrame(draw); }
    }
    function resize() {
      var w = stage.clientWidth, h = stage.clientHeight;
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      requestRender();
    }
    function moving(on) {
      kinds.forEach(function (k) {
        if (!k.proxy) return;
        k.proxy.visible = on;
        k.front.visible = !on;
        k.back.visible = !on && cutSelect.value !== 'none';
      });
      requestRender();
    }
    controls.addEventListener('change', requestRender);
    controls.addEventListener('start', function () { moving(true); });
    controls.addEventListener('end', function () { moving(false); });
    window.addEventListener('resize', resize);
    document.getElementById('bv-reset').addEventListener('click', resetView);

    // One turn about the axis, drawn frame by frame as a drag draws it: frames per second.
    view.benchmark = function (frames) {
      moving(true);
      return new Promise(function (resolve) {
        var n = 0, start = performance.now(), offset = camera.position.clone().sub(controls.target);
        function step() {
          offset.applyAxisAngle(new THREE.Vector3(0, 0, 1), 2 * Math.PI / frames);
          camera.position.copy(controls.target).add(offset);
          camera.lookAt(controls.target);
          draw();
          if (++n < frames) return requestAnimationFrame(step);
          var fps = frames / ((performance.now() - start) / 1000);
          moving(false);
          resolve(fps);
        }
        requestAnimationFrame(step);
      });
    };
    view.pick = pick;
    view.debug = { renderer: renderer, scene: scene, camera: camera, kinds: kinds, resize: resize, moving: moving };
    view.triangles = kinds.reduce(function (s, k) { return s + k.triangles * k.members.length; }, 0);

    message.style.display = 'none';
    resetView();
    resize();
    recolour();
    updateCut();
  }

  (async function () {
    var gpu = webglKind();
    view.stages.webgl = performance.now();
    if (!gpu) return fail('this browser has no WebGL.');
    if (typeof DecompressionStream === 'undefined') return fail('this browser cannot unpack the inlined data (no DecompressionStream).');
    view.stages.start = performance.now();
    var three = await inflate('bv-three');
    view.stages.unpacked = performance.now();
    var script = document.createElement('script');
    script.textContent = new TextDecoder().decode(three);
    document.head.appendChild(script);
    view.stages.three = performance.now();
    var meta = JSON.parse(document.getElementById('bv-meta').textContent);
    var block = (await inflate('bv-data')).buffer;
    view.stages.data = performance.now();
    build(meta, block, gpu);
    view.stages.built = performance.now();
  })().catch(function (e) {
    fail(String(e && e.message || e) + '.');
    console.error('vdbpack 3-D view: ' + (e && e.stack || e));
  });
})();
