#!/usr/bin/env python3
"""One self-contained HTML page for a ceres_gait result, sweep, atlas or
comparison.

  report.py DIR [--output=FILE] [--prog=NAME]

`ceres_gait report DIR` runs this script. It reads what DIR holds, in the
order `ceres_gait plot` looks for it, and writes DIR/report.html (or FILE):

  DIR/sweep.json of a speed sweep (ceres_gait/studies/speed_sweep_file.h):
      the table of points (scheme, speed, gait, cost of transport, ...), the
      gait transitions, the shooting references of a refined sweep, Figs. 8
      and 9 (scripts/plot_sweep.py) and the animated gaits of the speeds
      plot_sweep.py shows (when their result directories are there);
  DIR/sweep.json of an apex sweep (`ceres_gait sweep hopper_hop`): the table
      of points and Fig. 5 (scripts/plot_active_hopper.py);
  DIR/atlas.json of a gait atlas (ceres_gait/studies/gait_atlas_file.h):
      per scheme the map of the winning gait and COT by speed and value,
      the transitions, the two atlas figures (scripts/plot_atlas.py) and
      the rows' sweep directories;
  DIR/comparison.json (ceres_gait/studies/passive_comparison.h): the table
      of runs and Figs. 2 and 3 (scripts/plot_passive_hopper.py);
  DIR/result.json (ceres_gait/io/result_writer.h): the verdict, the table of
      metrics, the gait and its contact schedule (one bar per foot, '#' of
      gait.contact_schedule), the figures (Figs. 6 and 7 of a biped, Fig. 4
      of a hopper), the gait animated in the page and the provenance: every
      top-level key the file records besides those (scheme, knots, version
      and command-line keys where present), the problem with all its
      settings, the model, the starts tried and the homotopy stages.

The page needs no network and no other file: figures are PNGs embedded as
base64, the animation is an inline SVG stick figure (the planar biped's legs
and feet, the hopper's body, leg and foot) that a short script steps through
one frame per knot, at one normalised time unit sqrt(l0/g) per second, with
a play/pause button and a slider. The animation element records its frame
count (data-frames) and how many frames it has shown (data-frames-shown); a
script error is written into the page's #page-errors box.

Exit status: 0 on success (the page's path is printed), 2 with a one-line
message on stderr when DIR holds nothing to report or its input is malformed
(nothing is written), 1 when the page cannot be written.
"""

import base64
import html
import json
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)
_dont_write_bytecode = sys.dont_write_bytecode
sys.dont_write_bytecode = True
try:
    import plot_active_hopper  # noqa: E402
    import plot_atlas  # noqa: E402
    import plot_biped  # noqa: E402
    import plot_passive_hopper  # noqa: E402
    import plot_sweep  # noqa: E402
    from result_files import (  # noqa: E402
        ArgumentParser, InputError, check_trajectory_lengths, is_number,
        load_json, load_result, require_trajectory_keys, run_reporting_errors,
        trajectory_matrix, trajectory_vector)
finally:
    sys.dont_write_bytecode = _dont_write_bytecode

CONTACT_THRESHOLD = plot_biped.CONTACT_THRESHOLD
# Keys of result.json that have a section of their own.
RESULT_SECTIONS = ("problem", "model", "metrics", "gait", "starts", "stages",
                   "trajectory")

# ---------------------------------------------------------------------------
# HTML pieces.


def esc(value):
    return html.escape(str(value), quote=True)


def fmt(value):
    """A table cell's text: numbers to 6 significant digits, null to a
    dash, booleans to yes/no, lists joined."""
    if value is None:
        return "\u2013"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.6g}" if math.isfinite(value) else "\u2013"
    if isinstance(value, list) and all(not isinstance(v, (dict, list))
                                       for v in value):
        return ", ".join(fmt(v) for v in value)
    if isinstance(value, (dict, list)):
        return json.dumps(value, sort_keys=True)
    return str(value)


def table(headers, rows, css_class=""):
    """An HTML table; each cell is a value (formatted by fmt) or a
    (value, css class) pair."""
    out = [f'<div class="table"><table class="{esc(css_class)}"><thead><tr>']
    out += [f"<th>{esc(h)}</th>" for h in headers]
    out.append("</tr></thead><tbody>")
    for row in rows:
        out.append("<tr>")
        for cell in row:
            value, cell_class = cell if isinstance(cell, tuple) else (cell,
                                                                      "")
            attribute = f' class="{esc(cell_class)}"' if cell_class else ""
            out.append(f"<td{attribute}>{esc(fmt(value))}</td>")
        out.append("</tr>")
    out.append("</tbody></table></div>")
    return "".join(out)


def key_value_table(mapping, css_class="keys"):
    return table(("key", "value"), [(key, mapping[key]) for key in mapping],
                 css_class)


def usable_cell(usable):
    return ("yes" if usable is True else "NOT usable",
            "usable" if usable is True else "unusable")


def flatten(value, prefix=""):
    """A nested object as {dotted.key: scalar or list}."""
    if not isinstance(value, dict):
        return {prefix: value}
    out = {}
    for key in sorted(value):
        out.update(flatten(value[key], f"{prefix}.{key}" if prefix else key))
    return out


def json_details(summary, value):
    text = json.dumps(value, indent=2, sort_keys=True)
    return (f"<details><summary>{esc(summary)}</summary>"
            f"<pre>{esc(text)}</pre></details>")


def provenance(root, shown):
    """Every top-level key of `root` not in `shown`: scalars and small
    objects as a table of dotted keys, larger values as JSON to unfold."""
    rows = {}
    details = []
    for key in sorted(root):
        if key in shown:
            continue
        flat = flatten(root[key], key)
        if len(flat) <= 40:
            rows.update(flat)
        else:
            details.append(json_details(key, root[key]))
    return key_value_table(rows, "keys provenance") + "".join(details)


def section(title, body, anchor):
    return (f'<section id="{esc(anchor)}"><h2>{esc(title)}</h2>{body}'
            f"</section>")


# ---------------------------------------------------------------------------
# Figures: the plotting scripts' own, drawn into a temporary directory and
# embedded as PNG.


def embedded_png(path, caption):
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return (f'<figure><img alt="{esc(caption)}" '
            f'src="data:image/png;base64,{data}">'
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def figures(draw, captions):
    """draw(out_dir) writes figures and returns their paths; the PNGs among
    them as embedded figures, captioned by captions[file name base]."""
    with tempfile.TemporaryDirectory(prefix="ceres_gait_report-") as scratch:
        written = draw(scratch)
        parts = []
        for path in written:
            base, extension = os.path.splitext(os.path.basename(path))
            if extension == ".png":
                parts.append(embedded_png(path, captions.get(base, base)))
        return "".join(parts)


def optional(make, what):
    """make() for a section that needs more than the main file (a result
    directory, a model the figures know): its reason in a note instead when
    it cannot be made."""
    try:
        return make()
    except InputError as e:
        return f'<p class="note">No {esc(what)}: {esc(e)}</p>'
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        return (f'<p class="note">No {esc(what)}: malformed input '
                f"({esc(type(e).__name__)}: {esc(e)})</p>")


# ---------------------------------------------------------------------------
# The contact schedule: one bar per foot over the stride.


def contact_names(model, count):
    """The feet, from the names of the vertical contact forces (lambda_yL ->
    L); "foot" for a single one."""
    forces = model.get("contact_forces", []) if isinstance(model,
                                                           dict) else []
    names = [f[len("lambda_y"):] for f in forces
             if isinstance(f, str) and f.startswith("lambda_y")]
    names = [name or "foot" for name in names]
    if len(names) != count:
        names = [f"contact {i}" for i in range(count)]
    return names


def contact_schedule_svg(gait, model):
    schedule = gait.get("contact_schedule")
    stride = gait.get("stride_time")
    if (not isinstance(schedule, list) or not schedule
            or not all(isinstance(s, str) and s for s in schedule)):
        raise InputError("result.json has no gait.contact_schedule")
    if not is_number(stride) or stride <= 0:
        raise InputError("result.json has no positive gait.stride_time")
    names = contact_names(model, len(schedule))
    width, left, row = 820, 70, 26
    height = row * len(schedule) + 30
    scale = (width - left - 10) / stride
    parts = [f'<svg class="contact-schedule" width="{width}" '
             f'height="{height}" viewBox="0 0 {width} {height}" '
             f'role="img" aria-label="contact schedule">']
    for i, (name, text) in enumerate(zip(names, schedule)):
        y = 5 + i * row
        parts.append(f'<text x="5" y="{y + 16}">{esc(name)}</text>')
        parts.append(f'<rect x="{left}" y="{y}" width="{width - left - 10}" '
                     f'height="{row - 6}" class="track"/>')
        step = stride / len(text)
        k = 0
        while k < len(text):
            if text[k] != "#":
                k += 1
                continue
            end = k
            while end < len(text) and text[end] == "#":
                end += 1
            parts.append(
                f'<rect class="stance" x="{left + k * step * scale:.2f}" '
                f'y="{y}" width="{(end - k) * step * scale:.2f}" '
                f'height="{row - 6}"><title>{esc(name)} in contact '
                f"{k * step:.3f} to {end * step:.3f}</title></rect>")
            k = end
    axis_y = 5 + len(schedule) * row + 14
    for fraction in (0.0, 0.25, 0.5, 0.75, 1.0):
        x = left + fraction * stride * scale
        anchor = "start" if fraction == 0 else (
            "end" if fraction == 1 else "middle")
        parts.append(f'<text x="{x:.1f}" y="{axis_y}" text-anchor="{anchor}"'
                     f' class="tick">{fraction * stride:.2f}</text>')
    parts.append("</svg>")
    caption = ("Contact schedule of the full stride (stride time "
               f"{stride:.4g} sqrt(l0/g)): a bar where the foot is in "
               "contact on an interval.")
    return "".join(parts) + f'<p class="caption">{esc(caption)}</p>'


# ---------------------------------------------------------------------------
# The animation: per knot, the stick figure as lines and circles.


def biped_animation(directory):
    """The full stride of a planar-biped result (scripts/plot_biped.py
    read_gait) as animation data."""
    gait = plot_biped.read_gait(directory)
    q = gait["q"]
    n = len(gait["t"])
    r_foot = gait["r_foot"]
    shapes = []
    for colour in plot_biped.LEG_COLOURS:
        shapes += [{"kind": "line", "colour": colour},
                   {"kind": "circle", "colour": colour}]
    shapes.append({"kind": "circle", "colour": "black", "fill": True})
    frames = []
    for k in range(n - 1):  # knot n-1 is knot 0 of the next stride
        hip = (q["x"][k], q["y"][k])
        frame = []
        for leg, side in enumerate(("L", "R")):
            foot = plot_biped.foot_position(gait, k, side)
            width = 3.0 if plot_biped.leg_loaded(gait, k, leg) else 1.2
            frame += [[hip[0], hip[1], foot[0], foot[1], width],
                      [foot[0], foot[1], r_foot]]
        frame.append([hip[0], hip[1], 0.04])
        frames.append(frame)
    path = [[float(x), float(y)] for x, y in zip(q["x"], q["y"])]
    return {"title": plot_biped.title(gait), "t": gait["t"][:n - 1],
            "shapes": shapes, "frames": frames, "path": path,
            "reach": 1.2}


def hopper_animation(directory):
    """A 1D hopper result: the main body at height y, the leg down to the
    foot at y - l, thick while the foot carries a force."""
    root, where = load_result(directory)
    model = root.get("model", {})
    coordinates = model.get("coordinates", []) if isinstance(model,
                                                             dict) else []
    forces = model.get("contact_forces", []) if isinstance(model,
                                                           dict) else []
    if "y" not in coordinates or "l" not in coordinates or not forces:
        raise InputError(f"{where}: model.coordinates lacks y or l")
    parameters = model.get("parameters", {})
    r_foot = parameters.get("r_foot", 0.05)
    traj = root.get("trajectory")
    if not isinstance(traj, dict):
        raise InputError(f"{where}: trajectory is missing")
    require_trajectory_keys(traj, ("t", "q", "lambda"), where)
    t = trajectory_vector(traj, "t", where)
    q = trajectory_matrix(traj, "q", len(coordinates), where)
    lam = trajectory_matrix(traj, "lambda", len(forces), where)
    check_trajectory_lengths(len(t), (q, lam), where)
    y = q[:, coordinates.index("y")]
    leg = q[:, coordinates.index("l")]
    shapes = [{"kind": "line", "colour": "tab:blue"},
              {"kind": "circle", "colour": "tab:blue"},
              {"kind": "circle", "colour": "black", "fill": True}]
    frames = []
    for k in range(len(t)):
        force = lam[max(k, 1), 0]  # row 0 acts on no interval
        width = 3.0 if force > CONTACT_THRESHOLD else 1.2
        foot = y[k] - leg[k]
        frames.append([[0.0, y[k], 0.0, foot, width],
                       [0.0, foot, float(r_foot)],
                       [0.0, y[k], 0.06]])
    return {"title": f"{root.get('scheme', '?')}, N = {len(t)}",
            "t": t, "shapes": shapes, "frames": frames, "path": [],
            "reach": 0.6}


MPL_COLOURS = {"tab:blue": "#1f77b4", "tab:red": "#d62728",
               "black": "#000000"}


def animation_html(data, index, caption):
    """An inline SVG and its frames (JSON) for the player script."""
    t = np.asarray(data["t"], dtype=float)
    frames = [[[round(float(v), 5) for v in shape] for shape in frame]
              for frame in data["frames"]]
    if len(frames) < 2 or not np.all(np.isfinite(t)):
        raise InputError("the trajectory has fewer than 2 finite knots")
    xs, ys = [], []
    for frame in frames:
        for shape in frame:
            if len(shape) == 5:
                xs += [shape[0], shape[2]]
                ys += [shape[1], shape[3]]
            else:
                xs += [shape[0] - shape[2], shape[0] + shape[2]]
                ys += [shape[1] - shape[2], shape[1] + shape[2]]
    margin = 0.15
    x0, x1 = min(xs) - margin, max(xs) + margin
    if x1 - x0 < 2 * data["reach"]:
        middle = 0.5 * (x0 + x1)
        x0, x1 = middle - data["reach"], middle + data["reach"]
    y0, y1 = min(min(ys), 0.0) - 0.1, max(ys) + margin
    step = float(np.median(np.diff(t))) if len(t) > 1 else 0.05
    payload = {
        "t": [round(float(v - t[0]), 5) for v in t],
        "interval_ms": int(min(1000, max(20, round(1000 * step)))),
        "shapes": [{"kind": s["kind"],
                    "colour": MPL_COLOURS.get(s["colour"], s["colour"]),
                    "fill": bool(s.get("fill"))} for s in data["shapes"]],
        "frames": frames,
    }
    path = " ".join(f"{x:.4f},{y:.4f}" for x, y in data["path"])
    # At most 760 pixels wide and 360 high.
    width = min(760.0, 360.0 * (x1 - x0) / (y1 - y0))
    # World coordinates, y up: the group is mirrored about y = 0.
    view = f"{x0:.4f} {-y1:.4f} {x1 - x0:.4f} {y1 - y0:.4f}"
    text = json.dumps(payload, separators=(",", ":")).replace("</", "<\\/")
    return (
        f'<div class="gait-animation" id="animation-{index}" '
        f'data-frames="{len(frames)}" data-frames-shown="0">'
        f'<svg viewBox="{view}" width="{width:.0f}" '
        f'height="{width * (y1 - y0) / (x1 - x0):.0f}" role="img" '
        f'aria-label="gait animation">'
        f'<g transform="scale(1,-1)">'
        f'<line x1="{x0:.4f}" y1="0" x2="{x1:.4f}" y2="0" stroke="#555" '
        f'stroke-width="1.5" vector-effect="non-scaling-stroke"/>'
        + (f'<polyline points="{path}" fill="none" stroke="#bbb" '
           f'stroke-width="1" vector-effect="non-scaling-stroke"/>'
           if path else "")
        + '<g class="figure"></g></g></svg>'
        '<div class="controls"><button type="button" class="play">pause'
        f'</button> <input type="range" class="scrub" min="0" '
        f'max="{len(frames) - 1}" value="0"> t = <span class="clock">0.00'
        f'</span>, frame <span class="frame">1</span>/{len(frames)}</div>'
        f'<p class="caption">{esc(caption)}</p>'
        f'<script type="application/json" class="animation-data">{text}'
        "</script></div>")


def result_animation(directory, root, index=0):
    problem = root.get("problem")
    model = root.get("model", {})
    name = model.get("name") if isinstance(model, dict) else None
    if isinstance(problem, dict) and isinstance(problem.get("half_stride"),
                                                dict):
        data = biped_animation(directory)
        caption = (f"{data['title']}: the full stride, the half stride and "
                   "its mirror; a leg is drawn thick while its foot carries "
                   "a normal force.")
    elif name == "hopper1d":
        data = hopper_animation(directory)
        caption = (f"{data['title']}: main body, leg and foot; the leg is "
                   "drawn thick while the foot carries a force.")
    else:
        raise InputError(f"no stick figure for model {name}")
    return animation_html(data, index, caption)


PLAYER_SCRIPT = """
(function () {
  var ns = 'http://www.w3.org/2000/svg';
  function Player(root) {
    var data = JSON.parse(root.querySelector('.animation-data').textContent);
    var layer = root.querySelector('g.figure');
    var clock = root.querySelector('.clock');
    var counter = root.querySelector('.frame');
    var scrub = root.querySelector('.scrub');
    var button = root.querySelector('.play');
    var elements = data.shapes.map(function (shape) {
      var element = document.createElementNS(ns, shape.kind);
      element.setAttribute('stroke', shape.colour);
      element.setAttribute('fill', shape.fill ? shape.colour : 'none');
      element.setAttribute('vector-effect', 'non-scaling-stroke');
      element.setAttribute('stroke-width', '1.2');
      element.setAttribute('stroke-linecap', 'round');
      layer.appendChild(element);
      return element;
    });
    var frame = 0, shown = 0, playing = true;
    function draw(k) {
      data.frames[k].forEach(function (v, i) {
        var element = elements[i];
        if (data.shapes[i].kind === 'line') {
          element.setAttribute('x1', v[0]);
          element.setAttribute('y1', v[1]);
          element.setAttribute('x2', v[2]);
          element.setAttribute('y2', v[3]);
          element.setAttribute('stroke-width', v[4]);
        } else {
          element.setAttribute('cx', v[0]);
          element.setAttribute('cy', v[1]);
          element.setAttribute('r', v[2]);
        }
      });
      clock.textContent = data.t[k].toFixed(2);
      counter.textContent = String(k + 1);
      scrub.value = String(k);
      shown += 1;
      root.setAttribute('data-frame', String(k));
      root.setAttribute('data-frames-shown', String(shown));
    }
    button.addEventListener('click', function () {
      playing = !playing;
      button.textContent = playing ? 'pause' : 'play';
    });
    scrub.addEventListener('input', function () {
      frame = Number(scrub.value);
      draw(frame);
    });
    draw(0);
    setInterval(function () {
      if (!playing) return;
      frame = (frame + 1) % data.frames.length;
      draw(frame);
    }, data.interval_ms);
  }
  document.querySelectorAll('.gait-animation').forEach(function (root) {
    new Player(root);
  });
})();
"""

# Written into #page-errors: any script error on the page.
ERROR_SCRIPT = """
window.addEventListener('error', function (event) {
  var box = document.getElementById('page-errors');
  box.textContent += 'script error: ' + event.message + '\\n';
  box.setAttribute('data-count', String(Number(box.getAttribute('data-count')) + 1));
});
"""

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1100px;
       color: #222; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
div.table { overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0; }
th, td { border: 1px solid #ddd; padding: 2px 8px; text-align: left; }
th { background: #f0f0f0; }
td.usable { color: #17651b; }
td.unusable { color: #b00020; font-weight: bold; }
.verdict { font-size: 1.1em; padding: 0.4em 0.8em; display: inline-block; }
.verdict.usable { background: #e3f3e4; }
.verdict.unusable { background: #fbe3e6; }
figure { margin: 0.8em 0; }
figure img { max-width: 100%; }
figcaption, .caption { font-size: 0.85em; color: #555; }
.contact-schedule .track { fill: #f2f2f2; }
.contact-schedule .stance { fill: #4a7fb5; }
.contact-schedule text { font-size: 12px; }
.gait-animation svg { border: 1px solid #ddd; background: #fcfcfc;
                      max-width: 100%; }
.controls { font-size: 0.85em; }
.note { color: #666; font-style: italic; }
#page-errors { color: #b00020; white-space: pre; }
pre { font-size: 0.8em; background: #f7f7f7; padding: 0.5em; }
"""


def page(title, subtitle, sections):
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f"<title>{esc(title)}</title><style>{STYLE}</style></head><body>"
        '<div id="page-errors" data-count="0"></div>'
        f"<script>{ERROR_SCRIPT}</script>"
        f"<h1>{esc(title)}</h1><p>{esc(subtitle)}</p>"
        + "".join(sections)
        + f"<script>{PLAYER_SCRIPT}</script></body></html>\n")


# ---------------------------------------------------------------------------
# The three kinds of directory.


def verdict(root):
    usable = root.get("usable") is True
    return (f'<p class="verdict {"usable" if usable else "unusable"}">'
            f'{"usable" if usable else "NOT usable"}: '
            f'{esc(root.get("message", ""))}</p>')


def gait_section(root):
    gait = root.get("gait")
    if not isinstance(gait, dict):
        return '<p class="note">result.json records no gait analysis.</p>'
    names = contact_names(root.get("model", {}),
                          len(gait.get("contact_schedule", []) or []))
    summary = {key: gait[key] for key in (
        "label", "stride_time", "double_support_fraction", "flight_fraction",
        "duty_factors", "max_humps", "alternating") if key in gait}
    order = gait.get("footfall_order")
    if isinstance(order, list):
        summary["footfall_order"] = [
            names[i] if isinstance(i, int) and 0 <= i < len(names) else i
            for i in order]
    body = key_value_table(summary, "keys gait")
    stances = gait.get("stances")
    if isinstance(stances, list) and stances:
        body += table(
            ("contact", "start time", "duration", "peak force", "humps"),
            [(names[s.get("contact")] if isinstance(s.get("contact"), int)
              and 0 <= s.get("contact") < len(names) else s.get("contact"),
              s.get("start_time"), s.get("duration"), s.get("peak_force"),
              s.get("humps")) for s in stances if isinstance(s, dict)],
            "stances")
    body += optional(lambda: contact_schedule_svg(gait, root.get("model")),
                     "contact schedule")
    return body


def stages_table(stages):
    def worst(stage, key):
        value = stage.get(key)
        return value.get("max") if isinstance(value, dict) else value

    rows = []
    for stage in stages:
        if not isinstance(stage, dict):
            continue
        rows.append((stage.get("index"), stage.get("relaxation"),
                     stage.get("penalty"), stage.get("ceres_iterations"),
                     stage.get("ceres_termination"), stage.get("objective"),
                     worst(stage, "dynamics_defect"),
                     worst(stage, "complementarity_violation"),
                     worst(stage, "boundary_defect"),
                     stage.get("backed_off"), stage.get("time_s")))
    return table(("stage", "relaxation", "penalty", "iterations",
                  "termination", "objective", "dynamics defect",
                  "complementarity", "boundary defect", "backed off",
                  "time [s]"), rows, "stages")


def result_figures(directory, root):
    problem = root.get("problem")
    model = root.get("model", {})
    if isinstance(problem, dict) and isinstance(problem.get("half_stride"),
                                                dict):
        return figures(
            lambda out: plot_biped.plot_gaits(out, [directory]),
            {"fig6_stick_figures": "Fig. 6: stick figures of the full "
                                   "stride",
             "fig7_vertical_forces": "Fig. 7: vertical contact forces"})
    if isinstance(model, dict) and model.get("name") == "hopper1d":
        return figures(
            lambda out: plot_active_hopper.plot_fig4(
                [plot_active_hopper.read_result(directory)],
                os.path.join(out, "fig4")),
            {"fig4": "Fig. 4: main body height, leg length, motor position, "
                     "contact force, motor torque and power"})
    raise InputError(f"no figures for model {model.get('name')}")


def result_report(directory):
    root, _ = load_result(directory)
    problem = root.get("problem")
    name = problem.get("name") if isinstance(problem, dict) else problem
    title = f"ceres_gait result: {name or os.path.basename(directory)}"
    description = (problem.get("description", "") if isinstance(problem, dict)
                   else "")
    metrics = root.get("metrics")
    summary = {key: root[key] for key in ("scheme", "knots", "h",
                                          "termination", "start")
               if key in root}
    if isinstance(metrics, dict):
        summary.update(metrics)
    sections = [
        section("Verdict and metrics", verdict(root)
                + key_value_table(summary, "keys metrics"), "metrics"),
        section("Gait", gait_section(root), "gait"),
        section("Animation", optional(
            lambda: result_animation(directory, root), "animation"),
            "animation"),
        section("Figures", optional(
            lambda: result_figures(directory, root), "figures"), "figures"),
    ]
    body = provenance(root, RESULT_SECTIONS)
    if isinstance(problem, dict):
        body += json_details("problem: every setting of the solve", problem)
    if isinstance(root.get("model"), dict):
        body += json_details("model", root["model"])
    starts = root.get("starts")
    if isinstance(starts, list) and starts:
        body += "<h3>Starts</h3>" + table(
            ("start", "scheme path", "usable", "objective", "gait",
             "time [s]"),
            [(s.get("description"), s.get("scheme_path"),
              usable_cell(s.get("usable")), s.get("objective"),
              s.get("gait"), s.get("time_s"))
             for s in starts if isinstance(s, dict)], "starts")
    stages = root.get("stages")
    if isinstance(stages, list) and stages:
        body += "<h3>Homotopy stages</h3>" + stages_table(stages)
    sections.append(section("Provenance", body, "provenance"))
    return page(title, description, sections)


def speed_sweep_report(directory, root):
    schemes = plot_sweep.read_sweep(directory)
    points = [p for p in root["points"] if isinstance(p, dict)]
    rows = []
    for p in points:
        gait = p.get("gait", {}) if isinstance(p.get("gait"), dict) else {}
        rows.append((p.get("scheme"), p.get("speed"), gait.get("label"),
                     p.get("cost_of_transport"), usable_cell(p.get("usable")),
                     p.get("knots"), p.get("stride_time"),
                     p.get("stride_length"),
                     gait.get("double_support_fraction"),
                     gait.get("flight_fraction"), gait.get("humps"),
                     p.get("start"), p.get("energetic_error"),
                     p.get("solve_time_s")))
    body = table(("scheme", "speed", "gait", "COT", "usable", "N",
                  "stride time", "stride length", "double support",
                  "flight", "humps", "start", "energetic error",
                  "solve time [s]"), rows, "points")
    sections = [section("Points", body, "points")]
    transitions = root.get("transitions")
    if isinstance(transitions, dict) and transitions:
        rows = [(scheme, t.get("from"), t.get("to"), t.get("speed_below"),
                 t.get("speed_above"), t.get("abrupt_flight"))
                for scheme, entries in transitions.items()
                if isinstance(entries, list)
                for t in entries if isinstance(t, dict)]
        sections.append(section("Gait transitions", table(
            ("scheme", "from", "to", "speed below", "speed above",
             "abrupt flight"), rows, "transitions"), "transitions"))
    references = root.get("reference")
    if isinstance(references, list) and references:
        rows = [(r.get("speed"), r.get("gait"), r.get("cost_of_transport"),
                 usable_cell(r.get("usable")), r.get("penalty"),
                 r.get("resimulation"), r.get("time_s"))
                for r in references if isinstance(r, dict)]
        sections.append(section("Shooting references", table(
            ("speed", "sequence", "COT", "usable", "penalty",
             "re-simulation", "time [s]"), rows, "references"),
            "references"))
    sections.append(section("Figures", figures(
        lambda out: plot_sweep.plot_speed_figures(directory, out, schemes),
        {"fig8_cost_of_transport": "Fig. 8: cost of transport against "
                                   "speed, coloured by gait (hollow: not "
                                   "usable)",
         "fig9_support_and_flight": "Fig. 9: double-support and flight time "
                                    "per stride"}), "figures"))
    animations = []
    last = list(schemes)[-1]
    for index, p in enumerate(plot_sweep.representative_points(
            schemes[last])):
        animations.append(optional(
            lambda: animation_html(
                biped_animation(p["directory"]), index,
                f"{last}, v = {p['speed']:g}: {p['label']}, COT "
                f"{fmt(p['cot'])}"), f"animation at v = {p['speed']:g}"))
    sections.append(section("Animations", "".join(animations) or
                            '<p class="note">No usable point.</p>',
                            "animation"))
    sections.append(section("Provenance", provenance(
        root, ("points", "transitions", "reference")), "provenance"))
    return page(f"ceres_gait speed sweep: {root.get('problem', '?')}",
                f"{len(points)} points, {len(schemes)} scheme(s)", sections)


def atlas_report(directory):
    parameter, _, schemes, transitions = plot_atlas.read_atlas(directory)
    root = load_json(os.path.join(directory, "atlas.json"), "atlas file")
    sections = []
    for scheme, points in schemes.items():
        speeds, values, at = plot_atlas.grid_of(points)
        rows = []
        for speed in speeds:
            row = [speed]
            for value in values:
                p = at.get((value, speed))
                row.append("-" if p is None or not p["usable"] else
                           f"{p['label']} {fmt(p['cot'])}")
            rows.append(row)
        sections.append(section(
            f"Map: {plot_sweep.SCHEME_NAMES.get(scheme, scheme)}",
            table(["speed"] + [f"{parameter} = {fmt(v)}" for v in values],
                  rows, "atlas"), f"map_{scheme}"))
    rows = [(t["scheme"], t["value"], t["from"], t["to"],
             t.get("speed_below"), t.get("speed_above"))
            for entries in transitions.values() for t in entries]
    sections.append(section("Gait transitions", table(
        ("scheme", parameter, "from", "to", "speed below", "speed above"),
        rows, "transitions") if rows else '<p class="note">None.</p>',
        "transitions"))
    sections.append(section("Figures", figures(
        lambda out: plot_atlas.make_figures(directory, out),
        {"atlas_gaits": f"The winning gait by speed and {parameter}, with "
                        "the transition lines (dashed: the problem's own "
                        "value)",
         "atlas_cot": "The cost of transport by speed and "
                      f"{parameter}"}), "figures"))
    rows = [(r.get("value"), r.get("directory")) for r in
            root.get("rows", []) if isinstance(r, dict)]
    sections.append(section("Sweeps", table(
        (parameter, "speed sweep (its own report: ceres_gait report DIR)"),
        rows, "rows"), "sweeps"))
    sections.append(section("Provenance", provenance(
        root, ("rows", "points", "transitions")), "provenance"))
    count = sum(len(points) for points in schemes.values())
    return page(f"ceres_gait atlas: {root.get('problem', '?')} over "
                f"{parameter}", f"{count} points, {len(schemes)} scheme(s)",
                sections)


def apex_sweep_report(directory, root):
    sweep = plot_active_hopper.read_sweep(directory)
    parameter = sweep["parameter"]
    rows = [(p.get("scheme"), p.get(parameter), p.get("knots"),
             usable_cell(p.get("usable")), p.get("positive_work"),
             p.get("h"), p.get("stride_time"), p.get("solve_time_s"))
            for p in root["points"] if isinstance(p, dict)]
    sections = [
        section("Points", table(("scheme", parameter, "N", "usable",
                                 "positive work W", "h", "stride time",
                                 "solve time [s]"), rows, "points"),
                "points"),
        section("Figures", figures(
            lambda out: plot_active_hopper.plot_fig5(sweep, out),
            {plot_active_hopper.FIG5_NAME: "Fig. 5: positive work against "
                                           "apex height"}), "figures"),
        section("Provenance", provenance(root, ("points", "reference")),
                "provenance"),
    ]
    return page(f"ceres_gait {parameter} sweep: {sweep['problem'] or '?'}",
                f"{len(rows)} points", sections)


def comparison_report(directory):
    comparison = plot_passive_hopper.read_comparison(directory)
    root = load_json(os.path.join(directory, "comparison.json"),
                     "comparison.json")
    runs = comparison["runs"]
    rows = [(r.get("scheme"), r.get("h"), r.get("knots"),
             usable_cell(r.get("usable")), r.get("max_height_error"),
             r.get("energy_ratio"), r.get("analytic_energy_ratio"),
             r.get("max_energy_error"), r.get("stages"),
             r.get("ceres_iterations"), r.get("solve_time_s"))
            for r in runs]
    report_time = next((r.get("energy_report_time") for r in runs
                        if is_number(r.get("energy_report_time"))), None)
    sections = [
        section("Runs", table(
            ("scheme", "h", "N", "usable", "max height error",
             f"E/E0 at t = {fmt(report_time)}", "analytic E/E0",
             "max energy error", "stages", "iterations", "solve time [s]"),
            rows, "runs"), "runs"),
        section("Figures", figures(
            lambda out: plot_passive_hopper.plot_comparison(directory, out),
            {plot_passive_hopper.FIG2_NAME: "Fig. 2: trajectories against "
                                            "the analytic solution",
             plot_passive_hopper.FIG3_NAME: "Fig. 3: energy"}), "figures"),
        section("Provenance", provenance(root, ("runs",)), "provenance"),
    ]
    return page(f"ceres_gait comparison: {comparison['problem'] or '?'}",
                f"{len(runs)} runs against the analytic solution", sections)


def report(directory):
    """The page for `directory` (the kind found as described above)."""
    if not os.path.isdir(directory):
        raise InputError(f"{directory} is not a directory")
    sweep_path = os.path.join(directory, "sweep.json")
    if os.path.isfile(sweep_path):
        root = load_json(sweep_path, "sweep file")
        if not isinstance(root, dict) or not isinstance(root.get("points"),
                                                        list):
            raise InputError(f"{sweep_path}: points is missing")
        if root.get("parameter") == "speed":
            return speed_sweep_report(directory, root)
        return apex_sweep_report(directory, root)
    if os.path.isfile(os.path.join(directory, "atlas.json")):
        return atlas_report(directory)
    if os.path.isfile(os.path.join(directory, "comparison.json")):
        return comparison_report(directory)
    if os.path.isfile(os.path.join(directory, "result.json")):
        return result_report(directory)
    raise InputError(f"{directory} holds no sweep.json, atlas.json, "
                     f"comparison.json or result.json")


def write_report(directory, output):
    text = report(directory)  # everything read before anything is written
    output = output or os.path.join(directory, "report.html")
    temporary = f"{output}.tmp"
    try:
        with open(temporary, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(temporary, output)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    return [output]


def main(argv):
    parser = ArgumentParser(
        prog="report.py",
        description="One self-contained HTML page for a result, sweep or "
                    "comparison directory.")
    parser.add_argument("directory", metavar="DIR")
    parser.add_argument("--output", default=None,
                        help="the page to write (default: DIR/report.html)")
    parser.add_argument("--prog", default="report.py",
                        help="the name that starts the error messages")
    args = parser.parse_args(argv)
    return run_reporting_errors(
        args.prog, lambda: write_report(args.directory, args.output),
        "the report")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
