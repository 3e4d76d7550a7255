//! The explorer's server against raw TCP requests: every refusal of the security model
//! (403, 415, 400, 413), the token exchange, a bad parameter answered in the library's words
//! with the server still answering, and the computations equal to the library's own.

use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;
use wheelrail::run::{RunSpec, simulate};
use wheelrail_explore::{Explorer, Options};

struct Server {
    addr: SocketAddr,
    token: String,
}

thread_local! {
    static SERVER: &'static Server = Box::leak(Box::new(start()));
}

/// The server of this test (each test runs on its own thread, so each has its own server,
/// with its own generation counters).
fn server() -> &'static Server {
    SERVER.with(|s| *s)
}

fn start() -> Server {
    {
        let base = RunSpec {
            transient_periods: 100,
            record_periods: 20,
            ..RunSpec::default()
        };
        let explorer = Explorer::bind(Options {
            base,
            preset: "paper".into(),
            model_args: vec![],
            port: 0,
            idle_exit: None,
        })
        .unwrap();
        let addr = explorer.addr();
        let url = explorer.url();
        let token = url.split("token=").nth(1).unwrap().to_string();
        std::thread::spawn(move || explorer.serve().unwrap());
        Server { addr, token }
    }
}

/// Sends raw bytes and returns (status, headers, body).
fn raw(bytes: &[u8]) -> (u16, String, Vec<u8>) {
    raw_at(server(), bytes)
}

fn raw_at(s: &Server, bytes: &[u8]) -> (u16, String, Vec<u8>) {
    let mut c = TcpStream::connect(s.addr).unwrap();
    c.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    c.write_all(bytes).unwrap();
    let mut out = Vec::new();
    c.read_to_end(&mut out).unwrap();
    let split = out
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a response head");
    let head = String::from_utf8_lossy(&out[..split]).to_string();
    let status = head[9..12].parse().unwrap();
    (status, head, out[split + 4..].to_vec())
}

/// A request with the given extra header lines (each ending in \r\n) and body.
fn request(method: &str, path: &str, headers: &str, body: &str) -> (u16, String, Vec<u8>) {
    request_at(server(), method, path, headers, body)
}

fn request_at(
    s: &Server,
    method: &str,
    path: &str,
    headers: &str,
    body: &str,
) -> (u16, String, Vec<u8>) {
    let text = format!(
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n{headers}Content-Length: {}\r\n\r\n{body}",
        s.addr.port(),
        body.len()
    );
    raw_at(s, text.as_bytes())
}

fn auth() -> String {
    format!("Authorization: token {}\r\n", server().token)
}

fn post_json(path: &str, body: &Value) -> (u16, Value) {
    post_json_at(server(), path, body)
}

fn post_json_at(s: &'static Server, path: &str, body: &Value) -> (u16, Value) {
    let headers = format!(
        "Authorization: token {}\r\nContent-Type: application/json\r\n",
        s.token
    );
    let (status, _, body) = request_at(s, "POST", path, &headers, &body.to_string());
    (status, serde_json::from_slice(&body).unwrap_or(Value::Null))
}

fn error_of(body: &[u8]) -> String {
    let v: Value = serde_json::from_slice(body).unwrap();
    v["error"].as_str().unwrap().to_string()
}

#[test]
fn wrong_host_is_refused() {
    let s = server();
    let t = format!(
        "GET /api/config HTTP/1.1\r\nHost: evil.example:{}\r\n{}\r\n",
        s.addr.port(),
        auth()
    );
    let (status, _, body) = raw(t.as_bytes());
    assert_eq!(status, 403);
    assert!(error_of(&body).contains("Host"));
    // A rebinding name that starts with a loopback name is still refused.
    let t = format!(
        "GET /api/config HTTP/1.1\r\nHost: localhost.evil.example\r\n{}\r\n",
        auth()
    );
    assert_eq!(raw(t.as_bytes()).0, 403);
    // No Host at all.
    let t = format!("GET /api/config HTTP/1.1\r\n{}\r\n", auth());
    assert_eq!(raw(t.as_bytes()).0, 403);
    // The port is ignored (ssh -L): localhost on another port is accepted.
    let t = format!(
        "GET /api/config HTTP/1.1\r\nHost: localhost:1\r\n{}\r\n",
        auth()
    );
    assert_eq!(raw(t.as_bytes()).0, 200);
}

#[test]
fn foreign_origin_and_cross_site_are_refused() {
    let port = server().addr.port();
    let body = json!({"gen": 1}).to_string();
    let h = format!(
        "{}Content-Type: application/json\r\nOrigin: http://127.0.0.1:{}\r\n",
        auth(),
        port + 1
    );
    let (status, _, b) = request("POST", "/api/run", &h, &body);
    assert_eq!(status, 403);
    assert!(error_of(&b).contains("cross-origin"));
    for site in ["cross-site", "same-site"] {
        let h = format!(
            "{}Content-Type: application/json\r\nSec-Fetch-Site: {site}\r\n",
            auth()
        );
        assert_eq!(request("POST", "/api/run", &h, &body).0, 403, "{site}");
    }
    // The same origin passes.
    let h = format!(
        "{}Content-Type: application/json\r\nOrigin: http://127.0.0.1:{port}\r\nSec-Fetch-Site: same-origin\r\n",
        auth()
    );
    assert_eq!(request("POST", "/api/orbit", &h, &body).0, 200);
}

#[test]
fn missing_or_wrong_token_is_refused() {
    assert_eq!(request("GET", "/api/config", "", "").0, 403);
    assert_eq!(request("GET", "/", "", "").0, 403);
    let wrong = format!("Authorization: token {}\r\n", "0".repeat(64));
    assert_eq!(request("GET", "/api/config", &wrong, "").0, 403);
    let cookie = format!(
        "Cookie: wr_token_{}={}\r\n",
        server().addr.port(),
        "f".repeat(64)
    );
    assert_eq!(request("GET", "/api/config", &cookie, "").0, 403);
    assert_eq!(
        request("GET", &format!("/?token={}", "1".repeat(64)), "", "").0,
        403
    );
    assert_eq!(request("GET", "/api/events", "", "").0, 403);
}

#[test]
fn token_becomes_an_httponly_cookie_and_a_redirect() {
    let s = server();
    let (status, head, _) = request("GET", &format!("/?token={}", s.token), "", "");
    assert_eq!(status, 303);
    assert!(head.contains("Location: /\r\n"), "{head}");
    let cookie = format!("wr_token_{}={}", s.addr.port(), s.token);
    assert!(
        head.contains(&format!(
            "Set-Cookie: {cookie}; HttpOnly; SameSite=Strict; Path=/"
        )),
        "{head}"
    );
    let (status, head, body) = request("GET", "/", &format!("Cookie: {cookie}\r\n"), "");
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&body).contains("wheelrail explorer"));
    assert!(head.contains("Content-Security-Policy: default-src 'self'"));
    assert!(head.contains("X-Content-Type-Options: nosniff"));
    assert!(head.contains("Referrer-Policy: no-referrer"));
    assert!(!head.contains("Access-Control"));
    let (_, head, _) = request("GET", "/api/config", &auth(), "");
    assert!(head.contains("Cache-Control: no-store"));
}

#[test]
fn only_json_posts_start_work() {
    let (status, _, b) = request(
        "POST",
        "/api/run",
        &format!("{}Content-Type: text/plain\r\n", auth()),
        "{\"gen\":1}",
    );
    assert_eq!(status, 415);
    assert!(error_of(&b).contains("application/json"));
    assert_eq!(request("POST", "/api/run", &auth(), "{\"gen\":1}").0, 415);
    // GET never starts work.
    assert_eq!(request("GET", "/api/run", &auth(), "").0, 405);
    assert_eq!(request("OPTIONS", "/api/run", &auth(), "").0, 405);
}

#[test]
fn transfer_encoding_is_refused() {
    let s = server();
    let t = format!(
        "POST /api/run HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n{}Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n9\r\n{{\"gen\":1}}\r\n0\r\n\r\n",
        s.addr.port(),
        auth()
    );
    let (status, _, b) = raw(t.as_bytes());
    assert_eq!(status, 400);
    assert!(error_of(&b).contains("Transfer-Encoding"));
}

#[test]
fn oversized_body_is_refused() {
    let big = format!("{{\"gen\":1,\"pad\":\"{}\"}}", "x".repeat(70 * 1024));
    let h = format!("{}Content-Type: application/json\r\n", auth());
    let (status, _, b) = request("POST", "/api/run", &h, &big);
    assert_eq!(status, 413);
    assert!(error_of(&b).contains("too large"));
}

#[test]
fn a_bad_parameter_gets_the_librarys_error_and_the_server_goes_on() {
    let (status, v) = post_json(
        "/api/run",
        &json!({"gen": 1, "settings": {"params": {"omega": 1e300}}}),
    );
    assert_eq!(status, 422);
    assert_eq!(v["field"], "omega");
    assert!(v["error"].as_str().unwrap().contains("omega"), "{v}");
    // The sentence is the library's own (RunSpec::validate / check_feasible).
    let mut spec = RunSpec {
        transient_periods: 100,
        record_periods: 20,
        ..RunSpec::default()
    };
    spec.params.omega = 1e300;
    assert_eq!(v["error"], spec.validate().unwrap_err().to_string());
    let (status, v) = post_json(
        "/api/run",
        &json!({"gen": 2, "settings": {"params": {"zeta": -1}}}),
    );
    assert_eq!((status, v["field"].as_str()), (422, Some("zeta")));
    let (status, v) = post_json("/api/run", &json!({"gen": 3, "bogus": 1}));
    assert_eq!(status, 400);
    assert!(v["error"].as_str().unwrap().contains("bogus"));
    // Still answering.
    assert_eq!(request("GET", "/api/config", &auth(), "").0, 200);
}

#[test]
fn run_json_equals_the_library_run_bit_for_bit() {
    let (status, v) = post_json(
        "/api/run",
        &json!({"gen": 10, "settings": {"params": {"omega": 1.1}}, "format": "json"}),
    );
    assert_eq!(status, 200, "{v}");
    let mut spec = RunSpec {
        transient_periods: 100,
        record_periods: 20,
        ..RunSpec::default()
    };
    spec.params.omega = 1.1;
    let out = simulate(&spec).unwrap();
    let xs: Vec<f64> = v["data"]["poincare.x"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let ys: Vec<f64> = v["data"]["poincare.y"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(!out.section.is_empty());
    assert_eq!(xs.len(), out.section.len());
    for (k, p) in out.section.iter().enumerate() {
        assert_eq!(xs[k].to_bits(), p.phase.to_bits());
        assert_eq!(ys[k].to_bits(), p.state[1].to_bits());
    }
    let fin: Vec<f64> = v["final_state"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(fin, out.final_state.to_vec());
    assert_eq!(
        v["command"], "wheelrail simulate --set omega=1.1",
        "the command names what differs from the base"
    );
}

#[test]
fn binary_frame_decodes_to_the_json_values() {
    let body = json!({"gen": 20, "settings": {"params": {"omega": 1.12}}});
    let h = format!("{}Content-Type: application/json\r\n", auth());
    let (status, head, bytes) = request("POST", "/api/run", &h, &body.to_string());
    assert_eq!(status, 200);
    assert!(head.contains("application/octet-stream"));
    let n = u32::from_le_bytes(bytes[..4].try_into().unwrap()) as usize;
    let header: Value = serde_json::from_slice(&bytes[4..4 + n]).unwrap();
    let start = (4 + n).next_multiple_of(4);
    let mut json_body = body.clone();
    json_body["format"] = json!("json");
    json_body["gen"] = json!(21);
    let (_, v) = post_json("/api/run", &json_body);
    for a in header["arrays"].as_array().unwrap() {
        let name = a["name"].as_str().unwrap();
        let (lo, hi) = (a["lo"].as_f64().unwrap(), a["hi"].as_f64().unwrap());
        let off = start + a["offset"].as_u64().unwrap() as usize;
        let want = v["data"][name].as_array().unwrap();
        assert_eq!(a["len"].as_u64().unwrap() as usize, want.len(), "{name}");
        for (i, w) in want.iter().enumerate() {
            let f = f32::from_le_bytes(bytes[off + 4 * i..off + 4 * i + 4].try_into().unwrap());
            let w = w.as_f64().unwrap();
            let span = if hi > lo { hi - lo } else { 1.0 };
            assert_eq!(f, ((w - lo) / span) as f32, "{name}[{i}]");
        }
    }
    assert!(header["views"]["poincare"]["count"].as_u64().unwrap() > 0);
    assert!(
        !header["views"]["spectrum"]["peaks"]
            .as_array()
            .unwrap()
            .is_empty()
    );
}

#[test]
fn a_newer_generation_cancels_the_running_request() {
    // A long run (gen 1000), then a newer request (gen 1001) of the same view: the first
    // answers 409 stale long before it would have finished.
    let long = json!({"gen": 1000, "settings": {"record": 200000}});
    let s = server();
    let t = std::thread::spawn(move || post_json_at(s, "/api/run", &long));
    std::thread::sleep(Duration::from_millis(300));
    let (status, _) = post_json("/api/run", &json!({"gen": 1001}));
    assert_eq!(status, 200);
    let (status, v) = t.join().unwrap();
    assert_eq!(status, 409, "{v}");
    assert_eq!(v["stale"], true);
}

#[test]
fn orbit_panel_uses_the_one_rule() {
    let (status, v) = post_json("/api/orbit", &json!({"gen": 1}));
    assert_eq!(status, 200, "{v}");
    let label = v["class"].as_str().unwrap();
    if let Some(q) = v["q"].as_str() {
        assert_eq!(label, format!("{q} periodic"));
        let ms = v["orbit"]["multipliers"].as_array().unwrap();
        assert_eq!(ms.len(), 4);
    }
    assert!(v["lambda1"].as_f64().is_some() && v["lambda1_bound"].as_f64().is_some());
}

#[test]
fn connections_beyond_the_cap_get_503() {
    let s = server();
    // MAX_CONNECTIONS idle connections hold every slot (each waits for its request).
    let idle: Vec<TcpStream> = (0..wheelrail_explore::server::MAX_CONNECTIONS)
        .map(|_| TcpStream::connect(s.addr).unwrap())
        .collect();
    // The next connection is accepted after them and answered 503 at once, before it
    // sends anything (so no unread request makes the close a reset).
    let mut c = TcpStream::connect(s.addr).unwrap();
    c.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let mut out = Vec::new();
    c.read_to_end(&mut out).unwrap();
    assert!(
        out.starts_with(b"HTTP/1.1 503 "),
        "{}",
        String::from_utf8_lossy(&out)
    );
    drop(idle);
    let mut status = 0;
    for _ in 0..100 {
        status = request("GET", "/api/config", &auth(), "").0;
        if status == 200 {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(
        status, 200,
        "the slots come back when the connections close"
    );
}

#[test]
fn idle_exit_stops_the_server() {
    let explorer = Explorer::bind(Options {
        base: RunSpec::default(),
        preset: "paper".into(),
        model_args: vec![],
        port: 0,
        idle_exit: Some(Duration::from_millis(300)),
    })
    .unwrap();
    let done = std::thread::spawn(move || explorer.serve());
    // serve() returns by itself once idle; join would hang forever if it did not.
    done.join().unwrap().unwrap();
}
