//! A little hand-written SVG: a document, plot axes with "nice" ticks, line series with
//! markers, legends, and a diverging colour map for heat maps.

use std::fmt::Write as _;

/// Font stack of every figure.
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Escapes text for XML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number with at most two decimals, for coordinates.
fn c(x: f64) -> String {
    let r = (x * 100.0).round() / 100.0;
    if r == r.trunc() {
        format!("{}", r as i64)
    } else {
        format!("{r}")
    }
}

/// An SVG document being written.
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
    clips: usize,
}

impl Svg {
    /// A blank white document of `width` × `height` pixels.
    pub fn new(width: f64, height: f64) -> Svg {
        let mut s = Svg {
            width,
            height,
            body: String::new(),
            clips: 0,
        };
        s.rect(0.0, 0.0, width, height, "#ffffff", None);
        s
    }

    /// Appends raw SVG.
    pub fn raw(&mut self, text: &str) {
        self.body.push_str(text);
        self.body.push('\n');
    }

    /// A rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: Option<&str>) {
        let stroke = stroke
            .map(|s| format!(r#" stroke="{s}""#))
            .unwrap_or_default();
        let _ = writeln!(
            self.body,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{fill}"{stroke}/>"#,
            c(x),
            c(y),
            c(w),
            c(h)
        );
    }

    /// A line segment.
    pub fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: &str, width: f64) {
        let _ = writeln!(
            self.body,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{stroke}" stroke-width="{width}"/>"#,
            c(x1),
            c(y1),
            c(x2),
            c(y2)
        );
    }

    /// The figure's title: bold, 17 px, centred across the canvas at its top.
    pub fn heading(&mut self, content: &str) {
        self.text(
            self.width / 2.0,
            28.0,
            17.0,
            "middle",
            content,
            None,
            Some("bold"),
        );
    }

    /// Text; `anchor` is start, middle or end; `rotate` turns it about its anchor point.
    #[allow(clippy::too_many_arguments)]
    pub fn text(
        &mut self,
        x: f64,
        y: f64,
        size: f64,
        anchor: &str,
        content: &str,
        rotate: Option<f64>,
        weight: Option<&str>,
    ) {
        let rot = rotate
            .map(|r| format!(r#" transform="rotate({r} {} {})""#, c(x), c(y)))
            .unwrap_or_default();
        let weight = weight
            .map(|w| format!(r#" font-weight="{w}""#))
            .unwrap_or_default();
        let _ = writeln!(
            self.body,
            r#"<text x="{}" y="{}" font-size="{size}" text-anchor="{anchor}"{weight}{rot}>{}</text>"#,
            c(x),
            c(y),
            esc(content)
        );
    }

    /// A new clip-path id for the rectangle given.
    pub fn clip(&mut self, x: f64, y: f64, w: f64, h: f64) -> String {
        self.clips += 1;
        let id = format!("clip{}", self.clips);
        let _ = writeln!(
            self.body,
            r#"<clipPath id="{id}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
            c(x),
            c(y),
            c(w),
            c(h)
        );
        id
    }

    /// The finished document.
    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"{FONT}\" fill=\"#222222\">\n{}</svg>\n",
            self.body,
            w = c(self.width),
            h = c(self.height),
        )
    }
}

/// Marker drawn at each data point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Marker {
    /// A filled circle.
    Circle,
    /// An open square.
    Square,
}

/// How a series is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// Stroke colour.
    pub color: String,
    /// Stroke width.
    pub width: f64,
    /// SVG dash array, e.g. `"6 4"`.
    pub dash: Option<String>,
    /// Marker at each point.
    pub marker: Option<Marker>,
}

impl Style {
    /// A solid line.
    pub fn solid(color: &str, width: f64) -> Style {
        Style {
            color: color.into(),
            width,
            dash: None,
            marker: None,
        }
    }

    /// A dashed line.
    pub fn dashed(color: &str, width: f64) -> Style {
        Style {
            dash: Some("7 4".into()),
            ..Style::solid(color, width)
        }
    }

    /// With a marker.
    pub fn with_marker(mut self, m: Marker) -> Style {
        self.marker = Some(m);
        self
    }

    fn stroke_attrs(&self) -> String {
        let dash = self
            .dash
            .as_ref()
            .map(|d| format!(r#" stroke-dasharray="{d}""#))
            .unwrap_or_default();
        format!(
            r#"fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round"{dash}"#,
            self.color, self.width
        )
    }

    fn marker_at(&self, svg: &mut Svg, x: f64, y: f64) {
        match self.marker {
            Some(Marker::Circle) => svg.raw(&format!(
                r#"<circle cx="{}" cy="{}" r="3.2" fill="{}"/>"#,
                c(x),
                c(y),
                self.color
            )),
            Some(Marker::Square) => svg.raw(&format!(
                r##"<rect x="{}" y="{}" width="6" height="6" fill="#ffffff" stroke="{}" stroke-width="1.4"/>"##,
                c(x - 3.0),
                c(y - 3.0),
                self.color
            )),
            None => {}
        }
    }
}

/// Tick positions covering a range with 1-2-5 steps, and a label format.
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    /// The tick values.
    pub values: Vec<f64>,
    /// The step between ticks.
    pub step: f64,
    /// Power of ten factored out of the labels (0: none).
    pub exponent: i32,
}

impl Ticks {
    /// About `count` nice ticks covering [lo, hi] (the range is widened to whole ticks when
    /// `widen`).
    pub fn nice(lo: f64, hi: f64, count: usize) -> Ticks {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
            (lo - d, hi + d)
        };
        let raw = (hi - lo) / count.max(1) as f64;
        let p = 10f64.powf(raw.log10().floor());
        let f = raw / p;
        let step = p * if f < 1.5 {
            1.0
        } else if f < 3.5 {
            2.0
        } else if f < 7.5 {
            5.0
        } else {
            10.0
        };
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        let values = (first..=last).map(|i| i as f64 * step).collect::<Vec<_>>();
        let big = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let exponent = if big > 0.0 && !(1e-2..1e5).contains(&big) {
            big.log10().floor() as i32
        } else {
            0
        };
        Ticks {
            values,
            step,
            exponent,
        }
    }

    /// The nice range [first tick below lo, first tick above hi] for data in [lo, hi].
    pub fn padded_range(lo: f64, hi: f64, count: usize) -> (f64, f64) {
        let t = Ticks::nice(lo, hi, count);
        let lo2 = (lo / t.step + 1e-9).floor() * t.step;
        let hi2 = (hi / t.step - 1e-9).ceil() * t.step;
        if hi2 > lo2 {
            (lo2, hi2)
        } else {
            (lo2 - t.step, hi2 + t.step)
        }
    }

    /// The label of a tick value.
    pub fn label(&self, v: f64) -> String {
        let scale = 10f64.powi(-self.exponent);
        let step = self.step * scale;
        let decimals = if step >= 1.0 {
            0
        } else {
            (-step.log10() - 1e-9).ceil() as usize
        };
        let x = v * scale;
        let x = if x.abs() < step * 1e-6 { 0.0 } else { x };
        let s = format!("{x:.decimals$}");
        s.replace('-', "−")
    }

    /// The axis-label suffix for the factored power of ten, e.g. " (×10⁻³)".
    pub fn suffix(&self) -> String {
        if self.exponent == 0 {
            String::new()
        } else {
            format!(" (×10{})", superscript(self.exponent))
        }
    }
}

/// An integer in superscript digits.
pub fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|ch| match ch {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// A plot area: its pixel rectangle and the data ranges it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Axes {
    /// Left edge in pixels.
    pub left: f64,
    /// Top edge in pixels.
    pub top: f64,
    /// Width in pixels.
    pub width: f64,
    /// Height in pixels.
    pub height: f64,
    /// Data x range.
    pub x: (f64, f64),
    /// Data y range.
    pub y: (f64, f64),
}

impl Axes {
    /// Pixel x of data x.
    pub fn sx(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * self.width
    }

    /// Pixel y of data y.
    pub fn sy(&self, y: f64) -> f64 {
        self.top + self.height - (y - self.y.0) / (self.y.1 - self.y.0) * self.height
    }

    /// Frame, grid lines, ticks, tick labels and axis labels.
    pub fn draw(&self, svg: &mut Svg, xt: &Ticks, yt: &Ticks, xlabel: &str, ylabel: &str) {
        self.draw_frame(svg, xt, yt, xlabel, ylabel, true);
    }

    /// Like [`Axes::draw`], with or without grid lines.
    pub fn draw_frame(
        &self,
        svg: &mut Svg,
        xt: &Ticks,
        yt: &Ticks,
        xlabel: &str,
        ylabel: &str,
        grid: bool,
    ) {
        let (l, t, w, h) = (self.left, self.top, self.width, self.height);
        let inside = |v: f64, r: (f64, f64)| v >= r.0.min(r.1) - 1e-12 && v <= r.0.max(r.1) + 1e-12;
        for &v in xt.values.iter().filter(|&&v| inside(v, self.x)) {
            let x = self.sx(v);
            if grid {
                svg.line(x, t, x, t + h, "#e4e4e4", 1.0);
            }
            svg.line(x, t + h, x, t + h + 5.0, "#444444", 1.0);
            svg.text(x, t + h + 20.0, 13.0, "middle", &xt.label(v), None, None);
        }
        for &v in yt.values.iter().filter(|&&v| inside(v, self.y)) {
            let y = self.sy(v);
            if grid {
                svg.line(l, y, l + w, y, "#e4e4e4", 1.0);
            }
            svg.line(l - 5.0, y, l, y, "#444444", 1.0);
            svg.text(l - 8.0, y + 4.5, 13.0, "end", &yt.label(v), None, None);
        }
        svg.raw(&format!(
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#444444" stroke-width="1"/>"##,
            c(l),
            c(t),
            c(w),
            c(h)
        ));
        svg.text(
            l + w / 2.0,
            t + h + 42.0,
            14.0,
            "middle",
            &format!("{xlabel}{}", xt.suffix()),
            None,
            None,
        );
        let widest = yt
            .values
            .iter()
            .map(|&v| yt.label(v).chars().count())
            .max()
            .unwrap_or(1) as f64;
        let lx = l - 16.0 - 7.6 * widest;
        svg.text(
            lx,
            t + h / 2.0,
            14.0,
            "middle",
            &format!("{ylabel}{}", yt.suffix()),
            Some(-90.0),
            None,
        );
    }

    /// A panel title above the frame.
    pub fn title(&self, svg: &mut Svg, text: &str) {
        svg.text(
            self.left + self.width / 2.0,
            self.top - 12.0,
            15.0,
            "middle",
            text,
            None,
            Some("bold"),
        );
    }

    /// A polyline through the points (clipped to the frame), with markers.
    pub fn series(&self, svg: &mut Svg, points: &[(f64, f64)], style: &Style) {
        if points.is_empty() {
            return;
        }
        let clip = svg.clip(self.left, self.top, self.width, self.height);
        let mut d = String::new();
        for (i, &(x, y)) in points.iter().enumerate() {
            let _ = write!(
                d,
                "{}{},{}",
                if i == 0 { "M" } else { " L" },
                c(self.sx(x)),
                c(self.sy(y))
            );
        }
        svg.raw(&format!(
            r#"<path d="{d}" {} clip-path="url(#{clip})"/>"#,
            style.stroke_attrs()
        ));
        if style.marker.is_some() {
            for &(x, y) in points {
                style.marker_at(svg, self.sx(x), self.sy(y));
            }
        }
    }

    /// A heat map filling the frame: `rows` of values (the top row first, each from the left),
    /// sampled at the cells' centres and coloured by [`diverging`] of value / `zlim`, embedded
    /// as a PNG (which viewers smooth when they scale it).
    pub fn heatmap(&self, svg: &mut Svg, rows: &[Vec<f64>], zlim: f64) {
        let (w, h) = (rows.first().map_or(0, Vec::len), rows.len());
        let pixels: Vec<[u8; 3]> = rows
            .iter()
            .flatten()
            .map(|&z| rgb(&diverging(z / zlim)))
            .collect();
        svg.raw(&format!(
            "<image x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,{}\"/>",
            self.left,
            self.top,
            self.width,
            self.height,
            base64(&png(w, h, &pixels))
        ));
    }

    /// A rectangle [x0, x1] × [y0, y1] in data coordinates, clipped to the frame, stroked in
    /// the style's colour, width and dash (no fill).
    pub fn rect(&self, svg: &mut Svg, (x0, x1): (f64, f64), (y0, y1): (f64, f64), style: &Style) {
        let clip = svg.clip(self.left, self.top, self.width, self.height);
        let (px0, px1) = (self.sx(x0), self.sx(x1));
        let (py0, py1) = (self.sy(y0), self.sy(y1));
        svg.raw(&format!(
            r#"<rect x="{}" y="{}" width="{}" height="{}" {} clip-path="url(#{clip})"/>"#,
            c(px0.min(px1)),
            c(py0.min(py1)),
            c((px1 - px0).abs()),
            c((py1 - py0).abs()),
            style.stroke_attrs()
        ));
    }

    /// The style's marker at each point, without a line.
    pub fn markers(&self, svg: &mut Svg, points: &[(f64, f64)], style: &Style) {
        for &(x, y) in points {
            style.marker_at(svg, self.sx(x), self.sy(y));
        }
    }

    /// A legend box in a corner of the frame (`"ne"`, `"nw"`, `"se"`, `"sw"`), or halfway up
    /// one side (`"w"`, `"e"`).
    pub fn legend(&self, svg: &mut Svg, entries: &[(Style, String)], corner: &str) {
        let row = 20.0;
        let widest = entries
            .iter()
            .map(|(_, t)| t.chars().count())
            .max()
            .unwrap_or(0) as f64;
        let (bw, bh) = (46.0 + 7.3 * widest, 10.0 + row * entries.len() as f64);
        let x = if corner.ends_with('w') {
            self.left + 10.0
        } else {
            self.left + self.width - bw - 10.0
        };
        let y = if corner.starts_with('n') {
            self.top + 10.0
        } else if corner.starts_with('s') {
            self.top + self.height - bh - 10.0
        } else {
            self.top + (self.height - bh) / 2.0
        };
        svg.raw(&format!(
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="#ffffff" fill-opacity="0.9" stroke="#bbbbbb"/>"##,
            c(x),
            c(y),
            c(bw),
            c(bh)
        ));
        for (i, (style, text)) in entries.iter().enumerate() {
            let ly = y + 5.0 + row * (i as f64 + 0.5);
            legend_entry(svg, style, text, x + 8.0, 28.0, ly);
        }
    }
}

/// One legend entry at height `y`: a `length`-long stroke from `x` with its marker in the
/// middle, and the text 6 px after it.
fn legend_entry(svg: &mut Svg, style: &Style, text: &str, x: f64, length: f64, y: f64) {
    svg.raw(&format!(
        r#"<path d="M{},{} L{},{}" {}/>"#,
        c(x),
        c(y),
        c(x + length),
        c(y),
        style.stroke_attrs()
    ));
    style.marker_at(svg, x + length / 2.0, y);
    svg.text(x + length + 6.0, y + 4.5, 13.0, "start", text, None, None);
}

/// A legend laid out in one row, centred at (`cx`, `y`), without a box.
pub fn legend_row(svg: &mut Svg, entries: &[(Style, String)], cx: f64, y: f64) {
    let widths: Vec<f64> = entries
        .iter()
        .map(|(_, t)| 48.0 + 7.3 * t.chars().count() as f64 + 24.0)
        .collect();
    let total: f64 = widths.iter().sum::<f64>() - 24.0;
    let mut x = cx - total / 2.0;
    for ((style, text), w) in entries.iter().zip(&widths) {
        legend_entry(svg, style, text, x, 34.0, y);
        x += w;
    }
}

/// A vertical colour bar of [`diverging`] at (`x`, `y`), `w` × `h` pixels, from −`zlim` at the
/// bottom to `zlim` at the top, with ticks on its right and `title` above it. Its gradient's id
/// is `cbar`, so a document holds one bar.
pub fn colour_bar(svg: &mut Svg, x: f64, y: f64, w: f64, h: f64, zlim: f64, title: &str) {
    let mut stops = String::new();
    for i in 0..=20 {
        let f = i as f64 / 20.0;
        stops.push_str(&format!(
            "<stop offset=\"{f}\" stop-color=\"{}\"/>",
            diverging(1.0 - 2.0 * f)
        ));
    }
    svg.raw(&format!(
        "<defs><linearGradient id=\"cbar\" x1=\"0\" y1=\"0\" x2=\"0\" y2=\"1\">{stops}</linearGradient></defs>"
    ));
    svg.rect(x, y, w, h, "url(#cbar)", Some("#444444"));
    let bar = Axes {
        left: x,
        top: y,
        width: w,
        height: h,
        x: (0.0, 1.0),
        y: (-zlim, zlim),
    };
    let ticks = Ticks::nice(-zlim, zlim, 8);
    for &v in ticks
        .values
        .iter()
        .filter(|v| v.abs() <= zlim * (1.0 + 1e-9))
    {
        let ty = bar.sy(v);
        svg.line(x + w, ty, x + w + 5.0, ty, "#444444", 1.0);
        svg.text(
            x + w + 8.0,
            ty + 4.5,
            13.0,
            "start",
            &ticks.label(v),
            None,
            None,
        );
    }
    svg.text(
        x + w / 2.0,
        y - 12.0,
        15.0,
        "middle",
        title,
        None,
        Some("bold"),
    );
}

/// The diverging colour map (blue, white, red) at t ∈ [−1, 1], as `#rrggbb`.
pub fn diverging(t: f64) -> String {
    // ColorBrewer RdBu, 11 classes, blue (−1) to red (+1).
    const STOPS: [(u8, u8, u8); 11] = [
        (5, 48, 97),
        (33, 102, 172),
        (67, 147, 195),
        (146, 197, 222),
        (209, 229, 240),
        (247, 247, 247),
        (253, 219, 199),
        (244, 165, 130),
        (214, 96, 77),
        (178, 24, 43),
        (103, 0, 31),
    ];
    let u = ((t.clamp(-1.0, 1.0) + 1.0) / 2.0) * 10.0;
    let i = (u.floor() as usize).min(9);
    let f = u - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * f).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// The RGB of a `#rrggbb` colour.
pub fn rgb(hex: &str) -> [u8; 3] {
    let h = hex.trim_start_matches('#');
    let byte = |i: usize| u8::from_str_radix(h.get(i..i + 2).unwrap_or("00"), 16).unwrap_or(0);
    [byte(0), byte(2), byte(4)]
}

/// An uncompressed 8-bit RGB PNG (stored deflate blocks), `pixels` row-major from the top.
pub fn png(width: usize, height: usize, pixels: &[[u8; 3]]) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in bytes {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend_from_slice(data);
        out.extend_from_slice(&body);
        out.extend_from_slice(&crc32(&body).to_be_bytes());
    }
    let mut raw = Vec::with_capacity(height * (1 + 3 * width));
    for row in pixels.chunks(width).take(height) {
        raw.push(0); // filter: none
        for p in row {
            raw.extend_from_slice(p);
        }
    }
    let mut z = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = raw.chunks(65_535).collect();
    for (i, b) in blocks.iter().enumerate() {
        z.push(u8::from(i + 1 == blocks.len()));
        z.extend_from_slice(&(b.len() as u16).to_le_bytes());
        z.extend_from_slice(&(!(b.len() as u16)).to_le_bytes());
        z.extend_from_slice(b);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &x in &raw {
        a = (a + x as u32) % 65_521;
        b = (b + a) % 65_521;
    }
    z.extend_from_slice(&((b << 16) | a).to_be_bytes());
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(width as u32).to_be_bytes());
    ihdr.extend_from_slice(&(height as u32).to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"IDAT", &z);
    chunk(&mut out, b"IEND", &[]);
    out
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        s.push(A[(n >> 18) as usize & 63] as char);
        s.push(A[(n >> 12) as usize & 63] as char);
        s.push(if c.len() > 1 {
            A[(n >> 6) as usize & 63] as char
        } else {
            '='
        });
        s.push(if c.len() > 2 {
            A[n as usize & 63] as char
        } else {
            '='
        });
    }
    s
}
