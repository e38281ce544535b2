//! The README's plots as a user sees them. Each plot command is run as the README gives it,
//! its SVG rendered to PNG with resvg (pure Rust; the system's fonts, DejaVu Sans on Debian)
//! and the picture checked:
//!
//! - it is drawn: the ink covers a fair share of the canvas, and every text has glyphs on it;
//! - the texts (titles, axis titles, tick labels, keys, mode and per-rev labels: their ink
//!   boxes as rendered, not as estimated) are inside the canvas and none overlaps another;
//! - no text sits on a data curve: with the texts and their label backgrounds taken out of the
//!   SVG, no coloured pixel is left where a text was;
//! - round tick labels have no ".0"; the axis titles carry their units.
//!
//! `FFR_BLADE_DOCS=1 cargo test --release --test plots` also writes the PNGs into docs/ for
//! the README (docs/campbell.png, docs/campbell_compare.png, docs/campbell_per_rev.png,
//! docs/simulate.png).

use resvg::{tiny_skia, usvg};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, OnceLock};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ffr-blade"))
}

fn out(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plots");
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The system's fonts, with the generic families on a sans-serif face that is there.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        let families: Vec<String> = db.faces().flat_map(|f| f.families.iter().map(|(n, _)| n.clone())).collect();
        let sans = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans"]
            .into_iter()
            .find(|f| families.iter().any(|g| g == f))
            .map(str::to_string)
            .or_else(|| families.first().cloned());
        let sans =
            sans.expect("no fonts on this machine to render the plots' text with: install one (Debian: apt-get install fonts-dejavu-core)");
        db.set_sans_serif_family(sans.clone());
        db.set_serif_family(sans);
        Arc::new(db)
    })
    .clone()
}

#[derive(Debug)]
struct Text {
    text: String,
    ink: tiny_skia::Rect,
}

fn collect_texts(group: &usvg::Group, out: &mut Vec<Text>) {
    for node in group.children() {
        match node {
            usvg::Node::Group(g) => collect_texts(g, out),
            usvg::Node::Text(t) => {
                let text: String = t.chunks().iter().map(|c| c.text()).collect::<String>().trim().to_string();
                let ink = t.flattened().abs_bounding_box();
                let ink = ink.unwrap_or_else(|| panic!("{text:?} has no glyphs: the fonts did not render"));
                out.push(Text { text, ink });
            }
            _ => {}
        }
    }
}

fn render(svg: &str) -> (tiny_skia::Pixmap, Vec<Text>) {
    let db = fonts();
    let resolver = usvg::FontdbResolver::new(move || db);
    let resolvers = usvg::Resolvers { font: &resolver, ..usvg::Resolvers::default() };
    let tree = usvg::Tree::from_data(svg.as_bytes(), &usvg::Options::default(), &resolvers).expect("the plot is valid SVG");
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let mut texts = Vec::new();
    collect_texts(tree.root(), &mut texts);
    (pixmap, texts)
}

/// The SVG without its texts and without the label backgrounds (fill #FFFFFE, src/cli/plot/style.rs's
/// LABEL_BACKGROUND), which would hide a curve under a label.
fn strip_texts(svg: &str) -> String {
    let mut s = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        s.push_str(&rest[..i]);
        let end = rest[i..].find("</text>").expect("closed text") + i + "</text>".len();
        rest = &rest[end..];
    }
    s.push_str(rest);
    s.lines().filter(|l| !(l.contains("<rect") && l.contains("fill=\"#FFFFFE\""))).collect::<Vec<_>>().join("\n")
}

fn pixel(p: &tiny_skia::Pixmap, x: u32, y: u32) -> [u8; 3] {
    let c = p.pixel(x, y).unwrap();
    [c.red(), c.green(), c.blue()]
}

/// Pixels in a box (shrunk by `inset`) for which `f` holds.
fn count(p: &tiny_skia::Pixmap, r: &tiny_skia::Rect, inset: f32, f: impl Fn([u8; 3]) -> bool) -> usize {
    let (x0, y0) = ((r.left() + inset).max(0.0).ceil() as u32, (r.top() + inset).max(0.0).ceil() as u32);
    let (x1, y1) = (((r.right() - inset).floor() as u32).min(p.width() - 1), ((r.bottom() - inset).floor() as u32).min(p.height() - 1));
    let mut n = 0;
    for y in y0..=y1.max(y0) {
        for x in x0..=x1.max(x0) {
            if x <= x1 && y <= y1 && f(pixel(p, x, y)) {
                n += 1;
            }
        }
    }
    n
}

fn ink([r, g, b]: [u8; 3]) -> bool {
    r.min(g).min(b) < 200
}

fn coloured([r, g, b]: [u8; 3]) -> bool {
    r.max(g).max(b) - r.min(g).min(b) > 90
}

fn overlap(a: &tiny_skia::Rect, b: &tiny_skia::Rect) -> bool {
    // ink boxes that touch are fine; half a pixel into each other is not
    a.left() + 0.5 < b.right() && b.left() + 0.5 < a.right() && a.top() + 0.5 < b.bottom() && b.top() + 0.5 < a.bottom()
}

/// Everything wrong with the rendered SVG, one line each.
fn problems(name: &str, svg: &str, pixmap: &tiny_skia::Pixmap, texts: &[Text]) -> Vec<String> {
    let mut p = Vec::new();
    let (w, h) = (pixmap.width() as f32, pixmap.height() as f32);
    let all = tiny_skia::Rect::from_xywh(0.0, 0.0, w, h).unwrap();
    let share = count(pixmap, &all, 0.0, |c| c != [255, 255, 255]) as f64 / (w * h) as f64;
    if !(0.03..0.6).contains(&share) {
        p.push(format!("{name}: {:.1} % of the canvas drawn", 100.0 * share));
    }
    if texts.len() < 20 {
        p.push(format!("{name}: only {} texts", texts.len()));
    }
    let (stripped, _) = render(&strip_texts(svg));
    for (i, t) in texts.iter().enumerate() {
        if !(t.ink.left() >= 0.0 && t.ink.top() >= 0.0 && t.ink.right() <= w && t.ink.bottom() <= h) {
            p.push(format!("{name}: {:?} leaves the canvas at {:?}", t.text, t.ink));
        }
        if count(pixmap, &t.ink, 0.0, ink) == 0 {
            p.push(format!("{name}: no ink where {:?} is", t.text));
        }
        let on_curve = count(&stripped, &t.ink, 1.0, coloured);
        if on_curve > 0 {
            p.push(format!("{name}: {:?} at {:?} sits on a curve ({on_curve} coloured pixels under it)", t.text, t.ink));
        }
        for u in &texts[i + 1..] {
            if overlap(&t.ink, &u.ink) {
                p.push(format!("{name}: {:?} {:?} overlaps {:?} {:?}", t.text, t.ink, u.text, u.ink));
            }
        }
        let number = !t.text.is_empty() && t.text.chars().all(|c| c.is_ascii_digit() || c == '.' || c == '−' || c == '-');
        if number && t.text.ends_with(".0") {
            p.push(format!("{name}: tick label {:?}", t.text));
        }
    }
    p
}

/// Renders `svg_path`, runs every check, writes the PNG (and into docs/ with FFR_BLADE_DOCS);
/// returns the texts for the plot's own checks.
fn check(name: &str, svg_path: &Path) -> (tiny_skia::Pixmap, Vec<Text>) {
    let svg = std::fs::read_to_string(svg_path).unwrap();
    let (pixmap, texts) = render(&svg);
    let png = out(&format!("{name}.png"));
    pixmap.save_png(&png).unwrap();
    if std::env::var_os("FFR_BLADE_DOCS").is_some() {
        let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs").join(format!("{name}.png"));
        pixmap.save_png(&docs).unwrap();
        eprintln!("wrote {}", docs.display());
    }
    let p = problems(name, &svg, &pixmap, &texts);
    assert!(p.is_empty(), "{}", p.join("\n"));
    (pixmap, texts)
}

fn has<'a>(texts: &'a [Text], s: &str) -> Vec<&'a Text> {
    texts.iter().filter(|t| t.text == s).collect()
}

/// A rotated axis title at the left edge: taller than wide, within `x_max` of the edge.
fn y_title(name: &str, texts: &[Text], s: &str, x_max: f32) {
    let t = has(texts, s);
    assert!(!t.is_empty(), "{name}: no y-axis title {s:?} in {:?}", texts.iter().map(|t| &t.text).collect::<Vec<_>>());
    assert!(t.iter().all(|t| t.ink.height() > 3.0 * t.ink.width() && t.ink.right() < x_max), "{name}: {s:?} at {:?}", t[0].ink);
}

fn campbell(name: &str, extra: &[&str]) -> (tiny_skia::Pixmap, Vec<Text>) {
    let svg = out(&format!("{name}.svg"));
    let o = bin().arg("campbell").args(extra).arg("--csv").arg(out(&format!("{name}.csv"))).arg("--plot").arg(&svg).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check(name, &svg)
}

fn campbell_labels(name: &str, texts: &[Text]) {
    for want in
        ["lag 1", "flap 1", "flap 2", "torsion 1", "lag 2", "flap 3", "flap 4", "lag 3", "torsion 2", "flap 5", "1/rev", "3/rev", "10/rev"]
    {
        assert!(!has(texts, want).is_empty(), "{name}: no label {want:?}");
    }
}

#[test]
fn campbell_diagram() {
    // README: cargo run --release -- campbell --csv out/campbell.csv --plot out/campbell.svg
    let (_, texts) = campbell("campbell", &[]);
    campbell_labels("campbell", &texts);
    y_title("campbell", &texts, "frequency (Hz)", 40.0);
    assert!(!has(&texts, "rotor speed (rpm)").is_empty());
    assert!(!has(&texts, "nominal 424 rpm").is_empty());
    for tick in ["0", "20", "120", "500"] {
        assert!(!has(&texts, tick).is_empty(), "no tick {tick:?}");
    }
}

#[test]
fn campbell_compare_shows_the_torsion_shift() {
    // the paper's comparison, about the undeformed blade
    let (_, texts) = campbell("campbell_compare", &["--compare", "--reference", "undeformed"]);
    campbell_labels("campbell_compare", &texts);
    assert!(!has(&texts, "S = complemented").is_empty() && !has(&texts, "S = translational").is_empty());
    // the second panel: the relative change of each mode, the torsion mode labelled in it
    let diff_title = has(&texts, "frequency change (%)");
    assert_eq!(diff_title.len(), 1);
    let panel_top = diff_title[0].ink.top() - 150.0;
    let torsion: Vec<&Text> = has(&texts, "torsion 1").into_iter().filter(|t| t.ink.top() > panel_top).collect();
    assert_eq!(torsion.len(), 1, "torsion 1 in the difference panel");
    // its axis reaches the −3.5 % of the torsion mode at nominal speed
    assert!(["−3", "−4"].iter().all(|t| !has(&texts, t).is_empty()));
}

#[test]
fn campbell_per_rev() {
    let (_, texts) = campbell("campbell_per_rev", &["--per-rev"]);
    campbell_labels("campbell_per_rev", &texts);
    y_title("campbell_per_rev", &texts, "frequency / Ω_nominal (per rev)", 40.0);
    assert!(texts.iter().any(|t| t.text.starts_with("rotor speed Ω / Ω_nominal")));
    for tick in ["1", "4", "16", "0.2", "1.2"] {
        assert!(!has(&texts, tick).is_empty(), "no tick {tick:?}");
    }
}

#[test]
fn simulate_time_history() {
    let svg = out("simulate.svg");
    let o = bin().args(["simulate", "--csv"]).arg(out("simulate.csv")).arg("--plot").arg(&svg).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, texts) = check("simulate", &svg);
    for (title, x_max) in [
        ("tip deflection (mm)", 40.0),
        ("root radial force (kN)", 40.0),
        ("root bending moment (kN·m)", 40.0),
        ("tip elastic twist (mrad)", 600.0),
        ("root shear (kN)", 600.0),
        ("root torque (N·m)", 600.0),
    ] {
        y_title("simulate", &texts, title, x_max);
    }
    assert_eq!(has(&texts, "time (s)").len(), 2);
    assert!(texts.iter().all(|t| !t.text.contains("/ 10")));
}

#[test]
fn the_checks_catch_the_faults_issue_14_found() {
    // the Campbell SVG with the old faults put back in: a label on a curve, a label over
    // another, a tick label with ".0", a tick label clipped at the right edge
    let svg_path = out("faults.svg");
    let o = bin().args(["campbell", "--csv"]).arg(out("faults.csv")).arg("--plot").arg(&svg_path).output().unwrap();
    assert!(o.status.success());
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    // the first point of a torsion-coloured curve segment (below the key's swatches)
    let (x, y) = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#D62728\"") && l.contains("stroke-width=\"3\""))
        .map(|l| l.split("points=\"").nth(1).unwrap().split_whitespace().next().unwrap().split_once(',').unwrap())
        .find(|(_, y)| y.parse::<f64>().unwrap() > 150.0)
        .unwrap();
    let text = |x: &str, y: &str, s: &str| {
        format!("<text x=\"{x}\" y=\"{y}\" dy=\"0.5ex\" font-family=\"sans-serif\" font-size=\"12.5\" fill=\"#000000\">{s}</text>\n")
    };
    let title = svg.lines().position(|l| l.starts_with("<text")).unwrap();
    let (tx, ty) = (attr(svg.lines().nth(title).unwrap(), "x"), attr(svg.lines().nth(title).unwrap(), "y"));
    let faults = [
        text(x, y, "torsion 1"),
        text(&(tx.parse::<f64>().unwrap() + 4.0).to_string(), &ty, "over the title"),
        text("20", "600", "40.0"),
        text("1090", "300", "120"),
    ]
    .concat();
    let bad = svg.replace("</svg>", &format!("{faults}</svg>"));
    let (pixmap, texts) = render(&bad);
    let p = problems("faults", &bad, &pixmap, &texts);
    for want in ["\"torsion 1\" at", "sits on a curve", "overlaps \"over the title\"", "tick label \"40.0\"", "\"120\" leaves the canvas"] {
        assert!(p.iter().any(|l| l.contains(want)), "no {want:?} in {p:#?}");
    }
    // and nothing else
    assert_eq!(p.len(), 4, "{p:#?}");
}

fn attr(line: &str, name: &str) -> String {
    line.split(&format!(" {name}=\"")).nth(1).unwrap().split('"').next().unwrap().to_string()
}

fn run_and_check(name: &str, args: &[&str]) -> Vec<Text> {
    let svg = out(&format!("{name}.svg"));
    let o = bin().args(args).arg("--csv").arg(out(&format!("{name}.csv"))).arg("--plot").arg(&svg).output().unwrap();
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    let (pixmap, texts) = render(&text);
    let p = problems(name, &text, &pixmap, &texts);
    assert!(p.is_empty(), "{}", p.join("\n"));
    texts
}

fn fixture(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(p).to_string_lossy().into_owned()
}

#[test]
fn other_plots_keep_their_texts_apart_too() {
    // crowded: 20 modes up to 36/rev, every line still labelled (some by a leader line)
    let texts = run_and_check("dense", &["campbell", "--modes", "20"]);
    let mode_labels = texts
        .iter()
        .filter(|t| {
            t.text.split_once(' ').is_some_and(|(k, n)| ["flap", "lag", "torsion", "axial"].contains(&k) && n.parse::<u32>().is_ok())
        })
        .count();
    assert!(mode_labels >= 20, "{mode_labels} mode labels");
    // one speed; two modes compared; a blade that diverges (a 0 Hz line) at the last speed
    run_and_check("single_speed", &["campbell", "--rpm", "300:300:1", "--modes", "6"]);
    run_and_check("two_modes", &["campbell", "--modes", "2", "--compare"]);
    run_and_check("precone", &["campbell", &fixture("bmodes_precone/precone_blade.bmi"), "--rpm", "0:60:7", "--modes", "6", "--compare"]);
    run_and_check("bmodes", &["campbell", &fixture("bmodes/03_rotating_uniform_blade/rotating_blade.bmi"), "--modes", "6"]);
    run_and_check("spin_up", &["simulate", "--scenario", "spin-up", "--duration", "2"]);
    run_and_check("steady", &["simulate", "--scenario", "steady", "--duration", "0.3"]);
}
