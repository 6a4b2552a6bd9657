/* levitator report: the page's behaviour (embedded into the HTML by
 * src/report/embed.sh).  Reads the JSON block #levrep-data written by
 * report_write.c; draws the plots, the sortable/filterable table (paginated:
 * 10 000 cases stay fast) and, on a row click, the case's detail, loaded from
 * CASE_DIR/detail.js by a <script> tag (fetch() of file:// is blocked). */
(function () {
  'use strict';
  var mark = function (m) { if (window.performance && performance.mark) performance.mark('levrep-' + m); };
  mark('start');
  var D = JSON.parse(document.getElementById('levrep-data').textContent);
  mark('parsed');
  var VN = ['pass', 'fail', 'error', 'missing'];
  var VRANK = [3, 0, 1, 2];            /* failed first, then errors, missing, passed */
  var COLOR = ['#1a7f37', '#cf222e', '#bc4c00', '#8c959f'];
  var SPARK = '0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz-_';
  var cases = D.cases, cols = D.cols, params = D.params || [];
  var byId = {};
  cases.forEach(function (c) { byId[c.k] = c; });

  function esc(s) {
    return String(s).replace(/[&<>"']/g, function (ch) {
      return {'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;'}[ch];
    });
  }
  function fmt(x, digits) {
    if (x === null || x === undefined || (typeof x === 'number' && !isFinite(x))) return '';
    if (typeof x !== 'number') return String(x);
    if (x === 0) return '0';
    var a = Math.abs(x);
    if (a >= 1e5 || a < 1e-3) return Number(x.toPrecision(digits || 4)).toExponential().replace('e+', 'e');
    return String(Number(x.toPrecision(digits || 4)));
  }
  function el(tag, attrs, html) {
    var e = document.createElement(tag);
    for (var k in attrs || {}) e.setAttribute(k, attrs[k]);
    if (html !== undefined) e.innerHTML = html;
    return e;
  }
  function badge(v) { return '<span class="badge v-' + VN[v] + '">' + VN[v] + '</span>'; }
  /* a path of the case folder, from the page (each component URL-escaped) */
  function caseUrl(c, name) {
    return (c.d + '/' + name).split('/').map(encodeURIComponent).join('/');
  }

  /* ---- columns ---------------------------------------------------------- */
  var anySeed = cases.some(function (c) { return c.s !== undefined; });
  var anyScene = cases.some(function (c) { return c.sc !== undefined; });
  var anyTrace = cases.some(function (c) { return c.y !== undefined; });
  var COLS = [];
  COLS.push({id: 'case', label: 'case', num: true, get: function (c) { return c.k; },
             cell: function (c) { return String(c.k); }});
  params.forEach(function (p, i) {
    COLS.push({id: 'p' + i, label: p.replace(/^.*\./, ''), title: p, num: true, param: true,
               get: function (c) { return c.p ? c.p[i] : null; },
               cell: function (c) { return c.p ? esc(fmt(c.p[i], 6)) : ''; }});
  });
  if (anySeed)
    COLS.push({id: 'seed', label: 'seed', num: true, get: function (c) { return c.s; },
               cell: function (c) { return c.s === undefined ? '' : String(c.s); }});
  if (anyScene)
    COLS.push({id: 'scene', label: 'scene', get: function (c) { return c.sc || ''; },
               cell: function (c) { return esc((c.sc || '').replace(/^.*\//, '')); }});
  COLS.push({id: 'verdict', label: 'verdict', get: function (c) { return VRANK[c.v]; },
             cell: function (c) { return badge(c.v); }});
  if (anyTrace)
    COLS.push({id: 'trace', label: 'y(t)', title: 'height over the run (dashed: setpoint), one scale for every row', cls: 'trace', nosort: true, get: function () { return 0; },
               cell: function (c) { return sparkline(c); }});
  COLS.push({id: 'why', label: 'failing expectations', cls: 'why',
             get: function (c) { return (c.f ? c.f.map(function (f) { return f[0]; }).join(' ') : '') + (c.e || ''); },
             cell: function (c) {
               var s = (c.f || []).map(function (f) {
                 return '<span class="fx">' + esc(f[0]) + ' <b>' + esc(fmt(f[1], 4)) + '</b></span>';
               }).join('');
               if (c.e) s += '<span class="' + (c.v === 3 ? 'miss' : 'err') + '" title="' + esc(c.e) + '">' + esc(c.e) + '</span>';
               return s;
             }});
  cols.forEach(function (m, i) {
    if (!m.show) return;
    var seen = cases.filter(function (c) { return c.m && c.m[i] !== null; });
    /* a sweep: a column constant over every case says nothing; a test run of
     * different scenes: one that is zero or empty everywhere */
    var nonzero = seen.some(function (c) { return c.m[i] !== 0; });
    var varies = seen.some(function (c) { return c.m[i] !== seen[0].m[i]; });
    var useful = cases.length < 3 || m.plot || /^y\./.test(m.path) || nonzero && (varies || !D.meta);
    if (!useful) return;
    var settling = /settling_time$/.test(m.path);
    COLS.push({id: 'm' + i, label: m.label + (m.unit ? ' [' + m.unit + ']' : ''), title: m.path + (m.unit ? ' [' + m.unit + ']' : ''), num: true,
               get: function (c) { return c.m ? c.m[i] : null; },
               cell: function (c) {
                 /* a step that never settled: said, not a blank */
                 if (settling && c.us && c.m && c.m[i] === null) return '<span class="unsettled" title="never settled in the 2 % band">&#9888; not settled</span>';
                 return c.m ? esc(fmt(c.m[i], 4)) : '';
               }});
  });
  COLS.push({id: 'files', label: 'files', cls: 'files', nosort: true, get: function () { return 0; },
             cell: function (c) {
               if (!c.o) return '';
               return ['csv', 'events', 'summary', 'snapshot', 'video'].filter(function (k) { return c.o[k]; })
                 .map(function (k) {
                   return '<a href="' + esc(caseUrl(c, c.o[k])) + '">' + k + '</a>';
                 }).join(' ');
             }});

  /* ---- sparklines ------------------------------------------------------- */
  function decode(s) {
    var v = [];
    for (var i = 0; i < s.length; i++) v.push(s[i] === '.' ? null : SPARK.indexOf(s[i]) / 63);
    return v;
  }
  function polyline(v, w, h, cls) {
    var pts = [], n = v.length;
    for (var i = 0; i < n; i++)
      if (v[i] !== null) pts.push((n > 1 ? i * w / (n - 1) : 0).toFixed(1) + ',' + (h - 1 - v[i] * (h - 2)).toFixed(1));
    return '<polyline class="' + cls + '" points="' + pts.join(' ') + '"/>';
  }
  function sparkline(c) {
    if (!c.y) return '';
    var w = 110, h = 26;
    return '<svg class="spark" width="' + w + '" height="' + h + '" viewBox="0 0 ' + w + ' ' + h + '">' +
      (c.sp ? polyline(decode(c.sp), w, h, 'sp') : '') + polyline(decode(c.y), w, h, 'y v-' + VN[c.v]) + '</svg>';
  }

  /* ---- axes and charts (SVG strings) ------------------------------------ */
  function ticks(lo, hi, n) {
    if (!(hi > lo)) {
      var m = isFinite(lo) ? lo : 0;
      if (m === 0) { lo = 0; hi = 1; } else { lo = m - Math.abs(m) * 0.1; hi = m + Math.abs(m) * 0.1; }
    }
    var step = Math.pow(10, Math.floor(Math.log10((hi - lo) / n)));
    var err = (hi - lo) / n / step;
    step *= err >= 7.5 ? 10 : err >= 3.5 ? 5 : err >= 1.5 ? 2 : 1;
    var t0 = Math.floor(lo / step) * step, t1 = Math.ceil(hi / step) * step, t = [];
    for (var x = t0; x <= t1 + step * 1e-9; x += step) t.push(Math.abs(x) < step * 1e-9 ? 0 : x);
    return {lo: t0, hi: t1, t: t};
  }
  function frame(W, H, xr, yr, xlabel, ylabel) {
    var L = 48, R = 18, T = 8, B = 30;
    var f = {L: L, T: T, w: W - L - R, h: H - T - B, xr: xr, yr: yr};
    f.x = function (x) { return L + (x - xr.lo) / (xr.hi - xr.lo) * f.w; };
    f.y = function (y) { return T + f.h - (y - yr.lo) / (yr.hi - yr.lo) * f.h; };
    var s = '<rect class="bg" x="' + L + '" y="' + T + '" width="' + f.w + '" height="' + f.h + '"/>';
    yr.t.forEach(function (v) {
      var y = f.y(v).toFixed(1);
      s += '<line class="grid" x1="' + L + '" x2="' + (L + f.w) + '" y1="' + y + '" y2="' + y + '"/>' +
           '<text class="tick" x="' + (L - 4) + '" y="' + y + '" dy="0.32em" text-anchor="end">' + esc(fmt(v, 3)) + '</text>';
    });
    xr.t.forEach(function (v) {
      var x = f.x(v).toFixed(1);
      s += '<line class="grid" y1="' + T + '" y2="' + (T + f.h) + '" x1="' + x + '" x2="' + x + '"/>' +
           '<text class="tick" x="' + x + '" y="' + (T + f.h + 12) + '" text-anchor="middle">' + esc(fmt(v, 3)) + '</text>';
    });
    if (xlabel) s += '<text class="axis" x="' + (L + f.w / 2) + '" y="' + (H - 3) + '" text-anchor="middle">' + esc(xlabel) + '</text>';
    if (ylabel) s += '<text class="axis" transform="translate(11,' + (T + f.h / 2) + ') rotate(-90)" text-anchor="middle">' + esc(ylabel) + '</text>';
    f.svg = s;
    return f;
  }
  function range(arrs) {
    var lo = Infinity, hi = -Infinity;
    arrs.forEach(function (a) {
      if (!a) return;
      for (var i = 0; i < a.length; i++) if (a[i] !== null && isFinite(a[i])) { if (a[i] < lo) lo = a[i]; if (a[i] > hi) hi = a[i]; }
    });
    return [lo, hi];
  }
  /* series: [{v: [...], cls, label}] against t */
  function lineChart(title, unit, t, series, W, H) {
    var yr0 = range(series.map(function (s) { return s.v; })), xr0 = range([t]);
    var f = frame(W, H, ticks(xr0[0], xr0[1], 6), ticks(yr0[0], yr0[1], 4), 't [s]', unit);
    var s = f.svg;
    series.forEach(function (se) {
      if (!se.v) return;
      var d = '', pen = false;
      for (var i = 0; i < t.length; i++) {
        if (se.v[i] === null || !isFinite(se.v[i])) { pen = false; continue; }
        d += (pen ? 'L' : 'M') + f.x(t[i]).toFixed(1) + ' ' + f.y(se.v[i]).toFixed(1);
        pen = true;
      }
      s += '<path class="line ' + se.cls + '" d="' + d + '"/>';
    });
    var legend = series.filter(function (se) { return se.v; }).map(function (se) {
      return '<span class="key ' + se.cls + '"></span>' + esc(se.label);
    }).join(' ');
    return '<figure class="chart"><figcaption>' + esc(title) + ' <span class="legend">' + legend + '</span></figcaption>' +
      '<svg viewBox="0 0 ' + W + ' ' + H + '" width="' + W + '" height="' + H + '">' + s + '</svg></figure>';
  }

  /* ---- plots above the table -------------------------------------------- */
  var anyDiscrete = false, plotHits = [];
  function hash(k) { var x = (k + 1) * 2654435761 % 4294967296; return x / 4294967296; }
  function scatter(mi, pi, W, H) {
    var m = cols[mi], pts = [];
    cases.forEach(function (c) {
      if (!c.m || !c.p) return;
      var x = c.p[pi], y = c.m[mi];
      if (typeof x === 'number' && y !== null && isFinite(y)) pts.push([x, y, c.v, c.k]);
    });
    if (!pts.length) return '';
    var ux = {};
    pts.forEach(function (p) { (ux[p[0]] || (ux[p[0]] = [])).push(p[1]); });
    var xs = Object.keys(ux).map(Number).sort(function (a, b) { return a - b; });
    var gap = Infinity;
    for (var i = 1; i < xs.length; i++) gap = Math.min(gap, xs[i] - xs[i - 1]);
    var discrete = xs.length <= 24 && xs.length < pts.length;
    var xr0 = range([xs]), yr0 = range([pts.map(function (p) { return p[1]; })]);
    if (xr0[0] === xr0[1]) { xr0[0] -= 0.5; xr0[1] += 0.5; gap = 1; }
    var pad = discrete && isFinite(gap) ? gap * 0.4 : 0;
    var f = frame(W, H, ticks(xr0[0] - pad, xr0[1] + pad, 5), ticks(yr0[0], yr0[1], 4), params[pi],
                  m.label + (m.unit ? ' [' + m.unit + ']' : ''));
    var s = f.svg, spread = discrete && isFinite(gap) ? gap * 0.5 : 0;
    if (discrete) {
      anyDiscrete = true;   /* seeds summarized: min-max bar and mean line per value */
      var mean = '';
      xs.forEach(function (x, j) {
        var v = ux[x], lo = Infinity, hi = -Infinity, sum = 0;
        for (var i = 0; i < v.length; i++) { if (v[i] < lo) lo = v[i]; if (v[i] > hi) hi = v[i]; sum += v[i]; }
        var mu = sum / v.length, X = f.x(x).toFixed(1);
        s += '<line class="mm" x1="' + X + '" x2="' + X + '" y1="' + f.y(lo).toFixed(1) + '" y2="' + f.y(hi).toFixed(1) + '"/>';
        mean += (j ? 'L' : 'M') + X + ' ' + f.y(mu).toFixed(1);
      });
      s += '<path class="mean" d="' + mean + '"/>';
    }
    var dot = pts.length > 3000 ? 2.5 : pts.length > 600 ? 4 : 6, hit = [];
    [0, 2, 1].forEach(function (v) {   /* one path per verdict (fast for 10 000 points), failures on top */
      var d = [], seen = {};
      pts.forEach(function (p) {
        if (p[2] !== v) return;
        var x = p[0] + (spread ? (hash(p[3]) - 0.5) * spread : 0), X = f.x(x), Y = f.y(p[1]);
        hit.push(X, Y, p[3]);
        var key = Math.round(X * 2) * 4096 + Math.round(Y * 2);   /* one dot per half pixel */
        if (seen[key]) return;
        seen[key] = 1;
        d.push('M' + X.toFixed(1) + ' ' + Y.toFixed(1) + 'h0');
      });
      d = d.join('');
      if (d) s += '<path class="dots v-' + VN[v] + '" stroke-width="' + dot + '" d="' + d + '"/>';
    });
    plotHits.push(hit);
    return '<figure class="plot" data-hit="' + (plotHits.length - 1) + '" title="click a point: its case">' +
      '<figcaption>' + esc(m.label) + ' vs ' + esc(params[pi].replace(/^.*\./, '')) + unsettledNote(cols.indexOf(m)) +
      '</figcaption><svg viewBox="0 0 ' + W + ' ' + H + '" width="' + W + '" height="' + H + '">' + s + '</svg></figure>';
  }
  /* the cases a settling-time plot cannot show: counted in its caption */
  function unsettledNote(mi) {
    var m = cols[mi];
    if (!m || !/settling_time$/.test(m.path)) return '';
    var n = cases.filter(function (c) { return c.us && c.m && c.m[mi] === null; }).length;
    return n ? ' <span class="unsettled">(&#9888; ' + n + ' case' + (n === 1 ? '' : 's') + ' never settled: not plotted)</span>' : '';
  }
  function histogram(mi, W, H) {
    var m = cols[mi], vals = [];
    cases.forEach(function (c) { if (c.m && c.m[mi] !== null && isFinite(c.m[mi])) vals.push([c.m[mi], c.v]); });
    if (!vals.length) return '';
    var r = range([vals.map(function (v) { return v[0]; })]), nb = Math.max(5, Math.min(30, Math.round(Math.sqrt(vals.length))));
    if (r[0] === r[1]) { r[0] -= 0.5; r[1] += 0.5; }
    var bw = (r[1] - r[0]) / nb, bins = [];
    for (var i = 0; i < nb; i++) bins.push([0, 0, 0]);
    vals.forEach(function (v) { if (v[1] < 3) bins[Math.min(nb - 1, Math.floor((v[0] - r[0]) / bw))][v[1]]++; });
    var top = Math.max.apply(null, bins.map(function (b) { return b[0] + b[1] + b[2]; }));
    var f = frame(W, H, ticks(r[0], r[1], 5), ticks(0, top, 4), m.label + (m.unit ? ' [' + m.unit + ']' : ''), 'cases');
    var s = f.svg;
    bins.forEach(function (b, i) {
      var base = 0, x0 = f.x(r[0] + i * bw), x1 = f.x(r[0] + (i + 1) * bw);
      [0, 1, 2].forEach(function (v) {
        if (!b[v]) return;
        var y0 = f.y(base), y1 = f.y(base + b[v]);
        s += '<rect class="bar v-' + VN[v] + '" x="' + x0.toFixed(1) + '" width="' + Math.max(0.5, x1 - x0 - 1).toFixed(1) +
             '" y="' + y1.toFixed(1) + '" height="' + (y0 - y1).toFixed(1) + '"/>';
        base += b[v];
      });
    });
    return '<figure class="plot"><figcaption>' + esc(m.label) + ': histogram' + unsettledNote(mi) + '</figcaption><svg viewBox="0 0 ' +
      W + ' ' + H + '" width="' + W + '" height="' + H + '">' + s + '</svg></figure>';
  }
  function drawPlots() {
    var box = document.getElementById('plots'), html = '';
    var W = 300, H = 190;
    var xparams = [];
    params.forEach(function (p, i) {
      if (cases.some(function (c) { return c.p && typeof c.p[i] === 'number' && c.p[i] !== cases[0].p[i]; })) xparams.push(i);
    });
    cols.forEach(function (m, mi) {
      if (!m.plot) return;
      if (D.n_samples > 0) html += histogram(mi, W, H);
      xparams.forEach(function (pi) { html += scatter(mi, pi, W, H); });
    });
    if (!html) { box.hidden = true; return; }
    box.innerHTML = '<h2>Metrics <span class="legend"><span class="dot v-pass"></span>pass <span class="dot v-fail"></span>fail ' +
      '<span class="dot v-error"></span>error' + (anyDiscrete ? ' <span class="mmkey"></span>min–max and mean over the other parameters and seeds' : '') +
      '</span></h2>' +
      '<div class="plot-grid">' + html + '</div>';
    /* a click on a point opens its case (the nearest point within 8 px) */
    box.addEventListener('click', function (ev) {
      var fig = ev.target.closest('figure[data-hit]'), svg = fig && fig.querySelector('svg');
      if (!svg) return;
      var r = svg.getBoundingClientRect(), vb = svg.viewBox.baseVal;
      var x = (ev.clientX - r.left) * vb.width / r.width, y = (ev.clientY - r.top) * vb.height / r.height;
      var hit = plotHits[fig.getAttribute('data-hit')], best = -1, bd = 64 * vb.width / r.width * vb.width / r.width;
      for (var i = 0; i < hit.length; i += 3) {
        var dd = (hit[i] - x) * (hit[i] - x) + (hit[i + 1] - y) * (hit[i + 1] - y);
        if (dd < bd) { bd = dd; best = hit[i + 2]; }
      }
      if (best >= 0) openDetail(byId[best]);
    });
  }

  /* ---- table ------------------------------------------------------------ */
  var state = {sort: null, dir: 1, verdict: 'all', text: '', page: 0, size: 100};
  var view = [];
  var wrap = document.getElementById('cases');
  wrap.innerHTML =
    '<div class="controls">' +
    '<label>verdict <select id="f-verdict"><option value="all">all</option><option value="notpass">not passed</option>' +
    '<option value="fail">failed</option><option value="error">error</option><option value="missing">missing</option>' +
    '<option value="pass">passed</option></select></label>' +
    '<label>match <input id="f-text" type="search" placeholder="case, parameter, expectation, error" size="32"></label>' +
    '<span id="f-count" class="count"></span>' +
    '<span class="pager"><button id="p-prev" type="button">‹ prev</button><span id="p-info"></span>' +
    '<button id="p-next" type="button">next ›</button><select id="p-size"><option>50</option><option selected>100</option>' +
    '<option>250</option><option>1000</option></select> per page</span></div>' +
    '<div class="table-scroll"><table class="cases" id="case-table"><thead><tr></tr></thead><tbody></tbody></table></div>';
  var thead = wrap.querySelector('thead tr'), tbody = wrap.querySelector('tbody');
  COLS.forEach(function (col, i) {
    var th = el('th', {'data-col': col.id, 'class': (col.num ? 'num ' : '') + (col.nosort ? 'nosort' : 'sortable')},
                esc(col.label) + '<span class="arrow"></span>');
    if (col.title) th.title = col.title;
    if (!col.nosort) th.addEventListener('click', function () {
      if (state.sort === i) state.dir = -state.dir; else { state.sort = i; state.dir = 1; }
      state.page = 0;
      refresh();
    });
    thead.appendChild(th);
  });
  function searchText(c) {
    if (c._q === undefined) {
      c._q = ['#' + c.k, 'case ' + c.k, VN[c.v], c.e || '', c.sc || '',
              (c.f || []).map(function (f) { return f[0]; }).join(' '),
              params.map(function (p, i) { return c.p ? p + '=' + c.p[i] : ''; }).join(' ')].join(' ').toLowerCase();
    }
    return c._q;
  }
  function cmpDefault(a, b) { return VRANK[a.v] - VRANK[b.v] || a.k - b.k; }
  function refresh() {
    var want = state.verdict, q = state.text.trim().toLowerCase();
    view = cases.filter(function (c) {
      if (want === 'notpass' ? c.v === 0 : want !== 'all' && VN[c.v] !== want) return false;
      return !q || searchText(c).indexOf(q) >= 0;
    });
    if (state.sort === null) view.sort(cmpDefault);
    else {
      var get = COLS[state.sort].get, dir = state.dir;
      view.sort(function (a, b) {
        var x = get(a), y = get(b);
        var xn = x === null || x === undefined || x === '', yn = y === null || y === undefined || y === '';
        if (xn || yn) return xn && yn ? cmpDefault(a, b) : xn ? 1 : -1;   /* empty last */
        if (x < y) return -dir;
        if (x > y) return dir;
        return cmpDefault(a, b);
      });
    }
    var pages = Math.max(1, Math.ceil(view.length / state.size));
    if (state.page >= pages) state.page = pages - 1;
    drawRows();
    Array.prototype.forEach.call(thead.children, function (th, i) {
      th.querySelector('.arrow').textContent = state.sort === i ? (state.dir > 0 ? ' ▲' : ' ▼') : '';
      th.classList.toggle('sorted', state.sort === i);
    });
    document.getElementById('f-count').textContent = view.length + ' of ' + cases.length + ' cases' +
      (state.sort === null ? ' · failed first' : '');
    document.getElementById('p-info').textContent = view.length ? (state.page * state.size + 1) + '–' +
      Math.min(view.length, (state.page + 1) * state.size) + ' (page ' + (state.page + 1) + '/' + pages + ')' : '';
    document.getElementById('p-prev').disabled = state.page === 0;
    document.getElementById('p-next').disabled = state.page >= pages - 1;
  }
  function drawRows() {
    var rows = view.slice(state.page * state.size, (state.page + 1) * state.size), html = '';
    rows.forEach(function (c) {
      html += '<tr data-case="' + c.k + '" class="v-' + VN[c.v] + '" tabindex="0">';
      COLS.forEach(function (col) {
        html += '<td class="' + (col.num ? 'num ' : '') + (col.cls || '') + '">' + col.cell(c) + '</td>';
      });
      html += '</tr>';
    });
    if (!rows.length) html = '<tr class="empty"><td colspan="' + COLS.length + '">no case matches</td></tr>';
    tbody.innerHTML = html;
  }
  tbody.addEventListener('click', function (ev) {
    if (ev.target.closest('a')) return;          /* a file link: follow it */
    var tr = ev.target.closest('tr[data-case]');
    if (tr) openDetail(byId[tr.getAttribute('data-case')]);
  });
  tbody.addEventListener('keydown', function (ev) {
    var tr = ev.target.closest('tr[data-case]');
    if (tr && (ev.key === 'Enter' || ev.key === ' ')) { ev.preventDefault(); openDetail(byId[tr.getAttribute('data-case')]); }
  });
  document.getElementById('f-verdict').addEventListener('change', function (ev) {
    state.verdict = ev.target.value; state.page = 0; refresh();
  });
  var typing = null;
  document.getElementById('f-text').addEventListener('input', function (ev) {
    clearTimeout(typing);
    typing = setTimeout(function () { state.text = ev.target.value; state.page = 0; refresh(); }, 120);
  });
  document.getElementById('p-prev').addEventListener('click', function () { state.page--; refresh(); });
  document.getElementById('p-next').addEventListener('click', function () { state.page++; refresh(); });
  document.getElementById('p-size').addEventListener('change', function (ev) {
    state.size = Number(ev.target.value); state.page = 0; refresh();
  });
  /* the count tiles filter the table */
  [['pass', 'pass'], ['fail', 'fail'], ['error', 'error'], ['missing', 'missing'], ['all', 'all']].forEach(function (p) {
    var tile = document.querySelector('.tile.' + p[0]);
    if (!tile) return;
    tile.classList.add('clickable');
    tile.title = 'show ' + (p[1] === 'all' ? 'every case' : p[1] + ' cases');
    tile.addEventListener('click', function () {
      document.getElementById('f-verdict').value = p[1];
      state.verdict = p[1]; state.page = 0; refresh();
      wrap.scrollIntoView({behavior: 'smooth'});
    });
  });

  /* ---- case detail ------------------------------------------------------ */
  var panel = document.getElementById('detail'), cache = {}, pending = null;
  window.levReportDetail = function (k, d) {
    cache[k] = d;
    if (pending === k) renderDetail(byId[k], d);
  };
  function closeDetail() {
    panel.hidden = true;
    panel.innerHTML = '';
    pending = null;
    if (/^#case-/.test(location.hash)) history.replaceState(null, '', location.pathname + location.search);
    document.body.classList.remove('has-detail');
  }
  document.addEventListener('keydown', function (ev) { if (ev.key === 'Escape' && !panel.hidden) closeDetail(); });
  panel.addEventListener('click', function (ev) {
    if (ev.target === panel || ev.target.closest('.close')) closeDetail();
  });
  function openDetail(c) {
    if (!c) return;
    pending = c.k;
    panel.hidden = false;
    history.replaceState(null, '', '#case-' + c.k);   /* a link to this case */
    document.body.classList.add('has-detail');
    if (c.x) return renderDetail(c, c.x);
    if (cache[c.k]) return renderDetail(c, cache[c.k]);
    if (!c.d || c.v === 3) return renderDetail(c, null);
    panel.innerHTML = '<div class="sheet"><p class="loading">loading case ' + c.k + '…</p></div>';
    var s = document.createElement('script');
    s.src = caseUrl(c, 'detail.js');
    s.onerror = function () {
      if (pending === c.k) renderDetail(c, null, 'no ' + c.d + '/detail.js: rebuild the report (levitator report DIR)');
    };
    document.head.appendChild(s);
  }
  function table(head, rows) {
    return '<table class="mini"><thead><tr>' + head.map(function (h) { return '<th>' + esc(h) + '</th>'; }).join('') +
      '</tr></thead><tbody>' + rows.map(function (r) {
        return '<tr>' + r.map(function (x) { return '<td>' + x + '</td>'; }).join('') + '</tr>';
      }).join('') + '</tbody></table>';
  }
  function renderDetail(c, d, note) {
    var h = '<div class="sheet" role="dialog" aria-label="case ' + c.k + '"><div class="sheet-head"><h2>case ' + c.k + ' ' + badge(c.v) +
      '</h2><button class="close" type="button" title="close (Esc)">×</button></div>';
    var kv = [];
    params.forEach(function (p, i) { if (c.p && c.p[i] !== null) kv.push([p, fmt(c.p[i], 6)]); });
    if (c.s !== undefined) kv.push(['seed', c.s]);
    if (c.sc) kv.push(['scene', c.sc]);
    if (d && d.exit !== undefined) kv.push(['exit status', d.exit]);
    if (d && d.sim_time !== null && d.sim_time !== undefined) kv.push(['simulated', fmt(d.sim_time) + ' s']);
    if (d && d.wall_time !== null && d.wall_time !== undefined) kv.push(['wall time', fmt(d.wall_time) + ' s']);
    h += '<dl class="kv">' + kv.map(function (p) { return '<dt>' + esc(p[0]) + '</dt><dd>' + esc(p[1]) + '</dd>'; }).join('') + '</dl>';
    if (c.e) h += '<p class="err-box">' + esc(c.e) + '</p>';
    if (note) h += '<p class="note">' + esc(note) + '</p>';
    if (c.o) h += '<p class="files">' + ['csv', 'events', 'summary', 'snapshot', 'video'].filter(function (k) { return c.o[k]; })
      .map(function (k) { return '<a href="' + esc(caseUrl(c, c.o[k])) + '">' + k + '</a>'; }).join(' · ') + '</p>';
    if (d) {
      if (d.expectations && d.expectations.length)
        h += '<h3>Expectations</h3>' + table(['', 'expectation', 'value'], d.expectations.map(function (x) {
          return [x.ok ? '<span class="ok">✓</span>' : '<span class="no">✗</span>', esc(x.text), esc(fmt(x.value, 6))];
        }));
      var t = d.t || [];
      var W = 620, H = 170;
      h += '<h3>Traces <span class="src">from ' + esc(d.src || 'summary') + (d.rows ? ', ' + d.rows + ' rows' : '') +
        (d.csv_error ? ' (' + esc(d.csv_error) + ')' : '') + '</span></h3>';
      if (t.length) {
        h += lineChart('height', 'y [m]', t, [{v: d.y, cls: 'c-y', label: 'y'}, {v: d.setpoint, cls: 'c-sp', label: 'setpoint'}], W, H);
        h += lineChart('voltage', 'v [V]', t, [{v: d.v, cls: 'c-v', label: 'v applied'}, {v: d.v_cmd, cls: 'c-vc', label: 'v commanded'}], W, H);
        if (d.vy) h += lineChart('sphere speed', 'vy [m/s]', t, [{v: d.vy, cls: 'c-vy', label: 'vy'}], W, H);
        if (d.omega) h += lineChart('motor speed', 'omega [rad/s]', t, [{v: d.omega, cls: 'c-om', label: 'omega'}], W, H);
      } else h += '<p class="note">no trace in the summary</p>';
      if (d.control && d.control.length)
        h += '<h3>Control</h3>' + table(['t0 [s]', 'setpoint [m]', 'rise [s]', 'overshoot [%]', 'settling [s]', 'ss error [m]', 'max error [m]'],
          d.control.map(function (s) {
            return [s.t0, s.setpoint, s.rise_time, s.overshoot, s.settling_time, s.steady_state_error, s.error_max].map(function (x) { return esc(fmt(x, 4)); });
          }));
      if (d.events) {
        h += '<h3>Events <span class="src">' + d.n_events + (d.n_events > d.events.length ? ', first ' + d.events.length + ' listed' : '') + '</span></h3>';
        h += d.events.length ? table(['start [s]', 'end [s]', 'kind', 'impact speed [m/s]', 'peak penetration [m]'], d.events.map(function (e) {
          return [fmt(e[0], 6), fmt(e[1], 6), '<span class="kind k-' + esc(e[2]) + '">' + esc(e[2]) + '</span>', fmt(e[3], 4), fmt(e[4], 4)];
        })) : '<p class="note">no events</p>';
      }
    }
    if (c.o && (c.o.snapshot || c.o.video)) {
      h += '<h3>Views</h3><div class="media">';
      if (c.o.snapshot) h += '<img alt="snapshot of case ' + c.k + '" src="' + esc(caseUrl(c, c.o.snapshot)) + '">';
      if (c.o.video) h += '<video controls preload="metadata" src="' + esc(caseUrl(c, c.o.video)) + '"></video>';
      h += '</div>';
    }
    panel.innerHTML = h + '</div>';
    panel.querySelector('.close').focus();
  }

  drawPlots();
  mark('plots');
  refresh();
  mark('table');
  var deep = /^#case-(\d+)$/.exec(location.hash);
  if (deep && byId[deep[1]]) openDetail(byId[deep[1]]);
  document.documentElement.setAttribute('data-ready', '1');
  window.levReportReadyMs = performance.now();
})();
