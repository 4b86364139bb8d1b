// capsim's robot player: draws the capsule robot from the frames embedded in
// #capsim-data (see src/report/html/anim.rs) and moves the plots' cursors.
// No network, no libraries: a canvas and requestAnimationFrame.
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("capsim-data").textContent);
  var canvas = document.getElementById("robot");
  var ctx = canvas.getContext("2d");
  var playBtn = document.getElementById("play");
  var scrub = document.getElementById("scrub");
  var speedSel = document.getElementById("speed");
  var readout = document.getElementById("time");
  var COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"];
  var MODES = [
    { name: "stick", color: "#9e9e9e" },
    { name: "slip+", color: "#2ca02c" },
    { name: "slip\u2212", color: "#d62728" }
  ];
  var fps = D.fps, l = D.l;
  var runs = D.runs.filter(function (r) { return r.th.length > 0; });
  var Nref = (D.M + D.m) * D.g;
  function tEnd(r) { return r.t_end; }
  // Frame i is at t0 + i/fps, except the last, which is at the trace's end.
  function frameTime(r, i) { return i === r.th.length - 1 ? r.t_end : r.t0 + i / fps; }
  var t0 = Math.min.apply(null, runs.map(function (r) { return r.t0; }));
  var t1 = Math.max.apply(null, runs.map(tEnd));
  runs.forEach(function (r) {
    r.Fmax = r.F.reduce(function (a, v) { return Math.max(a, Math.abs(v || 0)); }, 0) || 1;
  });
  var t = t0, playing = false, lastWall = null;

  // Geometry in metres, y up from the floor; the pivot's height is schematic.
  var PIVOT_Y = 0.3 * l, SHELL_HALF = 1.4 * l, SHELL_H = 1.6 * l;
  var W = canvas.width, H = canvas.height, FLOOR = H - 70, S = W / (5.2 * l);

  function state(r, time) {
    var n = r.th.length;
    var i = Math.max(0, Math.min(n - 1, Math.floor((time - r.t0) * fps)));
    var j = Math.min(i + 1, n - 1), ta = frameTime(r, i), tb = frameTime(r, j);
    var w = tb > ta ? Math.max(0, Math.min(1, (time - ta) / (tb - ta))) : 0;
    function L(a) { return a[i] + (a[j] - a[i]) * w; }
    return { th: L(r.th), x: L(r.x), N: L(r.N), F: L(r.F), mode: r.mode[i], ended: time > tEnd(r) + 1e-9 };
  }

  function arrow(x0, y0, x1, y1, color) {
    var a = Math.atan2(y1 - y0, x1 - x0), len = Math.hypot(x1 - x0, y1 - y0);
    if (len < 1) return;
    var hl = Math.min(10, len * 0.4);
    ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(x1, y1);
    ctx.lineTo(x1 - hl * Math.cos(a - 0.4), y1 - hl * Math.sin(a - 0.4));
    ctx.lineTo(x1 - hl * Math.cos(a + 0.4), y1 - hl * Math.sin(a + 0.4));
    ctx.closePath(); ctx.fill();
  }

  function floor(cx) {
    ctx.strokeStyle = "#444"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(0, FLOOR); ctx.lineTo(W, FLOOR); ctx.stroke();
    ctx.fillStyle = "#555"; ctx.font = "11px sans-serif"; ctx.textAlign = "center";
    var step = 0.1 * Math.pow(10, Math.round(Math.log10(l / 0.3)));
    var left = cx - W / 2 / S, right = cx + W / 2 / S;
    for (var k = Math.ceil(left / step); k * step <= right; k++) {
      var px = W / 2 + (k * step - cx) * S;
      ctx.strokeStyle = k === 0 ? "#000" : "#999"; ctx.lineWidth = k === 0 ? 2 : 1;
      ctx.beginPath(); ctx.moveTo(px, FLOOR); ctx.lineTo(px, FLOOR + (k === 0 ? 14 : 8)); ctx.stroke();
      ctx.fillText((k * step).toFixed(2) + " m", px, FLOOR + 24);
    }
  }

  function roundRect(x, y, w, h, r) {
    ctx.beginPath();
    ctx.moveTo(x + r, y); ctx.lineTo(x + w - r, y); ctx.arc(x + w - r, y + r, r, -Math.PI / 2, 0);
    ctx.lineTo(x + w, y + h - r); ctx.arc(x + w - r, y + h - r, r, 0, Math.PI / 2);
    ctx.lineTo(x + r, y + h); ctx.arc(x + r, y + h - r, r, Math.PI / 2, Math.PI);
    ctx.lineTo(x, y + r); ctx.arc(x + r, y + r, r, Math.PI, 1.5 * Math.PI);
    ctx.closePath();
  }

  function robot(r, s, k, cx) {
    var color = COLORS[k % COLORS.length], ghost = k > 0;
    var X = function (xm) { return W / 2 + (xm - cx) * S; };
    var Y = function (ym) { return FLOOR - ym * S; };
    ctx.save();
    ctx.globalAlpha = ghost ? 0.55 : 1;
    ctx.setLineDash(ghost ? [6, 4] : []);
    // Shell (schematic outline), resting on the floor.
    roundRect(X(s.x - SHELL_HALF), Y(SHELL_H), 2 * SHELL_HALF * S, SHELL_H * S, 0.5 * SHELL_H * S);
    if (!ghost) { ctx.fillStyle = "rgba(31,119,180,0.06)"; ctx.fill(); }
    ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.stroke();
    // Contact patch, coloured by the mode.
    var mode = MODES[s.mode] || MODES[0];
    ctx.setLineDash([]);
    ctx.fillStyle = mode.color;
    ctx.fillRect(X(s.x - 0.35 * l), FLOOR - 5, 0.7 * l * S, 5);
    // Cart.
    ctx.fillStyle = ghost ? "rgba(255,127,14,0.25)" : "#8fb3d9";
    ctx.fillRect(X(s.x - 0.25 * l), Y(PIVOT_Y), 0.5 * l * S, (PIVOT_Y - 0.06 * l) * S);
    ctx.strokeStyle = color; ctx.lineWidth = 1.5;
    ctx.strokeRect(X(s.x - 0.25 * l), Y(PIVOT_Y), 0.5 * l * S, (PIVOT_Y - 0.06 * l) * S);
    // Spring: the upright (rest) direction and the deflection arc to the rod.
    var px = X(s.x), py = Y(PIVOT_Y);
    ctx.strokeStyle = "#777"; ctx.lineWidth = 1; ctx.setLineDash([3, 3]);
    ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(px, py - 0.45 * l * S); ctx.stroke();
    ctx.setLineDash([]);
    ctx.strokeStyle = "#8e44ad"; ctx.lineWidth = 2;
    ctx.beginPath();
    var turns = 40;
    for (var q = 0; q <= turns; q++) {
      var f = q / turns, ang = -Math.PI / 2 - f * s.th;
      var rad = (0.2 + 0.025 * Math.sin(f * Math.PI * 14)) * l * S;
      var qx = px + rad * Math.cos(ang), qy = py + rad * Math.sin(ang);
      if (q === 0) ctx.moveTo(qx, qy); else ctx.lineTo(qx, qy);
    }
    ctx.stroke();
    // Rod and ball at the model's geometry: ball at (x − l sin θ, l cos θ) from the pivot.
    var bx = X(s.x - l * Math.sin(s.th)), by = Y(PIVOT_Y + l * Math.cos(s.th));
    ctx.strokeStyle = ghost ? color : "#333"; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(px, py); ctx.lineTo(bx, by); ctx.stroke();
    ctx.fillStyle = ghost ? color : "#c0392b";
    ctx.beginPath(); ctx.arc(bx, by, 0.07 * l * S, 0, 2 * Math.PI); ctx.fill();
    ctx.fillStyle = "#333";
    ctx.beginPath(); ctx.arc(px, py, 3, 0, 2 * Math.PI); ctx.fill();
    // Forces at the contact: N up, F along x.
    var cxp = X(s.x);
    var nTip = FLOOR - (s.N / Nref) * 0.8 * l * S, fTip = cxp + (s.F / r.Fmax) * 0.8 * l * S;
    arrow(cxp, FLOOR, cxp, nTip, ghost ? color : "#16a085");
    arrow(cxp, FLOOR - 12, fTip, FLOOR - 12, ghost ? color : "#e67e22");
    if (!ghost) {
      ctx.font = "12px sans-serif"; ctx.fillStyle = "#16a085"; ctx.textAlign = "left";
      ctx.fillText("N", cxp + 5, nTip + 4);
      ctx.fillStyle = "#e67e22"; ctx.textAlign = s.F < 0 ? "right" : "left";
      ctx.fillText("F", fTip + (s.F < 0 ? -6 : 6), FLOOR - 8);
    }
    ctx.restore();
    return mode;
  }

  function hud(r, s, k, mode) {
    ctx.font = "12px ui-monospace, monospace"; ctx.textAlign = "left";
    ctx.fillStyle = COLORS[k % COLORS.length];
    var kth = D.k * s.th;
    ctx.fillText(
      r.label + ": " + mode.name +
      (s.ended ? (r.liftoff_t_s !== null ? " (lift-off at " + r.liftoff_t_s.toFixed(4) + " s)" : " (run ended)") : "") +
      "  \u03b8 = " + s.th.toFixed(4) + " rad  x = " + s.x.toFixed(5) + " m  N = " + s.N.toFixed(3) +
      " N  F = " + s.F.toFixed(4) + " N  k\u03b8 = " + kth.toFixed(4) + " N\u00b7m",
      10, 18 + 16 * k);
  }

  function draw() {
    ctx.clearRect(0, 0, W, H);
    var states = runs.map(function (r) { return state(r, t); });
    var cx = states.length ? states[0].x : 0;
    floor(cx);
    for (var k = runs.length - 1; k >= 0; k--) {
      var mode = robot(runs[k], states[k], k, cx);
      hud(runs[k], states[k], k, mode);
    }
    readout.textContent = "t = " + t.toFixed(3) + " s of " + t1.toFixed(3) + " s";
    scrub.value = String(t);
    var plots = document.querySelectorAll("svg.plot");
    for (var i = 0; i < plots.length; i++) {
      var p = plots[i], a = +p.dataset.t0, b = +p.dataset.t1;
      var L = +p.dataset.left, R = +p.dataset.right;
      var xx = L + (Math.min(Math.max(t, a), b) - a) / (b - a) * (R - L);
      var c = p.querySelector(".cursor");
      if (c) { c.setAttribute("x1", xx); c.setAttribute("x2", xx); }
    }
  }

  function tick(now) {
    if (!playing) return;
    if (lastWall !== null) t += (now - lastWall) / 1000 * (+speedSel.value || 1);
    lastWall = now;
    if (t >= t1) { t = t1; pause(); }
    draw();
    if (playing) requestAnimationFrame(tick);
  }
  function play() {
    if (t >= t1) t = t0;
    playing = true; lastWall = null; playBtn.textContent = "\u275a\u275a pause";
    requestAnimationFrame(tick);
  }
  function pause() { playing = false; playBtn.textContent = "\u25b6 play"; }
  function seek(time) { t = Math.max(t0, Math.min(t1, +time)); draw(); }

  playBtn.addEventListener("click", function () { if (playing) pause(); else play(); });
  scrub.addEventListener("input", function () { seek(scrub.value); });
  document.addEventListener("keydown", function (e) {
    if (e.key === " " && e.target === document.body) { e.preventDefault(); if (playing) pause(); else play(); }
  });

  // For tests and the console: where the pendulum is drawn (CSS px in the canvas).
  function pendulumBox() {
    var k = canvas.clientWidth / W, reach = (l + 0.1 * l) * S;
    var py = FLOOR - PIVOT_Y * S;
    return { x: (W / 2 - reach) * k, y: (py - reach) * k, width: 2 * reach * k, height: 2 * reach * k };
  }
  window.capsim = {
    play: play, pause: pause, seek: seek, pendulumBox: pendulumBox,
    time: function () { return t; }, t0: t0, t1: t1
  };
  draw();
})();
