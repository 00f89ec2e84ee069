/*
 * Rotation-vector ball explorer (chapter 4). Every rotation is a point of the solid
 * ball of radius pi (its rotation vector, rotlibjs.log of its matrix), with opposite
 * surface points glued together. Choose a rotation as angle (0 to 360 degrees) about an
 * axis, by the sliders or by dragging in the ball (the drag picks a vector in the
 * plane of the screen); the input vector is drawn as an arrow, which may leave the
 * ball, and the point log(exp(input)) inside the ball as a dot: past 180 degrees it
 * jumps to the opposite side, and 358 degrees about k comes out as 2 degrees about -k.
 * The ring of small dots is the set of rotations 15 degrees away from the chosen one,
 * about axes perpendicular to its axis: in the ball it is a circle of radius
 * 15 degrees near the centre, stretched by (|r|/2) / sin(|r|/2) towards the surface,
 * and cut in two across the surface (the projection distortion).
 */
(function () {
  "use strict";
  var X = window.RotExplorers, V = X.V, el = X.el, R = window.rotlibjs;
  var DEG = Math.PI / 180, PI = Math.PI;
  var AZ = -60, EL = 20;

  X.register("ball", function (root) {
    var layout = X.panes(root, "", "rx-two");
    var controls = layout.controls, figures = layout.figures, readout = layout.readout, status = layout.status;
    var angle = X.slider(controls, { name: "angle", label: "Rotation angle", unit: "°", min: 0, max: 360, step: 1, value: 120, onchange: update });
    var az = X.slider(controls, { name: "azimuth", label: "Axis azimuth", unit: "°", min: -180, max: 180, step: 1, value: 30, onchange: update });
    var elev = X.slider(controls, { name: "elevation", label: "Axis elevation", unit: "°", min: -90, max: 90, step: 1, value: 20, onchange: update });
    var ballCv = X.canvas(figures, {
      name: "ball", label: "The rotation-vector ball", aspect: 1, maxHeight: 380,
      caption: "The ball of radius π. Arrow: the input vector (angle × axis). Dot: the rotation's " +
        "point log R. Small dots: the rotations 15° away. Drag in the ball to choose a vector.",
    });
    var bodyCv = X.canvas(figures, {
      name: "body", label: "The rotated body", aspect: 1, maxHeight: 380,
      caption: "The body frame rotated by R = exp(input); faint: the identity; grey: the axis.",
    });
    var loop = X.loop(root, draw);
    ballCv.onresize = bodyCv.onresize = loop.redraw;
    var s = {};

    function axisOf() {
      var a = az.get() * DEG, e = elev.get() * DEG;
      return [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
    }

    function update() {
      var k = axisOf(), theta = angle.get() * DEG;
      var input = V.scale(k, theta);
      var M = R.exp(input);
      var r = R.log(M), rn = V.norm(r);
      // the 15-degree neighbourhood: log(exp(input) exp(eps u)) for u perpendicular to k
      var u0 = Math.abs(k[2]) < 0.9 ? V.cross(k, [0, 0, 1]) : V.cross(k, [1, 0, 0]);
      u0 = V.scale(u0, 1 / V.norm(u0));
      var u1 = V.cross(k, u0), ring = [];
      for (var i = 0; i < 48; i++) {
        var c = Math.cos(2 * PI * i / 48), sn = Math.sin(2 * PI * i / 48);
        var u = V.add(V.scale(u0, c), V.scale(u1, sn));
        ring.push(R.log(V.mm(M, R.exp(V.scale(u, 15 * DEG)))));
      }
      var half = rn / 2, stretch = rn > 0 ? half / Math.sin(half) : 1;
      var same = V.dot(r, k) >= 0 ? "+k" : "−k";
      s = { k: k, input: input, M: M, r: r, ring: ring };
      X.announce(status, theta > PI ? "Wrapped to the other side of the ball" : "Inside the ball");
      var rows = [
        ["input", "Input", X.fmt(angle.get(), 0) + "° about k = (" + k.map(function (x) { return X.fmt(x, 3); }).join(", ") + ")", input],
        ["ball", "Ball coordinates log R (rad)", "(" + r.map(function (x) { return X.fmt(x, 4); }).join(", ") + ")", r],
        ["angle", "As a rotation", X.fmt(rn / DEG, 2) + "° about " + (rn === 0 ? "any axis" : same), rn / DEG],
        ["wrapped", "Wrapped to the other side of the ball", theta > PI ? "yes: " + X.fmt(angle.get(), 0) + "° = " + X.fmt(angle.get() - 360, 0) + "° about k" : "no", theta > PI],
        ["stretch", "Distortion at |r|: sideways stretch (|r|/2) / sin(|r|/2)", X.fmt(stretch, 3) + "×", stretch],
      ];
      X.readout(readout, rows);
      ballCv.el.setAttribute("aria-label", "Rotation-vector ball: the point of " + X.fmt(rn / DEG, 1) + "° about " + same);
      loop.invalidate();
    }

    function ballView() {
      var unit = Math.min(ballCv.w, ballCv.h) * 0.42 / PI;
      return X.view(ballCv, X.camera(AZ, EL), unit);
    }

    function draw() {
      var cam = X.camera(AZ, EL);
      X.clear(ballCv);
      var g = ballView();
      g.circle([0, 0, 0], cam.right, cam.up, PI, "#333", 1.5); // the outline of the ball
      g.circle([0, 0, 0], [1, 0, 0], [0, 1, 0], PI, "#999", 1, [4, 4]); // equator
      [[1, 0, 0], [0, 1, 0], [0, 0, 1]].forEach(function (e, j) {
        g.line(V.scale(e, -PI), V.scale(e, PI), "#bbb", 1);
        g.text(V.scale(e, PI), "xyz".charAt(j), "#555");
      });
      g.line(V.scale(s.k, -2 * PI), V.scale(s.k, 2 * PI), "#888", 1, [3, 3]);
      g.arrow([0, 0, 0], s.input, V.norm(s.input) > PI ? "#b0b0b0" : "#6a4c93", 2);
      s.ring.forEach(function (p) { g.dot(p, 2.2, "#0f7b8a"); });
      g.dot(s.r, 6, "#c2570c");
      if (Math.abs(V.norm(s.r) - PI) < 1e-9) g.dot(V.scale(s.r, -1), 6, "#c2570c", true);
      X.clear(bodyCv);
      var b = X.view(bodyCv, cam, Math.min(bodyCv.w, bodyCv.h) * 0.36);
      var colors = ["#d00000", "#007a00", "#0044cc"];
      [0, 1, 2].forEach(function (j) {
        var e = [0, 0, 0]; e[j] = 1;
        b.line([0, 0, 0], e, colors[j], 1, [2, 3]);
        b.arrow([0, 0, 0], V.col(s.M, j), colors[j], 3);
      });
      b.line(V.scale(s.k, -1.2), V.scale(s.k, 1.2), "#666", 1.5, [6, 4]);
    }

    // pointer: a vector in the plane of the screen, |v| = pi on the ball's outline
    function pick(ev) {
      var rect = ballCv.el.getBoundingClientRect();
      var unit = Math.min(ballCv.w, ballCv.h) * 0.42 / PI;
      var x = (ev.clientX - rect.left - ballCv.w / 2) / unit, y = -(ev.clientY - rect.top - ballCv.h / 2) / unit;
      var cam = X.camera(AZ, EL);
      var v = V.add(V.scale(cam.right, x), V.scale(cam.up, y));
      var n = V.norm(v);
      if (n < 1e-9) return;
      var k = V.scale(v, 1 / n);
      angle.set(Math.min(360, Math.round(n / DEG)));
      az.set(Math.round(Math.atan2(k[1], k[0]) / DEG));
      elev.set(Math.round(Math.asin(Math.max(-1, Math.min(1, k[2]))) / DEG));
      update();
    }
    var dragging = false;
    ballCv.el.style.touchAction = "none";
    ballCv.el.addEventListener("pointerdown", function (ev) { dragging = true; ballCv.el.setPointerCapture(ev.pointerId); pick(ev); });
    ballCv.el.addEventListener("pointermove", function (ev) { if (dragging) pick(ev); });
    ballCv.el.addEventListener("pointerup", function () { dragging = false; });
    ballCv.el.addEventListener("pointercancel", function () { dragging = false; });

    update();
  });
})();
