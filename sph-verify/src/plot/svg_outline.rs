//! The structure of a rendered plot as text, for snapshot tests: the canvas size and every
//! text element in drawing order (title, tick labels, axis titles, legend entries) with its
//! font size and rotation — what a reader sees, without the SVG bytes.

/// The outline of `svg`: `canvas W × H`, then one line per text, `"text" size S[, rotated]`.
pub(crate) fn svg_outline(svg: &str) -> String {
    let mut lines = vec![format!(
        "canvas {} × {}",
        attribute(svg, "width").unwrap_or("?"),
        attribute(svg, "height").unwrap_or("?")
    )];
    for (tag, content) in texts(svg) {
        let size: f64 = attribute(tag, "font-size")
            .and_then(|size| size.parse().ok())
            .unwrap_or(f64::NAN);
        let rotated = if attribute(tag, "transform").is_some() {
            ", rotated"
        } else {
            ""
        };
        lines.push(format!("\"{content}\" size {size:.1}{rotated}"));
    }
    lines.join("\n")
}

/// Every `<text …>content</text>` of `svg`: (the opening tag, the unescaped content).
pub(crate) fn texts(svg: &str) -> Vec<(&str, String)> {
    let mut found = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let after = &rest[start..];
        let Some(open_end) = after.find('>') else {
            break;
        };
        let Some(close) = after.find("</text>") else {
            break;
        };
        let content = after[open_end + 1..close]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .replace("&amp;", "&");
        found.push((&after[..open_end], content.trim().to_string()));
        rest = &after[close + "</text>".len()..];
    }
    found
}

/// The smallest font size of any text in `svg`, in SVG px.
pub(crate) fn smallest_font(svg: &str) -> f64 {
    texts(svg)
        .iter()
        .filter_map(|(tag, _)| attribute(tag, "font-size")?.parse::<f64>().ok())
        .fold(f64::INFINITY, f64::min)
}

/// The value of the first `name="…"` in `tag`.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    let end = tag[start..].find('"')?;
    Some(&tag[start..start + end])
}

/// Printed at 85 mm wide, the smallest text of `svg` (`width` px wide), in points.
pub(crate) fn smallest_font_at_one_column_in_points(svg: &str, width: u32) -> f64 {
    const COLUMN_MILLIMETRES: f64 = 85.0;
    const MILLIMETRES_PER_POINT: f64 = 25.4 / 72.0;
    smallest_font(svg) * COLUMN_MILLIMETRES / f64::from(width) / MILLIMETRES_PER_POINT
}
