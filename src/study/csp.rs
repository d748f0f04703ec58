//! Whether the study page may reach a protocol's collectors: the page's
//! Content-Security-Policy `connect-src` (CSP Level 3 source lists, the subset the build
//! writes: `'self'`, `'none'`, `*`, `scheme:`, exact origins and `*.host` wildcards) against
//! each POST sink's and the assign server's origin. `owah protocol check --site dist` and
//! the page at consent (through the wasm facade) ask the same question, so a collector the
//! browser would block is named before any trial is played, never an endless "Saving…".

use super::protocol::{Protocol, Sink};

/// The sources of `connect-src` in a policy, or of `default-src` when it has none; `None`
/// when neither is given (anything may be fetched).
pub fn connect_sources(policy: &str) -> Option<Vec<String>> {
    let directive = |name: &str| {
        policy.split(';').map(str::trim).find_map(|d| {
            let mut parts = d.split_ascii_whitespace();
            parts.next().filter(|n| n.eq_ignore_ascii_case(name)).map(|_| parts.map(str::to_string).collect::<Vec<_>>())
        })
    };
    directive("connect-src").or_else(|| directive("default-src"))
}

/// `scheme://host[:port]` of an absolute http(s) URL, lower-cased, the default port left out.
pub fn origin(url: &str) -> Option<String> {
    let (scheme, rest) = url.split_once("://")?;
    let scheme = scheme.to_ascii_lowercase();
    if scheme != "http" && scheme != "https" {
        return None;
    }
    let host_port = rest.split(['/', '?', '#']).next()?.rsplit('@').next()?.to_ascii_lowercase();
    if host_port.is_empty() {
        return None;
    }
    let default = if scheme == "https" { ":443" } else { ":80" };
    Some(format!("{scheme}://{}", host_port.strip_suffix(default).unwrap_or(&host_port)))
}

/// Whether `target` (an origin) may be fetched from a page at `page` under `sources`.
pub fn allows(sources: &[String], page: &str, target: &str) -> bool {
    let scheme = target.split("://").next().unwrap_or("");
    sources.iter().any(|s| {
        let s = s.to_ascii_lowercase();
        match s.as_str() {
            "'self'" => target == page,
            "'none'" => false,
            "*" => scheme == "http" || scheme == "https",
            _ if s.ends_with(':') && !s.contains('/') => scheme == s.trim_end_matches(':'),
            _ => match (origin(&s), s.split_once("://*.")) {
                (_, Some((sch, host))) => {
                    let t = target.strip_prefix(&format!("{sch}://")).unwrap_or("");
                    t.ends_with(&format!(".{host}"))
                }
                (Some(o), None) => o == target,
                (None, None) => false,
            },
        }
    })
}

impl Protocol {
    /// The collectors the page talks to: each POST sink and the assign server, with the
    /// field that names it and its origin (a path is the page's own origin).
    pub fn collector_origins(&self, page: &str) -> Vec<(String, String)> {
        let at = |url: &str| if url.starts_with('/') { Some(page.to_string()) } else { origin(url) };
        let mut out: Vec<(String, String)> = self
            .sinks
            .iter()
            .enumerate()
            .filter_map(|(i, s)| match s {
                Sink::Post { url } => at(url).map(|o| (format!("sinks[{i}].url"), o)),
                _ => None,
            })
            .collect();
        if let Some(a) = &self.assign {
            out.extend(at(&a.url).map(|o| ("assign.url".to_string(), o)));
        }
        out
    }

    /// Every collector the page at `page` under `policy` could not reach, each as
    /// "FIELD: ORIGIN is not in the page's connect-src (SOURCES)"; empty when all can.
    pub fn blocked_collectors(&self, policy: &str, page: &str) -> Vec<String> {
        let Some(sources) = connect_sources(policy) else { return Vec::new() };
        self.collector_origins(page)
            .into_iter()
            .filter(|(_, o)| !allows(&sources, page, o))
            .map(|(f, o)| format!("{f}: {o} is not in the page's connect-src ({})", sources.join(" ")))
            .collect()
    }
}

/// The policy of a page's `<meta http-equiv="Content-Security-Policy" content="…">`.
pub fn meta_policy(html: &str) -> Option<String> {
    let lower = html.to_ascii_lowercase();
    let at = lower.find("http-equiv=\"content-security-policy\"")?;
    let tag_start = lower[..at].rfind('<')?;
    let tag = &html[tag_start..tag_start + html[tag_start..].find('>')?];
    let c = tag.to_ascii_lowercase().find("content=\"")? + "content=\"".len();
    let end = tag[c..].find('"')?;
    Some(tag[c..c + end].replace("&#39;", "'").replace("&quot;", "\""))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAGE: &str = "https://study.lab.org";

    fn srcs(s: &str) -> Vec<String> {
        connect_sources(s).unwrap()
    }

    #[test]
    fn origins_by_hand() {
        assert_eq!(origin("https://Collect.Lab.org:443/rows?x=1").as_deref(), Some("https://collect.lab.org"));
        assert_eq!(origin("http://127.0.0.1:9000/collect").as_deref(), Some("http://127.0.0.1:9000"));
        assert_eq!(origin("http://a.org:80").as_deref(), Some("http://a.org"));
        assert_eq!(origin("https://u:p@a.org/x").as_deref(), Some("https://a.org"));
        assert_eq!(origin("/collect"), None);
        assert_eq!(origin("ftp://a.org"), None);
    }

    #[test]
    fn connect_src_then_default_src() {
        assert_eq!(srcs("default-src 'self'; connect-src 'self' https://c.org"), vec!["'self'", "https://c.org"]);
        assert_eq!(srcs("default-src 'self'; script-src 'self'"), vec!["'self'"]);
        assert_eq!(connect_sources("script-src 'self'"), None);
    }

    #[test]
    fn what_a_source_list_allows() {
        let s = srcs("connect-src 'self' https://c.org http://127.0.0.1:9000 https://*.prolific.example");
        assert!(allows(&s, PAGE, PAGE));
        assert!(allows(&s, PAGE, "https://c.org"));
        assert!(!allows(&s, PAGE, "http://c.org"), "the scheme is part of the origin");
        assert!(!allows(&s, PAGE, "https://c.org.evil.net"));
        assert!(allows(&s, PAGE, "http://127.0.0.1:9000"));
        assert!(!allows(&s, PAGE, "http://127.0.0.1:9001"), "the port too");
        assert!(allows(&s, PAGE, "https://a.prolific.example"));
        assert!(!allows(&s, PAGE, "https://prolific.example"), "*.host needs a subdomain");
        assert!(allows(&srcs("connect-src https:"), PAGE, "https://any.org"));
        assert!(!allows(&srcs("connect-src https:"), PAGE, "http://any.org"));
        assert!(allows(&srcs("connect-src *"), PAGE, "http://any.org"));
        assert!(!allows(&srcs("connect-src 'none'"), PAGE, PAGE));
    }

    #[test]
    fn the_protocol_names_each_blocked_collector() {
        let mut v: serde_json::Value = serde_json::from_str(include_str!("../../examples/protocols/pilot.json")).unwrap();
        v["sinks"] = serde_json::json!([{"kind": "download"}, {"kind": "post", "url": "/collect"}, {"kind": "post", "url": "https://c.org/rows"}]);
        v["assign"] = serde_json::json!({"url": "https://a.org/assign"});
        let p = Protocol::parse(&v.to_string()).unwrap();
        assert_eq!(
            p.collector_origins(PAGE),
            vec![("sinks[1].url".to_string(), PAGE.to_string()), ("sinks[2].url".into(), "https://c.org".into()), ("assign.url".into(), "https://a.org".into())]
        );
        let b = p.blocked_collectors("default-src 'self'; connect-src 'self' https://c.org", PAGE);
        assert_eq!(b, vec!["assign.url: https://a.org is not in the page's connect-src ('self' https://c.org)"]);
        assert!(p.blocked_collectors("connect-src 'self' https://c.org https://a.org", PAGE).is_empty());
    }

    #[test]
    fn the_policy_of_a_built_page() {
        let html = r#"<head><meta charset="utf-8"><meta http-equiv="Content-Security-Policy" content="default-src 'self'; connect-src 'self' https://c.org"></head>"#;
        assert_eq!(meta_policy(html).as_deref(), Some("default-src 'self'; connect-src 'self' https://c.org"));
        assert_eq!(meta_policy("<head></head>"), None);
    }
}
