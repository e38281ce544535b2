"""The main job's figure (packaging/run_default.py, out/fmu_default.png) read as an engineer
reads it: every axis named with its unit, no scaled curves, each curve filling its axis, the
legends outside the data, the gust window marked, no two texts overlapping, and the caption
saying what damps the ringing and where the closed loop is."""
import importlib.util
import os

import numpy as np
import pytest

from conftest import ROOT

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")


def run_default():
    spec = importlib.util.spec_from_file_location("run_default", os.path.join(ROOT, "packaging", "run_default.py"))
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


@pytest.fixture(scope="module")
def figure(default_fmu, tmp_path_factory):
    m = run_default()
    res = m.simulate(default_fmu)
    fig = m.figure(res, m.stations(default_fmu), m.flap_mode())
    png = tmp_path_factory.mktemp("plots") / "fmu_default.png"
    fig.savefig(png, dpi=110)
    return m, fig, png


def boxes_overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_every_axis_has_a_label_with_a_unit_and_no_curve_is_scaled(figure):
    m, fig, _ = figure
    axes = [a for a in fig.axes if a.lines]
    assert len(axes) == 7
    for ax in axes:
        label = ax.get_ylabel()
        assert "(" in label and label.rstrip().endswith(")"), "y axis without a unit: %r" % label
        for line in ax.lines:
            assert "/ 10" not in line.get_label() and "×" not in line.get_label(), line.get_label()
    bottom = [a for a in axes if a.get_xlabel()]
    assert len(bottom) == 2 and all(a.get_xlabel() == "time (s)" for a in bottom)


def test_each_curve_fills_a_fair_share_of_its_axis(figure):
    # a quantity drawn on an axis scaled for another (the torque beside kN·m moments) is a
    # flat line: every curve spans at least a fifth of its axis, the largest more than half
    _, fig, _ = figure
    for ax in (a for a in fig.axes if a.lines):
        lo, hi = ax.get_ylim()
        spans = [(np.ptp(line.get_ydata()) / (hi - lo), line.get_label()) for line in ax.lines]
        assert max(s for s, _ in spans) > 0.5, (ax.get_ylabel(), spans)
        for s, name in spans:
            assert s > 0.2, "%s on %r spans %.0f %% of its axis" % (name, ax.get_ylabel(), 100 * s)


def test_legends_are_outside_the_data_and_no_texts_overlap(figure):
    _, fig, _ = figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts = []
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is not None:
            box = legend.get_window_extent(renderer)
            frame = ax.get_window_extent(renderer)
            assert box.y0 >= frame.y1 - 1, "legend of %r over its data" % ax.get_ylabel()
            texts += [(t.get_text(), t.get_window_extent(renderer)) for t in legend.get_texts()]
        texts += [(t.get_text(), t.get_window_extent(renderer)) for t in [ax.yaxis.label, ax.xaxis.label, ax.title]]
        # the tick labels drawn: those within the axis limits (matplotlib keeps one beyond)
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            for value, t in zip(axis.get_majorticklocs(), axis.get_majorticklabels()):
                if t.get_visible() and min(lo, hi) <= value <= max(lo, hi):
                    texts.append((t.get_text(), t.get_window_extent(renderer)))
    texts += [(t.get_text(), t.get_window_extent(renderer)) for t in fig.texts + ([] if fig._suptitle in fig.texts else [fig._suptitle])]
    texts = [(s, b) for s, b in texts if s.strip()]
    width, height = fig.canvas.get_width_height()
    for i, (s, a) in enumerate(texts):
        assert a.x0 >= 0 and a.y0 >= 0 and a.x1 <= width and a.y1 <= height, "%r leaves the figure" % s
        for u, b in texts[i + 1:]:
            assert not boxes_overlap(a, b), "%r overlaps %r" % (s, u)


def test_the_gust_window_is_marked_and_the_caption_explains_the_ringing(figure):
    m, fig, _ = figure
    t0, t1 = m.GUST
    for ax in (a for a in fig.axes if a.lines):
        # axvspan: a rectangle in data x (and axes y) from t0 to t1
        spans = [p for p in ax.patches if np.allclose([p.get_x(), p.get_x() + p.get_width()], [t0, t1])]
        assert spans, "no gust window on %r" % ax.get_ylabel()
    caption = " ".join(t.get_text() for t in fig.texts)
    assert "structural damping" in caption and "damping ratio 0.000" in caption, caption
    assert "examples/hover_trim.py" in caption
    assert "gust" in fig._suptitle.get_text()


def test_the_png_is_drawn(figure):
    _, _, png = figure
    image = matplotlib.image.imread(png)
    assert image.shape[0] > 800 and image.shape[1] > 1000
    ink = (image[:, :, :3].mean(axis=2) < 0.9).mean()
    assert 0.03 < ink < 0.5, ink
