//! The pieces every page is made of: the head (its style inline, its identity in meta tags the
//! index reads back), tables of text and numbers, links. Every text goes through [`esc`]; what
//! is already HTML says so by its type.

pub use crate::text::escape as esc;

/// The pages' style, inline (a page fetches nothing).
pub const STYLE: &str = include_str!("page.css");
/// The readout's script, inline.
pub const SCRIPT: &str = include_str!("readout.js");
/// What a page's generator meta tag says: a page without it is not ours and is never replaced.
pub const GENERATOR: &str = "tipoff report";
/// The meta tags the index reads back from a study's page.
pub const META_HEADLINE: &str = "tipoff-headline";
pub const META_WHAT: &str = "tipoff-what";
pub const META_THUMB: &str = "tipoff-thumbnail";

/// The document's start, up to and including `<body>`: title, description, further meta tags.
pub fn head(title: &str, description: &str, meta: &[(&str, &str)]) -> String {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n",
    );
    h += &format!("<meta name=\"generator\" content=\"{GENERATOR}\">\n");
    h += &format!(
        "<meta name=\"description\" content=\"{}\">\n",
        esc(description)
    );
    for (name, content) in meta {
        h += &format!("<meta name=\"{name}\" content=\"{}\">\n", esc(content));
    }
    // No favicon request: a page served over HTTP would log a 404 for it.
    h += "<link rel=\"icon\" href=\"data:,\">\n";
    h += &format!(
        "<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n",
        esc(title)
    );
    h
}

/// The document's end: the footer and the readout's script.
pub fn tail(footer: &str) -> String {
    format!("<footer>{footer}</footer>\n<script>\n{SCRIPT}</script>\n</body>\n</html>\n")
}

/// A table cell: its HTML and its class ("num" for a number, set right in tabular figures).
#[derive(Debug, Clone)]
pub struct Cell {
    html: String,
    class: &'static str,
}

impl Cell {
    /// Text, escaped.
    pub fn text(t: &str) -> Self {
        Cell {
            html: esc(t),
            class: "",
        }
    }
    /// A number, as text.
    pub fn num(t: &str) -> Self {
        Cell {
            html: esc(t),
            class: "num",
        }
    }
    /// HTML already made.
    pub fn html(h: String) -> Self {
        Cell { html: h, class: "" }
    }
    /// The cell with a class of its own (a CSS rule's).
    pub fn class(self, class: &'static str) -> Self {
        Cell { class, ..self }
    }
}

/// A table with a header row; rows marked `true` are emphasised (the best design).
pub fn table(head: &[Cell], rows: &[(bool, Vec<Cell>)]) -> String {
    table_of("", head, rows)
}

/// [`table`], the table of a class of its own.
pub fn table_of(class: &str, head: &[Cell], rows: &[(bool, Vec<Cell>)]) -> String {
    let cell = |tag: &str, c: &Cell| match c.class {
        "" => format!("<{tag}>{}</{tag}>", c.html),
        class => format!("<{tag} class=\"{class}\">{}</{tag}>", c.html),
    };
    let mut t = match class {
        "" => String::from("<div class=\"scroll\"><table>\n<thead><tr>"),
        c => format!("<div class=\"scroll\"><table class=\"{c}\">\n<thead><tr>"),
    };
    t += &head.iter().map(|c| cell("th", c)).collect::<String>();
    t += "</tr></thead>\n<tbody>\n";
    for (best, row) in rows {
        t += if *best { "<tr class=\"best\">" } else { "<tr>" };
        t += &row.iter().map(|c| cell("td", c)).collect::<String>();
        t += "</tr>\n";
    }
    t + "</tbody></table></div>\n"
}

/// A link to `href` (relative) reading `text`.
pub fn link(href: &str, text: &str) -> String {
    format!("<a href=\"{}\">{}</a>", esc(href), esc(text))
}

/// The content of meta tag `name` in a page we wrote, unescaped; None for a page that is not
/// ours or has no such tag.
pub fn read_meta(page: &str, name: &str) -> Option<String> {
    if !is_ours(page) {
        return None;
    }
    let key = format!("<meta name=\"{name}\" content=\"");
    let start = page.find(&key)? + key.len();
    let end = start + page[start..].find('"')?;
    Some(unescape(&page[start..end]))
}

/// Whether `page` is one this module wrote.
pub fn is_ours(page: &str) -> bool {
    page.contains(&format!(
        "<meta name=\"generator\" content=\"{GENERATOR}\">"
    ))
}

/// The inverse of [`esc`].
fn unescape(t: &str) -> String {
    t.replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meta_tags_read_back_what_was_written() {
        let text = "least \"p99\" <0.2> & more";
        let page = head("t", "d", &[(META_HEADLINE, text)]) + &tail("");
        assert_eq!(read_meta(&page, META_HEADLINE).as_deref(), Some(text));
        assert_eq!(read_meta(&page, META_WHAT), None);
        // A page someone else wrote is never read as ours.
        let theirs = page.replace(GENERATOR, "someone");
        assert_eq!(read_meta(&theirs, META_HEADLINE), None);
    }

    #[test]
    fn tables_escape_text_and_set_numbers_right() {
        let t = table(
            &[Cell::text("a<b"), Cell::num("v")],
            &[(true, vec![Cell::text("x"), Cell::num("0.1534")])],
        );
        assert!(t.contains("<th>a&lt;b</th><th class=\"num\">v</th>"));
        assert!(t.contains("<tr class=\"best\"><td>x</td><td class=\"num\">0.1534</td></tr>"));
    }
}
