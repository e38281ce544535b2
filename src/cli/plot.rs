//! SVG Campbell diagram: frequency against rotor speed, per-rev lines, labelled modes.

use crate::analysis::campbell::Campbell;
use crate::analysis::modal::ModeKind;
use plotters::prelude::*;
use std::path::Path;

fn color(kind: ModeKind) -> RGBColor {
    match kind {
        ModeKind::Flap => RGBColor(31, 119, 180),
        ModeKind::Lag => RGBColor(44, 160, 44),
        ModeKind::Torsion => RGBColor(214, 39, 40),
        ModeKind::Axial => RGBColor(148, 103, 189),
    }
}

/// One set of Campbell lines to draw, with its legend name; `dashed` for the comparison set.
pub struct Curves<'a> {
    pub campbell: &'a Campbell,
    pub name: &'a str,
    pub dashed: bool,
}

/// Writes the Campbell diagram. `nominal` (rad/s) is marked with a vertical line.
pub fn campbell_svg(path: &Path, title: &str, sets: &[Curves], nominal: f64) -> Result<(), String> {
    let rpm = |w: f64| w * 30.0 / std::f64::consts::PI;
    let first = sets.first().ok_or("nothing to plot")?;
    let speeds = &first.campbell.speeds;
    let x0 = rpm(*speeds.first().ok_or("no speeds")?);
    let x1 = rpm(*speeds.last().ok_or("no speeds")?).max(x0 + 1e-9);
    let fmax = sets
        .iter()
        .flat_map(|s| s.campbell.lines.iter().flat_map(|l| l.points.iter().map(|p| p.frequency_hz)))
        .fold(0.0, f64::max)
        * 1.08;
    let fmax = if fmax > 0.0 { fmax } else { 1.0 };
    let root = SVGBackend::new(path, (1000, 720)).into_drawing_area();
    let e = |x: String| format!("cannot draw the plot: {x}");
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .right_y_label_area_size(20)
        .build_cartesian_2d(x0..x1, 0.0..fmax)
        .map_err(|x| e(x.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("rotor speed (rpm)")
        .y_desc("frequency (Hz)")
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|x| e(x.to_string()))?;
    // per-rev lines: f = k Ω / 2π
    let per_rev_max = (fmax / (x1 / 60.0)).ceil() as usize;
    let grey = RGBColor(170, 170, 170);
    for k in 1..=per_rev_max.min(40) {
        let kk = k as f64;
        let f_end = kk * x1 / 60.0;
        chart
            .draw_series(DashedLineSeries::new(vec![(x0, kk * x0 / 60.0), (x1, f_end)], 4, 4, grey.stroke_width(1)))
            .map_err(|x| e(x.to_string()))?;
        let (lx, ly) = if f_end <= fmax { (x1, f_end) } else { (fmax * 60.0 / kk, fmax) };
        chart
            .draw_series(std::iter::once(Text::new(format!("{k}/rev"), (lx - 0.03 * (x1 - x0), ly * 0.985), ("sans-serif", 12).into_font().color(&grey))))
            .map_err(|x| e(x.to_string()))?;
    }
    if nominal > 0.0 && rpm(nominal) >= x0 && rpm(nominal) <= x1 {
        let r = rpm(nominal);
        chart
            .draw_series(DashedLineSeries::new(vec![(r, 0.0), (r, fmax)], 8, 4, BLACK.mix(0.5).stroke_width(1)))
            .map_err(|x| e(x.to_string()))?;
        chart
            .draw_series(std::iter::once(Text::new("nominal", (r, fmax * 0.97), ("sans-serif", 12))))
            .map_err(|x| e(x.to_string()))?;
    }
    for set in sets {
        for line in &set.campbell.lines {
            let pts: Vec<(f64, f64)> = set.campbell.speeds.iter().zip(&line.points).map(|(w, p)| (rpm(*w), p.frequency_hz)).collect();
            // each segment in the colour of the mode's character at its end: a line that
            // veers into another family changes colour
            for (k, seg) in pts.windows(2).enumerate() {
                let c = color(line.points[k + 1].kind);
                if set.dashed {
                    chart.draw_series(DashedLineSeries::new(seg.to_vec(), 7, 5, c.stroke_width(2))).map_err(|x| e(x.to_string()))?;
                } else {
                    chart.draw_series(LineSeries::new(seg.to_vec(), c.stroke_width(3))).map_err(|x| e(x.to_string()))?;
                }
            }
            if !set.dashed {
                chart
                    .draw_series(pts.iter().zip(&line.points).map(|(p, lp)| Circle::new(*p, 3, color(lp.kind).filled())))
                    .map_err(|x| e(x.to_string()))?;
                if let (Some(&(x, y)), Some(lp)) = (pts.last(), line.points.last()) {
                    chart
                        // the line's name (its character at the first speed); where coupling has
                        // changed its character by the last speed, that is named too
                        .draw_series(std::iter::once(Text::new(
                            if lp.kind == line.kind { line.label.clone() } else { format!("{} ({} at the end)", line.label, lp.kind.name()) },
                            (x - 0.09 * (x1 - x0), y + 0.012 * fmax),
                            ("sans-serif", 13).into_font().color(&color(lp.kind)),
                        )))
                        .map_err(|x| e(x.to_string()))?;
                }
            }
        }
    }
    if sets.len() > 1 {
        for (i, set) in sets.iter().enumerate() {
            let y = fmax * (0.95 - 0.045 * i as f64);
            let xa = x0 + 0.03 * (x1 - x0);
            let xb = x0 + 0.09 * (x1 - x0);
            let style = BLACK.stroke_width(2);
            if set.dashed {
                chart.draw_series(DashedLineSeries::new(vec![(xa, y), (xb, y)], 7, 5, style)).map_err(|x| e(x.to_string()))?;
            } else {
                chart.draw_series(LineSeries::new(vec![(xa, y), (xb, y)], style)).map_err(|x| e(x.to_string()))?;
            }
            chart
                .draw_series(std::iter::once(Text::new(format!("S = {}", set.name), (xb + 0.01 * (x1 - x0), y + 0.012 * fmax), ("sans-serif", 14))))
                .map_err(|x| e(x.to_string()))?;
        }
    }
    root.present().map_err(|x| e(x.to_string()))?;
    Ok(())
}

/// Two panels against time: tip deflections (flap, lag in mm; twist in mrad) and root loads
/// (shear and moments in kN and kN·m; the radial force in kN on its own curve).
pub fn time_svg(path: &Path, title: &str, rows: &[super::simulate::Row]) -> Result<(), String> {
    let e = |x: String| format!("cannot draw the plot: {x}");
    let root = SVGBackend::new(path, (1000, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|x| e(x.to_string()))?;
    let panels = root.split_evenly((2, 1));
    let t1 = rows.last().map(|r| r.time).unwrap_or(1.0).max(1e-9);
    type Sel = fn(&super::simulate::Row) -> f64;
    let groups: [(&str, Vec<(&str, Sel, RGBColor)>); 2] = [
        ("tip deflection (mm, mrad)", vec![
            ("flap z (mm)", |r| 1e3 * r.out.tip_disp.z, RGBColor(31, 119, 180)),
            ("lag y (mm)", |r| 1e3 * r.out.tip_disp.y, RGBColor(44, 160, 44)),
            ("twist (mrad)", |r| 1e3 * r.out.tip_rot.x, RGBColor(214, 39, 40)),
        ]),
        ("root loads (kN, kN·m)", vec![
            ("radial force x / 10 (kN)", |r| 1e-4 * r.out.root_force.x, RGBColor(120, 120, 120)),
            ("flap shear z (kN)", |r| 1e-3 * r.out.root_force.z, RGBColor(31, 119, 180)),
            ("flap moment y (kN·m)", |r| 1e-3 * r.out.root_moment.y, RGBColor(23, 190, 207)),
            ("lag moment z (kN·m)", |r| 1e-3 * r.out.root_moment.z, RGBColor(44, 160, 44)),
            ("torque x (kN·m)", |r| 1e-3 * r.out.root_moment.x, RGBColor(214, 39, 40)),
        ]),
    ];
    for (area, (ylabel, series)) in panels.iter().zip(groups.iter()) {
        let (mut lo, mut hi) = (f64::MAX, f64::MIN);
        for (_, f, _) in series {
            for r in rows {
                let v = f(r);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !(lo.is_finite() && hi.is_finite()) || hi - lo < 1e-12 {
            lo -= 1.0;
            hi += 1.0;
        }
        let pad = 0.08 * (hi - lo);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t1, (lo - pad)..(hi + pad))
            .map_err(|x| e(x.to_string()))?;
        chart.configure_mesh().x_desc("time (s)").y_desc(*ylabel).light_line_style(RGBColor(235, 235, 235)).draw().map_err(|x| e(x.to_string()))?;
        for (name, f, c) in series {
            let c = *c;
            chart
                .draw_series(LineSeries::new(rows.iter().map(|r| (r.time, f(r))), c.stroke_width(2)))
                .map_err(|x| e(x.to_string()))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|x| e(x.to_string()))?;
    }
    Ok(())
}
