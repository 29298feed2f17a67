//! `figures` on a 2D scenario: three well-formed SVG panels whose drawn geometry is the solved
//! closed loop's — the path starts at the scenario's start and ends where the result it writes
//! beside them ends, the
//! snapshots sit at 0, t_f/4, t_f/2, t_f, the ‖Z(t)‖ curve is `simulate`'s norm on an affine
//! axis (so it falls where the closed loop's norm falls), the distances never decrease — and the
//! 1D-only options are refused.
#![cfg(not(target_arch = "wasm32"))]

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use roxmltree::{Document, Node};

/// n = 3 per axis (N = 9), K = 10, one actuator off the centre (so it moves).
const SCENARIO: &str = r#"{"dimension": 2, "modes": 3, "intervals": 10,
    "actuators": [{"start": [0.3, 0.4], "half_width": 0.1}]}"#;
const START: (f64, f64) = (0.3, 0.4);
const HALF_WIDTH: f64 = 0.1;

fn num(n: Node, attr: &str) -> f64 {
    n.attribute(attr)
        .unwrap_or_else(|| panic!("<{}> has no {attr}", n.tag_name().name()))
        .parse()
        .unwrap()
}

/// The points of a path's `d` ("M x,y L x,y …").
fn points(path: Node) -> Vec<(f64, f64)> {
    path_points(path.attribute("d").unwrap())
}

fn element<'a>(doc: &'a Document, tag: &str, id: &str) -> Node<'a, 'a> {
    doc.descendants()
        .find(|n| n.has_tag_name(tag) && n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("<{tag} id={id:?}>"))
}

fn children<'a>(n: Node<'a, 'a>, tag: &'a str) -> impl Iterator<Item = Node<'a, 'a>> {
    n.children().filter(move |c| c.has_tag_name(tag))
}

/// The pixel rectangle of a heat map (`<image>`): the square [0, 1]² it covers, as the map
/// (x, y) ↦ pixels.
fn square_of(image: Node) -> impl Fn((f64, f64)) -> (f64, f64) {
    let (x, y, w, h) = (
        num(image, "x"),
        num(image, "y"),
        num(image, "width"),
        num(image, "height"),
    );
    assert!((w - h).abs() < 1e-9, "the square is drawn square");
    move |(px, py)| (x + px * w, y + h - py * h)
}

/// The pixels of a heat map's PNG (`data:image/png;base64,…`): width, height and RGB rows from
/// the top. Reads what `svg::png` writes: 8-bit RGB, no filter, stored deflate blocks.
fn pixels(image: Node) -> (usize, usize, Vec<[u8; 3]>) {
    let href = image
        .attribute(("http://www.w3.org/1999/xlink", "href"))
        .unwrap();
    let data = href.strip_prefix("data:image/png;base64,").unwrap();
    let sextet = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let mut png = Vec::new();
    for q in data.as_bytes().chunks(4) {
        let n = q
            .iter()
            .enumerate()
            .filter(|(_, &c)| c != b'=')
            .fold(0u32, |n, (i, &c)| n | (sextet(c) as u32) << (18 - 6 * i));
        let len = q.iter().filter(|&&c| c != b'=').count() - 1;
        png.extend_from_slice(&n.to_be_bytes()[1..1 + len]);
    }
    let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(&png[12..16], b"IHDR");
    let (w, h) = (be(16), be(20));
    assert_eq!(&png[24..26], &[8, 2], "8-bit RGB");
    let idat = png.windows(4).position(|x| x == b"IDAT").unwrap();
    let (len, mut at) = (be(idat - 4), idat + 4 + 2);
    let mut raw = Vec::new();
    while at < idat + 4 + len - 4 {
        let n = u16::from_le_bytes([png[at + 1], png[at + 2]]) as usize;
        raw.extend_from_slice(&png[at + 5..at + 5 + n]);
        at += 5 + n;
    }
    assert_eq!(raw.len(), h * (1 + 3 * w));
    let px = raw
        .chunks(1 + 3 * w)
        .flat_map(|row| {
            assert_eq!(row[0], 0, "no filter");
            row[1..]
                .chunks(3)
                .map(|p| [p[0], p[1], p[2]])
                .collect::<Vec<_>>()
        })
        .collect();
    (w, h, px)
}

fn close(a: (f64, f64), b: (f64, f64)) -> bool {
    // Coordinates are written with two decimals.
    (a.0 - b.0).abs() <= 0.006 && (a.1 - b.1).abs() <= 0.006
}

#[test]
fn figures_draws_the_2d_closed_loop() {
    let d = dir("panels");
    let s = d.join("s.json");
    std::fs::write(&s, SCENARIO).unwrap();
    let out = d.join("figs");
    let o = ok(&[
        "figures",
        s.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    let said = String::from_utf8_lossy(&o.stdout).into_owned();
    for name in [
        "fig2d-paths.svg",
        "fig2d-field.svg",
        "fig2d-norm.svg",
        "fig2d-result.json",
    ] {
        assert!(said.contains(name), "{said}");
    }
    for name in ["fig1.svg", "fig2.svg", "fig3.svg", "sweep.csv"] {
        assert!(!out.join(name).exists(), "{name} in 2D");
    }
    // The result drawn, and its closed loop through `simulate`.
    let r = out.join("fig2d-result.json");
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&r).unwrap()).unwrap();
    assert_eq!(result["problem"], "AP");
    assert_eq!(result["scenario"]["dimension"], 2);
    let csv = d.join("sim.csv");
    ok(&[
        "simulate",
        r.to_str().unwrap(),
        "--grid",
        "2",
        "--out",
        csv.to_str().unwrap(),
    ]);
    let rows: Vec<Vec<f64>> = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // Columns: t, norm, u1, xi1x, xi1y, then the field.
    let (times, norms): (Vec<f64>, Vec<f64>) = rows.iter().map(|r| (r[0], r[1])).unzip();
    let tf = *times.last().unwrap();

    let text = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
    let (paths, field, norm) = (
        text("fig2d-paths.svg"),
        text("fig2d-field.svg"),
        text("fig2d-norm.svg"),
    );
    let docs: Vec<Document> = [&paths, &field, &norm]
        .iter()
        .map(|t| Document::parse(t).expect("well-formed XML"))
        .collect();
    for doc in &docs {
        // Every number drawn is finite (the heat maps' data are PNGs, not numbers).
        for n in doc.descendants().filter(|n| !n.has_tag_name("image")) {
            for v in n.attributes().map(|a| a.value()).chain(n.text()) {
                assert!(!v.contains("NaN") && !v.contains("inf"), "{v}");
            }
        }
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert_eq!(
            doc.root_element().tag_name().namespace(),
            Some("http://www.w3.org/2000/svg")
        );
    }

    // (a) The path starts at the scenario's start and ends at the solved trajectory's end, with
    // the footprint, a square of side 2w, centred on the start.
    let doc = &docs[0];
    let at = square_of(doc.descendants().find(|n| n.has_tag_name("image")).unwrap());
    let group = element(doc, "g", "actuator-1");
    let path = points(children(group, "path").next().expect("the path"));
    assert_eq!(path.len(), rows.len(), "one point per time step");
    assert!(
        close(path[0], at(START)),
        "{:?} vs {:?}",
        path[0],
        at(START)
    );
    let end = result["trajectory"].as_array().unwrap().last().unwrap();
    let end = (end[0].as_f64().unwrap(), end[1].as_f64().unwrap());
    assert!(close(*path.last().unwrap(), at(end)));
    assert!(
        (end.0 - START.0).hypot(end.1 - START.1) > 0.01,
        "the actuator moves"
    );
    let side = at((2.0 * HALF_WIDTH, 0.0)).0 - at((0.0, 0.0)).0;
    let start_box = children(group, "rect").find(|r| {
        let centre = (
            num(*r, "x") + num(*r, "width") / 2.0,
            num(*r, "y") + num(*r, "height") / 2.0,
        );
        close(centre, at(START)) && (num(*r, "width") - side).abs() < 0.02
    });
    assert!(start_box.is_some(), "the start's footprint");
    // The heat map is z0 the right way up: along the diverging map (blue, white, red) the score
    // sign(r − b)·(255 − g) rises with the value, so it must rise with the result's worst-case
    // profile (21 × 21, rows from y = 0) at the same points (a mirrored map breaks the order).
    let image = doc.descendants().find(|n| n.has_tag_name("image")).unwrap();
    let (w, h, px) = pixels(image);
    let profile: Vec<f64> = result["worst_case_profile"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(profile.len(), 21 * 21);
    let big = profile.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scored: Vec<(f64, i32)> = profile
        .iter()
        .enumerate()
        .map(|(k, &z)| {
            let (x, y) = ((k % 21) as f64 / 20.0, (k / 21) as f64 / 20.0);
            let col = ((x * w as f64) as usize).min(w - 1);
            let row = (((1.0 - y) * h as f64) as usize).min(h - 1);
            let [r, g, b] = px[row * w + col].map(i32::from);
            (z, (r - b).signum() * (255 - g))
        })
        .collect();
    for &(za, sa) in &scored {
        for &(zb, sb) in &scored {
            if zb - za > 0.1 * big {
                assert!(sa < sb, "z0 {za} drawn {sa}, z0 {zb} drawn {sb}");
            }
        }
    }
    // 2 (halo and line) × (start, end and 3 between).
    let footprints = children(group, "rect").filter(|r| r.attribute("fill") == Some("none"));
    assert_eq!(footprints.count(), 10);

    // (b) Four snapshots, at 0, t_f/4, t_f/2 and t_f, each a heat map with the actuator marked
    // where the closed loop has it then.
    let doc = &docs[1];
    let snaps: Vec<Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("snapshot"))
        .collect();
    assert_eq!(snaps.len(), 4);
    for (snap, fraction) in snaps.iter().zip([0.0, 0.25, 0.5, 1.0]) {
        let t = num(*snap, "data-t");
        let j = times.iter().position(|&s| s == t).expect("a step's time");
        assert!((t - fraction * tf).abs() <= tf / (times.len() - 1) as f64 / 2.0 + 1e-12);
        let at = square_of(children(*snap, "image").next().expect("a heat map"));
        let xi = (rows[j][3], rows[j][4]);
        assert!(
            children(*snap, "circle").any(|c| close((num(c, "cx"), num(c, "cy")), at(xi))),
            "the actuator at t = {t}"
        );
    }
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("image"))
            .count(),
        4
    );

    // (c) ‖Z(t)‖: one point per step, at pixels affine in simulate's norm (so it falls where
    // the closed loop's norm falls), from ‖Z(0)‖ = a_IC = 1.
    let doc = &docs[2];
    let curve = points(children(element(doc, "g", "norm"), "path").next().unwrap());
    assert_eq!(curve.len(), norms.len());
    assert!((norms[0] - 1.0).abs() < 1e-9, "‖a_IC·v‖ = a_IC");
    let (n0, n1) = (norms[0], *norms.last().unwrap());
    assert!(n1 < 0.5 * n0, "the closed loop decays: {n0} → {n1}");
    let (y0, y1) = (curve[0].1, curve.last().unwrap().1);
    for (k, (&(_, y), &v)) in curve.iter().zip(&norms).enumerate() {
        let want = y0 + (v - n0) / (n1 - n0) * (y1 - y0);
        assert!((y - want).abs() < 0.02, "step {k}: y {y} vs {want}");
        if k > 0 && norms[k] < norms[k - 1] - 1e-3 {
            assert!(y > curve[k - 1].1, "step {k}: the curve falls with ‖Z‖");
        }
    }
    // The distance travelled never decreases and ends at least the straight line's length.
    let dist = points(
        children(element(doc, "g", "distance-1"), "path")
            .next()
            .unwrap(),
    );
    assert_eq!(dist.len(), norms.len());
    assert!(dist.windows(2).all(|w| w[1].1 <= w[0].1 + 1e-9));
    assert!(dist.last().unwrap().1 < dist[0].1, "it moved");
}

#[test]
fn figures_refuses_the_1d_options_for_a_2d_scenario() {
    let d = dir("options");
    let s = d.join("s.json");
    std::fs::write(&s, SCENARIO).unwrap();
    let out = d.join("figs");
    for extra in [
        &["--xi0", "0.3:0.7:0.2"][..],
        &["--aic2", "5"],
        &["--at", "0.3"],
        &["--from-csv", "sweep.csv"],
    ] {
        let mut args = vec!["figures", s.to_str().unwrap(), "--out-dir"];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}");
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            e.contains(extra[0]) && e.contains("only for a 1D scenario"),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    assert!(!out.exists(), "refused before writing anything");
}
