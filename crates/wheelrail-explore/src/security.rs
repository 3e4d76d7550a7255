//! The checks every request passes before it is routed (docs/explorer.md, "Security"):
//! an exact loopback Host (DNS rebinding), a same-origin `Origin` and `Sec-Fetch-Site`
//! (cross-site requests from other pages, other ports included), and the session token,
//! compared in constant time.

use crate::http::Request;

/// The host names accepted in the Host header, compared exactly (case-insensitively, as
/// host names are): never a prefix or substring match, which let
/// `dashboard.corp.attacker.com` through Bokeh's check (CVE-2026-21883).
pub const LOOPBACK_NAMES: [&str; 3] = ["127.0.0.1", "localhost", "[::1]"];

/// Whether a Host header names this machine's loopback: its name, with any `:port`
/// removed (the port is ignored, so that `ssh -L 8080:localhost:PORT` works), must be one
/// of [`LOOPBACK_NAMES`].
///
/// ```
/// use wheelrail_explore::security::host_allowed;
/// assert!(host_allowed("127.0.0.1:8080") && host_allowed("localhost") && host_allowed("[::1]:1"));
/// assert!(!host_allowed("localhost.evil.example") && !host_allowed("127.0.0.1.nip.io:80"));
/// ```
pub fn host_allowed(host: &str) -> bool {
    let name = match host.rfind(':') {
        // `[::1]` has colons inside brackets: a port follows only the closing one.
        Some(i) if !host.ends_with(']') => {
            let port = &host[i + 1..];
            if port.is_empty() || !port.bytes().all(|b| b.is_ascii_digit()) {
                return false;
            }
            &host[..i]
        }
        _ => host,
    };
    LOOPBACK_NAMES.iter().any(|n| n.eq_ignore_ascii_case(name))
}

/// Whether an `Origin` header, when present, is this server's own origin `http://` + Host.
pub fn origin_allowed(origin: Option<&str>, host: &str) -> bool {
    match origin {
        None => true,
        Some(o) => o.len() == 7 + host.len() && o.starts_with("http://") && o[7..] == *host,
    }
}

/// Whether a `Sec-Fetch-Site` header, when present, says `same-origin` or `none` (typed
/// into the address bar). `same-site` is refused: another port of 127.0.0.1 is the same
/// site, and the SameSite cookie alone does not stop its requests.
pub fn fetch_site_allowed(value: Option<&str>) -> bool {
    matches!(value, None | Some("same-origin") | Some("none"))
}

/// Byte-wise equality in time that depends only on the lengths (the token's length is
/// public: 64 hex digits).
pub fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// The session token: 32 random bytes, shown as 64 lower-case hex digits.
#[derive(Clone)]
pub struct Token {
    hex: String,
}

impl std::fmt::Debug for Token {
    /// Never prints the token itself, so that it cannot reach a log.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Token(…)")
    }
}

impl Token {
    /// A fresh token from the operating system's random source.
    pub fn random() -> Result<Token, getrandom::Error> {
        let mut bytes = [0u8; 32];
        getrandom::fill(&mut bytes)?;
        Ok(Token::from_bytes(bytes))
    }

    /// The token of given bytes (tests).
    pub fn from_bytes(bytes: [u8; 32]) -> Token {
        Token {
            hex: bytes.iter().map(|b| format!("{b:02x}")).collect(),
        }
    }

    /// The 64 hex digits.
    pub fn hex(&self) -> &str {
        &self.hex
    }

    /// Whether `candidate` is this token (constant time).
    pub fn matches(&self, candidate: &str) -> bool {
        constant_time_eq(self.hex.as_bytes(), candidate.as_bytes())
    }
}

/// The value of cookie `name` in a `Cookie` header.
pub fn cookie<'a>(header: &'a str, name: &str) -> Option<&'a str> {
    header.split(';').find_map(|part| {
        let (k, v) = part.trim().split_once('=')?;
        (k == name).then_some(v)
    })
}

/// The value of `key` in a query string (no percent-decoding: the token is hex).
pub fn query_value<'a>(query: &'a str, key: &str) -> Option<&'a str> {
    query.split('&').find_map(|part| {
        let (k, v) = part.split_once('=')?;
        (k == key).then_some(v)
    })
}

/// Why a request was refused with 403 (the sentence of the JSON error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// Host missing or not loopback.
    Host,
    /// Origin present and not this server's.
    Origin,
    /// Sec-Fetch-Site present and not same-origin or none.
    FetchSite,
    /// No valid token in the cookie or the Authorization header.
    Token,
}

impl Refusal {
    /// The sentence of the error.
    pub fn message(self) -> &'static str {
        match self {
            Refusal::Host => "the Host header must name 127.0.0.1, localhost or [::1]",
            Refusal::Origin => "cross-origin requests are refused",
            Refusal::FetchSite => "cross-site requests are refused (Sec-Fetch-Site)",
            Refusal::Token => {
                "missing or wrong token: open the URL with ?token= that the command printed"
            }
        }
    }
}

/// The origin checks of every request, before the token: Host, Origin, Sec-Fetch-Site.
pub fn check_origin(req: &Request) -> Result<(), Refusal> {
    let host = req.header("host").ok_or(Refusal::Host)?;
    if !host_allowed(host) {
        return Err(Refusal::Host);
    }
    if !origin_allowed(req.header("origin"), host) {
        return Err(Refusal::Origin);
    }
    if !fetch_site_allowed(req.header("sec-fetch-site")) {
        return Err(Refusal::FetchSite);
    }
    Ok(())
}

/// Whether the request carries the token in the cookie `cookie_name` or in an
/// `Authorization: token …` header.
pub fn has_token(req: &Request, token: &Token, cookie_name: &str) -> bool {
    let from_cookie = req
        .headers
        .iter()
        .filter(|(n, _)| n == "cookie")
        .filter_map(|(_, v)| cookie(v, cookie_name))
        .any(|v| token.matches(v));
    let from_header = req
        .header("authorization")
        .and_then(|v| v.strip_prefix("token "))
        .is_some_and(|v| token.matches(v.trim()));
    from_cookie || from_header
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn host_check_is_exact() {
        for ok in [
            "127.0.0.1",
            "127.0.0.1:1",
            "localhost:65535",
            "LOCALHOST",
            "[::1]",
            "[::1]:8080",
        ] {
            assert!(host_allowed(ok), "{ok}");
        }
        for bad in [
            "",
            "evil.example",
            "localhost.evil.example",
            "127.0.0.1.evil.example",
            "localhost:",
            "localhost:80x",
            "127.0.0.2",
            "[::2]",
            "::1",
            "xlocalhost",
            "localhos",
            "[::1]x",
        ] {
            assert!(!host_allowed(bad), "{bad}");
        }
    }

    #[test]
    fn origin_and_fetch_site() {
        assert!(origin_allowed(None, "localhost:1"));
        assert!(origin_allowed(Some("http://localhost:1"), "localhost:1"));
        assert!(!origin_allowed(Some("http://localhost:2"), "localhost:1"));
        assert!(!origin_allowed(Some("https://localhost:1"), "localhost:1"));
        assert!(!origin_allowed(
            Some("http://localhost:1.evil"),
            "localhost:1"
        ));
        assert!(!origin_allowed(Some("null"), "localhost:1"));
        assert!(fetch_site_allowed(None));
        assert!(fetch_site_allowed(Some("same-origin")) && fetch_site_allowed(Some("none")));
        assert!(!fetch_site_allowed(Some("same-site")) && !fetch_site_allowed(Some("cross-site")));
    }

    #[test]
    fn token_compare_and_parse() {
        let t = Token::from_bytes([0xab; 32]);
        assert_eq!(t.hex().len(), 64);
        assert!(t.matches(&"ab".repeat(32)));
        assert!(!t.matches(&"ab".repeat(31)));
        assert!(!t.matches(&format!("{}ac", "ab".repeat(31))));
        assert!(!format!("{t:?}").contains("abab"));
        assert_eq!(cookie("a=1; wr_token_5=xyz", "wr_token_5"), Some("xyz"));
        assert_eq!(cookie("wr_token_55=xyz", "wr_token_5"), None);
        assert_eq!(query_value("x=1&token=ff", "token"), Some("ff"));
        let r1 = Token::random().unwrap();
        let r2 = Token::random().unwrap();
        assert!(!r1.matches(r2.hex()));
    }
}
