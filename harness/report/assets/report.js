"use strict";
var slrPixels = {};
(function () {
  // NAME_pixels.js (harness/report/report_data.h): one zlib stream, inflated by the browser, then each
  // array un-filtered (its byte planes joined, the sign taken back from the lowest bit, the
  // channel before's residual and the left + up - up-left prediction added back).
  function inflate(b64) {
    var bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    var stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Response(stream).arrayBuffer().then(function (b) { return new Uint8Array(b); });
  }
  function unfilter(data, offset, w, h, bytes, predict) {
    var n = w * h, spatial = new Float64Array(3 * n), out = new Uint32Array(3 * n), plane = new Float64Array(n);
    var mask = bytes === 4 ? 4294967295 : (1 << (8 * bytes)) - 1;
    var wrap = function (v) { return bytes === 4 ? v >>> 0 : v & mask; };
    for (var k = 0; k < 3 * n; ++k) {
      var z = 0;
      for (var b = 0; b < bytes; ++b) z += data[offset + b * 3 * n + k] * Math.pow(256, b);
      var r = z % 2 ? mask - (z - 1) / 2 : z / 2;  // the sign back from the lowest bit
      spatial[k] = predict && k >= n ? wrap(r + spatial[k - n]) : r;
    }
    for (var c = 0; c < 3; ++c) {
      for (var j = 0; j < h; ++j)
        for (var i = 0; i < w; ++i) {
          var p = 0, q = j * w + i;
          if (predict) {
            if (i > 0 && j > 0) p = plane[q - 1] + plane[q - w] - plane[q - w - 1];
            else if (i > 0) p = plane[q - 1];
            else if (j > 0) p = plane[q - w];
          }
          plane[q] = wrap(spatial[c * n + q] + p);
        }
      for (var m = 0; m < n; ++m) out[3 * m + c] = plane[m];
    }
    return out;
  }
  var bits = new Uint32Array(1), asFloat = new Float32Array(bits.buffer);
  function floatOfBits(u) { bits[0] = u >>> 0; return asFloat[0]; }
  function decodePixels(p, data) {
    var w = p.width, h = p.height, n = w * h, off = n;
    var d = {width: w, height: h, classes: data.subarray(0, n), reference: new Float64Array(3 * n), povray: null,
             bounds: new Float64Array(3 * n), delta: {}, ratio: {}};
    var ref = unfilter(data, off, w, h, 4, true);
    off += 12 * n;
    for (var k = 0; k < 3 * n; ++k) d.reference[k] = (ref[k] | 0) === -2147483648 ? NaN : (ref[k] | 0) / p.millionths;
    if (p.povray) {
      var pov = unfilter(data, off, w, h, 2, true);
      off += 6 * n;
      d.povray = new Float64Array(3 * n);
      for (k = 0; k < 3 * n; ++k) d.povray[k] = pov[k] / 65535;
    }
    var codes = unfilter(data, off, w, h, 2, true);
    off += 6 * n;
    for (k = 0; k < 3 * n; ++k) d.bounds[k] = floatOfBits(codes[k] << (7 - p.boundMantissaBits) << 16) / p.scale;
    var stored = [], previous = new Uint32Array(3 * n);
    p.targets.forEach(function (t) {
      var s = unfilter(data, off, w, h, 2, false), code = new Int32Array(3 * n);
      off += 6 * n;
      for (var k = 0; k < 3 * n; ++k) {
        previous[k] = (s[k] + previous[k]) & 65535;
        code[k] = previous[k] >= 32768 ? previous[k] - 65536 : previous[k];
      }
      stored.push(code);
    });
    var escapes = new DataView(data.buffer, data.byteOffset + off);
    var e = 0;
    p.targets.forEach(function (t, i) {
      var delta = new Float64Array(3 * n), ratio = new Float64Array(3 * n), code = stored[i];
      for (var k = 0; k < 3 * n; ++k) {
        var b = d.bounds[k];
        if (code[k] === -32768) {
          delta[k] = escapes.getFloat32(4 * e++, true);
          ratio[k] = b > 0 ? delta[k] / b : delta[k] === 0 ? 0 : Infinity;
        } else {
          ratio[k] = code[k] / p.ratioScale;
          delta[k] = ratio[k] * b;
        }
      }
      d.delta[t] = delta;
      d.ratio[t] = ratio;
    });
    return d;
  }
  var decoded = {}, decoding = {};
  // The scene's decoded pixels, or null (then decoding starts, and onReady follows).
  function pixels(name, onReady) {
    if (decoded[name]) return decoded[name];
    var p = slrPixels[name];
    if (!p || decoding[name]) return null;
    decoding[name] = true;
    inflate(p.deflated).then(function (data) {
      decoded[name] = decodePixels(p, data);
      if (onReady) onReady();
    }).catch(function (err) { console.error("slr: the pixel data of " + name + ": " + err); });
    return null;
  }
  var classNames = ["background", "interior", "edge", "ambiguous depth"];
  function three(f) { return [0, 1, 2].map(f).join(" "); }
  function signed(v) { return (v > 0 ? "+" : v < 0 ? "\u2212" : "") + (v === 0 ? "0" : Math.abs(v).toPrecision(2)); }
  function setupFilters() {
    var buttons = document.querySelectorAll("button[data-filter]");
    buttons.forEach(function (b) {
      b.addEventListener("click", function () {
        var f = b.getAttribute("data-filter");
        buttons.forEach(function (o) { o.classList.toggle("on", o === b); });
        document.querySelectorAll("tr.scene-row").forEach(function (row) {
          var st = row.getAttribute("data-status");
          row.style.display = f === "all" || st === f ? "" : "none";
        });
      });
    });
  }
  function setupViewer(v) {
    var name = v.getAttribute("data-scene");
    var img = v.querySelector("img.view"), layers = v.querySelectorAll("button[data-src]");
    var readout = v.querySelector(".readout"), zoom = v.querySelector("select.zoom");
    var current = 0, previous = 1 < layers.length ? 1 : 0, loading = false;
    function show(k) {
      if (k !== current) previous = current;
      current = (k + layers.length) % layers.length;
      img.src = layers[current].getAttribute("data-src");
      img.setAttribute("data-layer", layers[current].getAttribute("data-layer"));
      layers.forEach(function (b, i) { b.classList.toggle("on", i === current); });
    }
    layers.forEach(function (b, i) { b.addEventListener("click", function () { show(i); }); });
    img.addEventListener("click", function () { show(previous); });
    v.addEventListener("keydown", function (e) {
      if (e.key === "ArrowRight") { show(current + 1); e.preventDefault(); }
      if (e.key === "ArrowLeft") { show(current - 1); e.preventDefault(); }
    });
    function applyZoom() {
      var z = Number(zoom.value);
      img.style.width = (img.naturalWidth * z) + "px";
    }
    zoom.addEventListener("change", applyZoom);
    img.addEventListener("load", applyZoom);
    function ready() { readout.setAttribute("data-ready", "1"); }
    function load() {
      if (slrPixels[name]) { pixels(name, ready); return; }
      if (loading) return;
      loading = true;
      var s = document.createElement("script");
      s.src = v.getAttribute("data-pixels");
      s.onload = function () { pixels(name, ready); };
      document.body.appendChild(s);
    }
    v.addEventListener("mouseenter", load);
    v.addEventListener("focusin", load);
    img.addEventListener("mousemove", function (e) {
      var d = decoded[name];
      var x = Math.floor(e.offsetX * img.naturalWidth / img.clientWidth);
      var y = Math.floor(e.offsetY * img.naturalHeight / img.clientHeight);
      if (!d) { load(); readout.querySelector("[data-field=pixel]").textContent = "(" + x + ", " + y + ") loading"; return; }
      if (x < 0 || y < 0 || x >= d.width || y >= d.height) return;
      var k = y * d.width + x;
      var f = function (n, text) { var el = readout.querySelector("[data-field='" + n + "']"); if (el) el.textContent = text; };
      f("pixel", "(" + x + ", " + y + ")");
      f("class", classNames[d.classes[k]] || "?");
      f("reference", three(function (c) { return d.reference[3 * k + c].toFixed(6); }));
      f("povray", d.povray ? three(function (c) { return d.povray[3 * k + c].toFixed(5); }) : "not rendered");
      var bound = [0, 1, 2].map(function (c) { return d.bounds[3 * k + c]; });
      f("bound", three(function (c) { return bound[c] ? bound[c].toExponential(1) : "-"; }));
      for (var t in d.delta) {
        var worst = 0;
        for (var c = 0; c < 3; ++c) if (bound[c] > 0) worst = Math.max(worst, Math.abs(d.ratio[t][3 * k + c]));
        f("delta-" + t, three(function (c) { return signed(d.delta[t][3 * k + c]); }));
        f("ratio-" + t, d.classes[k] === 0 ? "-" : worst < 100 ? worst.toFixed(3) : worst.toPrecision(3));
      }
    });
  }
  document.addEventListener("DOMContentLoaded", function () {
    setupFilters();
    document.querySelectorAll(".viewer").forEach(setupViewer);
  });
})();
