//! A small, safe Markdown subset for consent, instructions and debrief texts: every
//! character of the source is HTML-escaped first, so no tag, attribute or script of the
//! file can reach the page; only the markup below is produced. Headings (`#`, `##`,
//! `###`), paragraphs (blank-line separated), `- ` / `* ` lists, `**bold**`, `*italic*`,
//! `[text](https://…)` links (http and https only; they open in a new tab with
//! `rel="noopener noreferrer"`, so the study page stays; any other link stays text).
//! Raw HTML in the file is shown as text (that is the sanitising). Protocols written in
//! HTML instead go through [`sanitize_html`]: a whitelist of bare tags, everything else text.

/// Escapes `& < > " '`.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// Links, then emphasis, on already-escaped text.
fn inline(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some((before, text, href, after)) = link(rest) {
        out.push_str(&emphasis(before));
        out.push_str(&format!("<a href=\"{href}\" target=\"_blank\" rel=\"noopener noreferrer\">{}</a>", emphasis(text)));
        rest = after;
    }
    out.push_str(&emphasis(rest));
    out
}

/// The first `[text](url)` with an http(s) URL: (before, text, url, after). The text is
/// escaped already, so the URL holds no `"` or `<` (they are `&quot;`, `&lt;`).
fn link(s: &str) -> Option<(&str, &str, &str, &str)> {
    let mut from = 0;
    while let Some(i) = s[from..].find('[').map(|i| i + from) {
        let j = s[i..].find("](").map(|j| j + i)?;
        let text = &s[i + 1..j];
        let k = s[j + 2..].find(')').map(|k| k + j + 2)?;
        let href = &s[j + 2..k];
        let web = href.starts_with("https://") || href.starts_with("http://");
        if web && !text.is_empty() && !text.contains('[') && !href.contains(char::is_whitespace) && href.len() > 8 {
            return Some((&s[..i], text, href, &s[k + 1..]));
        }
        from = i + 1;
    }
    None
}

/// `**x**` → `<strong>x</strong>`, `*x*` → `<em>x</em>`.
fn emphasis(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(i) = rest.find('*') {
        out.push_str(&rest[..i]);
        let after = &rest[i..];
        let (mark, tag) = if after.starts_with("**") { ("**", "strong") } else { ("*", "em") };
        let body = &after[mark.len()..];
        match body.find(mark) {
            Some(j) if j > 0 => {
                out.push_str(&format!("<{tag}>{}</{tag}>", &body[..j]));
                rest = &body[j + mark.len()..];
            }
            _ => {
                out.push_str(mark);
                rest = body;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Renders the subset to HTML (see the module comment).
pub fn to_html(src: &str) -> String {
    let mut html = String::new();
    let mut para: Vec<String> = Vec::new();
    let mut list: Vec<String> = Vec::new();
    let flush = |html: &mut String, para: &mut Vec<String>, list: &mut Vec<String>| {
        if !para.is_empty() {
            html.push_str(&format!("<p>{}</p>\n", inline(&para.join(" "))));
            para.clear();
        }
        if !list.is_empty() {
            html.push_str("<ul>");
            for li in list.iter() {
                html.push_str(&format!("<li>{}</li>", inline(li)));
            }
            html.push_str("</ul>\n");
            list.clear();
        }
    };
    for raw in src.lines() {
        let line = escape(raw.trim());
        if line.is_empty() {
            flush(&mut html, &mut para, &mut list);
        } else if let Some((level, text)) = heading(&line) {
            flush(&mut html, &mut para, &mut list);
            html.push_str(&format!("<h{level}>{}</h{level}>\n", inline(text)));
        } else if let Some(item) = line.strip_prefix("- ").or_else(|| line.strip_prefix("* ")) {
            if !para.is_empty() {
                let mut none = Vec::new();
                flush(&mut html, &mut para, &mut none);
            }
            list.push(item.to_string());
        } else {
            if !list.is_empty() {
                let mut none = Vec::new();
                flush(&mut html, &mut none, &mut list);
            }
            para.push(line);
        }
    }
    flush(&mut html, &mut para, &mut list);
    html
}

fn heading(line: &str) -> Option<(usize, &str)> {
    let n = line.chars().take_while(|c| *c == '#').count();
    (1..=3).contains(&n).then(|| line[n..].strip_prefix(' ')).flatten().map(|t| (n + 1, t))
}

/// Tags kept by [`sanitize_html`], always without attributes.
const TAGS: [&str; 14] = ["p", "h1", "h2", "h3", "ul", "ol", "li", "strong", "em", "b", "i", "br", "hr", "blockquote"];

/// HTML reduced to a whitelist: `<p>`, headings, lists, emphasis, `<br>`, `<hr>`,
/// `<blockquote>` — each kept only as a bare tag (any attribute makes it text), every
/// other `<` escaped, character references (`&amp;`, `&#233;`) kept, other `&` escaped.
/// No script, style, link, image or event handler can survive.
pub fn sanitize_html(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let mut rest = src;
    while let Some(c) = rest.chars().next() {
        if c == '<' {
            if let Some((tag, len)) = bare_tag(rest) {
                out.push_str(&tag);
                rest = &rest[len..];
                continue;
            }
            out.push_str("&lt;");
        } else if c == '&' {
            let entity = rest[1..].find(';').filter(|&j| j > 0 && j <= 10).map(|j| &rest[1..1 + j]);
            let ok = entity.is_some_and(|e| e.chars().all(|c| c.is_ascii_alphanumeric()) || (e.starts_with('#') && e[1..].chars().all(|c| c.is_ascii_digit()) && e.len() > 1));
            out.push_str(if ok { "&" } else { "&amp;" });
        } else {
            match c {
                '>' => out.push_str("&gt;"),
                '"' => out.push_str("&quot;"),
                '\'' => out.push_str("&#39;"),
                c => out.push(c),
            }
        }
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// `<p>`, `</p>`, `<br/>` … at the start of `s`: the normalised tag and its length.
fn bare_tag(s: &str) -> Option<(String, usize)> {
    let end = s.find('>')?;
    let inner = s[1..end].trim();
    let (close, name) = match inner.strip_prefix('/') {
        Some(n) => (true, n.trim()),
        None => (false, inner.trim_end_matches('/').trim()),
    };
    let name = name.to_ascii_lowercase();
    TAGS.contains(&name.as_str()).then(|| (if close { format!("</{name}>") } else { format!("<{name}>") }, end + 1))
}

/// A protocol text in its format.
pub fn render(text: &str, html: bool) -> String {
    if html {
        sanitize_html(text)
    } else {
        to_html(text)
    }
}

#[cfg(test)]
mod tests {
    use super::{sanitize_html, to_html};

    #[test]
    fn html_keeps_only_bare_whitelisted_tags() {
        assert_eq!(sanitize_html("<h2>Consent</h2><P>You <b>may</b> stop.<BR/></P>"), "<h2>Consent</h2><p>You <b>may</b> stop.<br></p>");
        assert_eq!(sanitize_html("<script>alert(1)</script>"), "&lt;script&gt;alert(1)&lt;/script&gt;");
        assert_eq!(sanitize_html("<p onclick=\"x()\">a</p>"), "&lt;p onclick=&quot;x()&quot;&gt;a</p>");
        assert_eq!(sanitize_html("<img src=x onerror=y><a href=\"javascript:z\">l</a>"), "&lt;img src=x onerror=y&gt;&lt;a href=&quot;javascript:z&quot;&gt;l&lt;/a&gt;");
        assert_eq!(sanitize_html("Fish &amp; chips &#233; & more &bogus stuff"), "Fish &amp; chips &#233; &amp; more &amp;bogus stuff");
        assert_eq!(sanitize_html("a < b"), "a &lt; b");
    }

    #[test]
    fn html_in_the_source_is_text_not_markup() {
        let h = to_html("Hi <script>alert(1)</script> <img src=x onerror=\"y\">");
        assert_eq!(h, "<p>Hi &lt;script&gt;alert(1)&lt;/script&gt; &lt;img src=x onerror=&quot;y&quot;&gt;</p>\n");
    }

    #[test]
    fn headings_lists_emphasis_and_paragraphs() {
        let h = to_html("# Consent\n\nYou **may** stop *at any time*.\nReally.\n\n- one\n- two\n\nEnd");
        assert_eq!(h, "<h2>Consent</h2>\n<p>You <strong>may</strong> stop <em>at any time</em>. Really.</p>\n<ul><li>one</li><li>two</li></ul>\n<p>End</p>\n");
    }

    #[test]
    fn links_are_links_for_the_web_only() {
        assert_eq!(
            to_html("Go [back to **Prolific**](https://app.prolific.com/x?a=1&b=2) now."),
            "<p>Go <a href=\"https://app.prolific.com/x?a=1&amp;b=2\" target=\"_blank\" rel=\"noopener noreferrer\">back to <strong>Prolific</strong></a> now.</p>\n"
        );
        // Not the web: text, as written.
        assert_eq!(to_html("[x](javascript:alert(1))"), "<p>[x](javascript:alert(1))</p>\n");
        assert_eq!(to_html("[x](data:text/html,hi)"), "<p>[x](data:text/html,hi)</p>\n");
        // A quote cannot close the attribute: it was escaped first.
        assert_eq!(
            to_html("[x](https://a.org/\"onmouseover=\"y)"),
            "<p><a href=\"https://a.org/&quot;onmouseover=&quot;y\" target=\"_blank\" rel=\"noopener noreferrer\">x</a></p>\n"
        );
        // Two links, and a bracket that is no link before them.
        assert_eq!(
            to_html("[a] [b](https://b.org) [c](http://c.org)"),
            "<p>[a] <a href=\"https://b.org\" target=\"_blank\" rel=\"noopener noreferrer\">b</a> <a href=\"http://c.org\" target=\"_blank\" rel=\"noopener noreferrer\">c</a></p>\n"
        );
    }

    #[test]
    fn a_lone_star_stays_a_star() {
        assert_eq!(to_html("5 * 3"), "<p>5 * 3</p>\n");
    }
}
