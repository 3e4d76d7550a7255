//! The HTTP/1.1 subset the explorer speaks: one request per connection, its head parsed by
//! `httparse`, a body by `Content-Length` only, and responses that always close.
//!
//! The limits are the security model's (docs/explorer.md): a head of at most
//! [`MAX_HEAD`] bytes and [`MAX_HEADERS`] headers, a body of at most [`MAX_BODY`] bytes, and
//! any request `Transfer-Encoding` refused, which removes request smuggling as a class.

use std::io::{Read, Write};

/// The largest request head (request line and headers), in bytes.
pub const MAX_HEAD: usize = 8 * 1024;
/// The most headers a request may have.
pub const MAX_HEADERS: usize = 64;
/// The largest request body, in bytes.
pub const MAX_BODY: usize = 64 * 1024;

/// The two methods the explorer answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// GET: assets, the page, the event stream; never starts work.
    Get,
    /// POST with a JSON body: every command.
    Post,
}

/// A parsed request.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// The method.
    pub method: Method,
    /// The path, without the query.
    pub path: String,
    /// The query string after `?`, if any.
    pub query: Option<String>,
    /// The headers, names in lower case, values as sent (visible ASCII).
    pub headers: Vec<(String, String)>,
    /// The body (empty for GET).
    pub body: Vec<u8>,
}

impl Request {
    /// The value of the one header `name` (lower case), if present.
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// Why a request was refused before routing, with the status it gets.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HttpError {
    /// Not HTTP/1.x, a bad header, a duplicated Host or Content-Length, a body cut short: 400.
    Malformed(String),
    /// A `Transfer-Encoding` header, whatever its value: 400.
    TransferEncoding,
    /// The head exceeds [`MAX_HEAD`] or [`MAX_HEADERS`]: 431.
    HeadTooLarge,
    /// The body exceeds [`MAX_BODY`]: 413.
    BodyTooLarge(u64),
    /// Not GET or POST: 405.
    MethodNotAllowed,
    /// The connection closed or timed out before a whole head arrived (no answer is sent).
    Closed,
}

impl HttpError {
    /// The status code of the answer.
    pub fn status(&self) -> u16 {
        match self {
            HttpError::Malformed(_) | HttpError::TransferEncoding => 400,
            HttpError::HeadTooLarge => 431,
            HttpError::BodyTooLarge(_) => 413,
            HttpError::MethodNotAllowed => 405,
            HttpError::Closed => 400,
        }
    }

    /// A sentence for the JSON error body (never the request's own bytes).
    pub fn message(&self) -> String {
        match self {
            HttpError::Malformed(why) => format!("malformed request: {why}"),
            HttpError::TransferEncoding => {
                "Transfer-Encoding is not accepted; send the body with Content-Length".into()
            }
            HttpError::HeadTooLarge => format!(
                "request head too large: at most {MAX_HEAD} bytes and {MAX_HEADERS} headers"
            ),
            HttpError::BodyTooLarge(n) => {
                format!("request body of {n} bytes is too large: at most {MAX_BODY} bytes")
            }
            HttpError::MethodNotAllowed => "only GET and POST are answered".into(),
            HttpError::Closed => "connection closed before the request was complete".into(),
        }
    }
}

/// A parsed head: the request without its body, and the head's length in bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Head {
    /// The request, with an empty body.
    pub request: Request,
    /// Bytes of `buf` the head took.
    pub len: usize,
    /// The declared body length.
    pub content_length: u64,
}

/// Parses a request head from the start of `buf`: `Ok(None)` when more bytes are needed.
/// Checks everything that does not need the body: the method, the header limits, the
/// refusal of `Transfer-Encoding`, one Host and one Content-Length at most, and the body's
/// declared size.
///
/// ```
/// use wheelrail_explore::http::{parse_head, HttpError};
/// let head = parse_head(b"GET /x?a=1 HTTP/1.1\r\nHost: localhost\r\n\r\n").unwrap().unwrap();
/// assert_eq!((head.request.path.as_str(), head.request.query.as_deref()), ("/x", Some("a=1")));
/// let te = b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n";
/// assert_eq!(parse_head(te), Err(HttpError::TransferEncoding));
/// assert_eq!(parse_head(b"GET / HT"), Ok(None));
/// ```
pub fn parse_head(buf: &[u8]) -> Result<Option<Head>, HttpError> {
    let mut slots = [httparse::EMPTY_HEADER; MAX_HEADERS];
    let mut req = httparse::Request::new(&mut slots);
    let len = match req.parse(buf) {
        Ok(httparse::Status::Complete(n)) => n,
        Ok(httparse::Status::Partial) => {
            return if buf.len() >= MAX_HEAD {
                Err(HttpError::HeadTooLarge)
            } else {
                Ok(None)
            };
        }
        Err(httparse::Error::TooManyHeaders) => return Err(HttpError::HeadTooLarge),
        Err(e) => return Err(HttpError::Malformed(e.to_string())),
    };
    if len > MAX_HEAD {
        return Err(HttpError::HeadTooLarge);
    }
    let method = match req.method {
        Some("GET") => Method::Get,
        Some("POST") => Method::Post,
        _ => return Err(HttpError::MethodNotAllowed),
    };
    let target = req.path.unwrap_or("/");
    if !target.starts_with('/') {
        return Err(HttpError::Malformed("the target must be a path".into()));
    }
    let (path, query) = match target.split_once('?') {
        Some((p, q)) => (p.to_string(), Some(q.to_string())),
        None => (target.to_string(), None),
    };
    let mut headers = Vec::with_capacity(req.headers.len());
    for h in req.headers.iter() {
        let value = std::str::from_utf8(h.value)
            .ok()
            .filter(|v| v.bytes().all(|b| b == b'\t' || (b' '..=b'~').contains(&b)))
            .ok_or_else(|| HttpError::Malformed("a header value is not visible ASCII".into()))?;
        headers.push((h.name.to_ascii_lowercase(), value.trim().to_string()));
    }
    let count = |name: &str| headers.iter().filter(|(n, _)| n == name).count();
    if count("transfer-encoding") > 0 {
        return Err(HttpError::TransferEncoding);
    }
    if count("host") > 1 || count("content-length") > 1 {
        return Err(HttpError::Malformed(
            "Host and Content-Length may each appear once".into(),
        ));
    }
    let content_length = match headers.iter().find(|(n, _)| n == "content-length") {
        None => 0,
        Some((_, v)) => {
            if v.is_empty() || !v.bytes().all(|b| b.is_ascii_digit()) {
                return Err(HttpError::Malformed(
                    "Content-Length must be a decimal number".into(),
                ));
            }
            v.parse::<u64>().unwrap_or(u64::MAX)
        }
    };
    if content_length > MAX_BODY as u64 {
        return Err(HttpError::BodyTooLarge(content_length));
    }
    Ok(Some(Head {
        request: Request {
            method,
            path,
            query,
            headers,
            body: Vec::new(),
        },
        len,
        content_length,
    }))
}

/// Reads one request from `stream` (whose read timeout bounds every wait): the head, then
/// exactly `Content-Length` body bytes. Bytes after the body are ignored (no pipelining).
pub fn read_request<R: Read>(stream: &mut R) -> Result<Request, HttpError> {
    let mut buf = Vec::with_capacity(1024);
    let mut chunk = [0u8; 4096];
    let head = loop {
        if let Some(head) = parse_head(&buf)? {
            break head;
        }
        let n = stream.read(&mut chunk).map_err(|_| HttpError::Closed)?;
        if n == 0 {
            return Err(HttpError::Closed);
        }
        buf.extend_from_slice(&chunk[..n]);
    };
    let want = head.content_length as usize;
    let mut body: Vec<u8> = buf[head.len..].iter().copied().take(want).collect();
    while body.len() < want {
        let n = stream
            .read(&mut chunk)
            .map_err(|_| HttpError::Malformed("the body ended before Content-Length".into()))?;
        if n == 0 {
            return Err(HttpError::Malformed(
                "the body ended before Content-Length".into(),
            ));
        }
        let take = n.min(want - body.len());
        body.extend_from_slice(&chunk[..take]);
    }
    let mut request = head.request;
    request.body = body;
    Ok(request)
}

/// The Content-Security-Policy of every response: only this origin's scripts, styles and
/// connections, no framing.
pub const CSP: &str = "default-src 'self'; img-src 'self' data: blob:; style-src 'self'; \
                       frame-ancestors 'none'";

/// A response: status, content type, body and fixed extra headers.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Status code.
    pub status: u16,
    /// Content type.
    pub content_type: &'static str,
    /// Body.
    pub body: Vec<u8>,
    /// Extra headers (their values are built by the server, never copied from a request).
    pub extra: Vec<(&'static str, String)>,
    /// Whether `Cache-Control: no-store` is sent (every API answer).
    pub no_store: bool,
}

impl Response {
    /// A response with a body.
    pub fn new(status: u16, content_type: &'static str, body: Vec<u8>) -> Response {
        Response {
            status,
            content_type,
            body,
            extra: Vec::new(),
            no_store: true,
        }
    }

    /// A JSON response.
    pub fn json(status: u16, value: &serde_json::Value) -> Response {
        Response::new(status, "application/json", value.to_string().into_bytes())
    }

    /// A JSON error `{"error": message, "field": field}`.
    pub fn error(status: u16, message: &str, field: Option<&str>) -> Response {
        Response::json(
            status,
            &serde_json::json!({ "error": message, "field": field }),
        )
    }

    /// The status line and headers, ending with the blank line.
    pub fn head_bytes(&self, content_length: Option<usize>) -> Vec<u8> {
        let mut h = format!("HTTP/1.1 {} {}\r\n", self.status, reason(self.status));
        h.push_str(&format!("Content-Type: {}\r\n", self.content_type));
        if let Some(n) = content_length {
            h.push_str(&format!("Content-Length: {n}\r\n"));
        }
        h.push_str("Connection: close\r\n");
        h.push_str(&format!("Content-Security-Policy: {CSP}\r\n"));
        h.push_str("X-Content-Type-Options: nosniff\r\n");
        h.push_str("Referrer-Policy: no-referrer\r\n");
        h.push_str("X-Frame-Options: DENY\r\n");
        if self.no_store {
            h.push_str("Cache-Control: no-store\r\n");
        }
        for (name, value) in &self.extra {
            h.push_str(&format!("{name}: {value}\r\n"));
        }
        h.push_str("\r\n");
        h.into_bytes()
    }

    /// Writes the whole response.
    pub fn write_to<W: Write>(&self, out: &mut W) -> std::io::Result<()> {
        out.write_all(&self.head_bytes(Some(self.body.len())))?;
        out.write_all(&self.body)?;
        out.flush()
    }
}

/// The reason phrase of a status code.
pub fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        204 => "No Content",
        303 => "See Other",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        409 => "Conflict",
        413 => "Content Too Large",
        415 => "Unsupported Media Type",
        422 => "Unprocessable Content",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        503 => "Service Unavailable",
        _ => "Status",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn body_is_read_by_content_length_only() {
        let raw =
            b"POST /api/run HTTP/1.1\r\nHost: localhost\r\nContent-Length: 4\r\n\r\nabcdEXTRA";
        let r = read_request(&mut &raw[..]).unwrap();
        assert_eq!(r.body, b"abcd");
        let short = b"POST / HTTP/1.1\r\nContent-Length: 10\r\n\r\nabc";
        assert!(matches!(
            read_request(&mut &short[..]),
            Err(HttpError::Malformed(_))
        ));
    }

    #[test]
    fn limits_and_refusals() {
        let big = format!(
            "POST / HTTP/1.1\r\nContent-Length: {}\r\n\r\n",
            MAX_BODY + 1
        );
        assert_eq!(
            parse_head(big.as_bytes()),
            Err(HttpError::BodyTooLarge(MAX_BODY as u64 + 1))
        );
        let ok = format!("POST / HTTP/1.1\r\nContent-Length: {MAX_BODY}\r\n\r\n");
        assert!(parse_head(ok.as_bytes()).unwrap().is_some());
        assert_eq!(
            parse_head(b"PUT / HTTP/1.1\r\n\r\n"),
            Err(HttpError::MethodNotAllowed)
        );
        assert_eq!(
            parse_head(b"GET / HTTP/1.1\r\nTransfer-Encoding: identity\r\n\r\n"),
            Err(HttpError::TransferEncoding)
        );
        let two_hosts = b"GET / HTTP/1.1\r\nHost: a\r\nHost: localhost\r\n\r\n";
        assert!(matches!(
            parse_head(two_hosts),
            Err(HttpError::Malformed(_))
        ));
        let signed = b"POST / HTTP/1.1\r\nContent-Length: +5\r\n\r\n";
        assert!(matches!(parse_head(signed), Err(HttpError::Malformed(_))));
        let long = format!("GET / HTTP/1.1\r\nX: {}\r\n", "a".repeat(MAX_HEAD));
        assert_eq!(parse_head(long.as_bytes()), Err(HttpError::HeadTooLarge));
        let many: String = (0..MAX_HEADERS + 1)
            .map(|i| format!("X{i}: 1\r\n"))
            .collect();
        let many = format!("GET / HTTP/1.1\r\n{many}\r\n");
        assert_eq!(parse_head(many.as_bytes()), Err(HttpError::HeadTooLarge));
    }

    proptest! {
        /// Random bytes: the parser answers (a request, "more bytes", or a refusal) without
        /// panicking, and reading from a finite stream ends.
        #[test]
        fn parser_never_panics_on_random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
            let _ = parse_head(&bytes);
            let _ = read_request(&mut &bytes[..]);
        }

        /// A valid request line followed by random header bytes: same guarantee, and a
        /// parsed request never carries a Transfer-Encoding header or an oversized body.
        #[test]
        fn parser_keeps_its_rules_on_random_headers(tail in proptest::collection::vec(any::<u8>(), 0..1024)) {
            let mut raw = b"POST /api/run HTTP/1.1\r\n".to_vec();
            raw.extend_from_slice(&tail);
            raw.extend_from_slice(b"\r\n\r\n");
            if let Ok(r) = read_request(&mut &raw[..]) {
                prop_assert!(r.header("transfer-encoding").is_none());
                prop_assert!(r.body.len() <= MAX_BODY);
            }
        }
    }
}
