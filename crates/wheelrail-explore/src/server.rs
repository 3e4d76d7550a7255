//! The server: a listener on 127.0.0.1 only, one thread per connection (at most
//! [`MAX_CONNECTIONS`]), [`READ_TIMEOUT`] on every read, the security checks of
//! [`crate::security`] on every request, a fixed route table, and every computation under
//! `catch_unwind`, so that a panic becomes a JSON error and the server keeps answering.

use crate::api::{self, ApiError, OrbitRequest, RunRequest};
use crate::assets;
use crate::continuation::{self, ContinueRequest, ContinueSlot};
use crate::events::Hub;
use crate::http::{HttpError, Method, Request, Response, read_request};
use crate::security::{self, Token};
use crate::sweep::{self, SweepRequest, SweepSlot};
use serde_json::json;
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::net::{Ipv4Addr, Shutdown, SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use wheelrail::run::RunSpec;

/// The most connections served at once; more get 503.
pub const MAX_CONNECTIONS: usize = 16;
/// Every read of a request waits at most this long.
pub const READ_TIMEOUT: Duration = Duration::from_secs(5);
/// The longest computation of one request; past it the request is cancelled.
pub const MAX_REQUEST_TIME: Duration = Duration::from_secs(120);

/// How the explorer is started.
#[derive(Debug, Clone)]
pub struct Options {
    /// The base run: the model options of the command line, resolved and checked.
    pub base: RunSpec,
    /// The preset the base started from (shown on the page).
    pub preset: String,
    /// The model options as given on the command line, for the "copy the CLI command"
    /// button (`--preset paper`, `--config run.toml`, …).
    pub model_args: Vec<String>,
    /// The port; 0 asks the system for a free one.
    pub port: u16,
    /// Stop after this long without a request, when given.
    pub idle_exit: Option<Duration>,
}

/// Why the explorer could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The port could not be bound.
    #[error("cannot listen on 127.0.0.1:{port}: {source}")]
    Bind {
        /// The port asked for.
        port: u16,
        /// The system's error.
        source: std::io::Error,
    },
    /// No random token could be drawn.
    #[error("cannot draw the session token: {0}")]
    Random(getrandom::Error),
    /// The base run does not validate.
    #[error("invalid base run: {0}")]
    Invalid(#[from] wheelrail::error::ParamError),
}

/// What every connection thread shares.
struct State {
    options: Options,
    token: Token,
    cookie_name: String,
    active: AtomicUsize,
    shutdown: Arc<AtomicBool>,
    last_request: Mutex<Instant>,
    /// The newest generation of each (page, view).
    generations: Mutex<BTreeMap<(String, &'static str), Arc<AtomicU64>>>,
    hub: Arc<Hub>,
    sweep: Arc<SweepSlot>,
    continuation: Arc<ContinueSlot>,
    /// Computations stopped because a newer generation of their view arrived.
    superseded: AtomicU64,
}

/// A bound explorer, ready to serve.
pub struct Explorer {
    listener: TcpListener,
    state: Arc<State>,
}

/// Stops a serving explorer from another thread.
#[derive(Clone)]
pub struct Stopper {
    shutdown: Arc<AtomicBool>,
    addr: SocketAddr,
}

impl Stopper {
    /// Asks the server to stop: the accept loop ends, streams close, a sweep is cancelled.
    pub fn stop(&self) {
        self.shutdown.store(true, Ordering::SeqCst);
        // Wake the blocking accept.
        let _ = TcpStream::connect_timeout(&self.addr, Duration::from_secs(1));
    }
}

impl Explorer {
    /// Binds 127.0.0.1:`port` (there is no way to bind another address) and draws the token.
    ///
    /// ```no_run
    /// use wheelrail_explore::{Explorer, Options};
    /// let opts = Options { base: Default::default(), preset: "paper".into(),
    ///                      model_args: vec![], port: 0, idle_exit: None };
    /// let explorer = Explorer::bind(opts).unwrap();
    /// eprintln!("{}", explorer.url());
    /// explorer.serve().unwrap();
    /// ```
    pub fn bind(options: Options) -> Result<Explorer, StartError> {
        options.base.validate()?;
        let listener = TcpListener::bind((Ipv4Addr::LOCALHOST, options.port)).map_err(|e| {
            StartError::Bind {
                port: options.port,
                source: e,
            }
        })?;
        let token = Token::random().map_err(StartError::Random)?;
        let port = listener.local_addr().map_or(options.port, |a| a.port());
        let state = State {
            options,
            token,
            cookie_name: format!("wr_token_{port}"),
            active: AtomicUsize::new(0),
            shutdown: Arc::new(AtomicBool::new(false)),
            last_request: Mutex::new(Instant::now()),
            generations: Mutex::new(BTreeMap::new()),
            hub: Arc::new(Hub::default()),
            sweep: Arc::new(SweepSlot::default()),
            continuation: Arc::new(ContinueSlot::default()),
            superseded: AtomicU64::new(0),
        };
        Ok(Explorer {
            listener,
            state: Arc::new(state),
        })
    }

    /// The bound address.
    pub fn addr(&self) -> SocketAddr {
        self.listener
            .local_addr()
            .unwrap_or_else(|_| SocketAddr::from((Ipv4Addr::LOCALHOST, 0)))
    }

    /// The URL to open, with the token: `http://127.0.0.1:PORT/?token=…`. Print it on
    /// stderr only; never log it.
    pub fn url(&self) -> String {
        format!(
            "http://127.0.0.1:{}/?token={}",
            self.addr().port(),
            self.state.token.hex()
        )
    }

    /// The session token.
    pub fn token(&self) -> &Token {
        &self.state.token
    }

    /// A handle that stops [`Explorer::serve`].
    pub fn stopper(&self) -> Stopper {
        Stopper {
            shutdown: Arc::clone(&self.state.shutdown),
            addr: self.addr(),
        }
    }

    /// Serves until stopped (or idle for `idle_exit`).
    pub fn serve(self) -> std::io::Result<()> {
        if let Some(idle) = self.state.options.idle_exit {
            let state = Arc::clone(&self.state);
            let stopper = self.stopper();
            std::thread::Builder::new()
                .name("idle-exit".into())
                .spawn(move || {
                    while !state.shutdown.load(Ordering::SeqCst) {
                        std::thread::sleep(Duration::from_millis(500));
                        let last = *state.last_request.lock().unwrap_or_else(|e| e.into_inner());
                        if last.elapsed() >= idle
                            && !state.sweep.running()
                            && !state.continuation.running()
                        {
                            stopper.stop();
                        }
                    }
                })?;
        }
        for stream in self.listener.incoming() {
            if self.state.shutdown.load(Ordering::SeqCst) {
                break;
            }
            let Ok(mut stream) = stream else { continue };
            if self.state.active.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
                self.state.active.fetch_sub(1, Ordering::SeqCst);
                let _ = stream.set_write_timeout(Some(READ_TIMEOUT));
                let _ = Response::error(503, "too many connections", None).write_to(&mut stream);
                let _ = stream.shutdown(Shutdown::Write);
                continue;
            }
            let state = Arc::clone(&self.state);
            let spawned = std::thread::Builder::new()
                .name("connection".into())
                .spawn(move || {
                    handle_connection(&state, stream);
                    state.active.fetch_sub(1, Ordering::SeqCst);
                });
            if spawned.is_err() {
                self.state.active.fetch_sub(1, Ordering::SeqCst);
            }
        }
        self.state.sweep.stop();
        self.state.continuation.stop();
        Ok(())
    }
}

fn handle_connection(state: &State, mut stream: TcpStream) {
    let _ = stream.set_read_timeout(Some(READ_TIMEOUT));
    let _ = stream.set_write_timeout(Some(Duration::from_secs(30)));
    let _ = stream.set_nodelay(true);
    let req = match read_request(&mut stream) {
        Ok(r) => r,
        Err(HttpError::Closed) => return,
        Err(e) => {
            let _ = Response::error(e.status(), &e.message(), None).write_to(&mut stream);
            finish(stream);
            return;
        }
    };
    *state.last_request.lock().unwrap_or_else(|e| e.into_inner()) = Instant::now();
    if req.method == Method::Get && req.path == "/api/events" && authorised(state, &req).is_ok() {
        serve_events(state, stream);
        return;
    }
    let response = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| route(state, &req)))
        .unwrap_or_else(|panic| {
            let why = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("unknown");
            Response::error(
                500,
                &format!("internal error in the computation: {why}"),
                None,
            )
        });
    let _ = response.write_to(&mut stream);
    finish(stream);
}

/// Closes the connection without losing the answer: stop writing, then read what the peer
/// still sends (an oversized body), so that closing does not reset the connection before
/// the peer has read the response.
fn finish(mut stream: TcpStream) {
    let _ = stream.shutdown(Shutdown::Write);
    let _ = stream.set_read_timeout(Some(Duration::from_millis(500)));
    let mut sink = [0u8; 8192];
    let mut left = 1 << 20;
    while left > 0 {
        match stream.read(&mut sink) {
            Ok(0) | Err(_) => break,
            Ok(n) => left -= n.min(left),
        }
    }
}

/// The origin checks and the token (403 with the reason when one fails).
fn authorised(state: &State, req: &Request) -> Result<(), Response> {
    security::check_origin(req).map_err(|r| Response::error(403, r.message(), None))?;
    if !security::has_token(req, &state.token, &state.cookie_name) {
        return Err(Response::error(
            403,
            security::Refusal::Token.message(),
            None,
        ));
    }
    Ok(())
}

fn is_json(req: &Request) -> bool {
    req.header("content-type")
        .map(|v| v.split(';').next().unwrap_or("").trim())
        .is_some_and(|m| m.eq_ignore_ascii_case("application/json"))
}

fn route(state: &State, req: &Request) -> Response {
    if let Err(r) = security::check_origin(req) {
        return Response::error(403, r.message(), None);
    }
    // The token exchange: `/?token=…` sets the cookie and redirects to `/`, so the token
    // leaves the address bar, the history and any Referer.
    if req.method == Method::Get
        && req.path == "/"
        && let Some(t) = req
            .query
            .as_deref()
            .and_then(|q| security::query_value(q, "token"))
    {
        if !state.token.matches(t) {
            return Response::error(403, security::Refusal::Token.message(), None);
        }
        let mut r = Response::new(303, "text/plain; charset=utf-8", Vec::new());
        r.extra.push(("Location", "/".into()));
        r.extra.push((
            "Set-Cookie",
            format!(
                "{}={}; HttpOnly; SameSite=Strict; Path=/",
                state.cookie_name,
                state.token.hex()
            ),
        ));
        return r;
    }
    if let Err(r) = authorised(state, req) {
        return r;
    }
    let post_routes = [
        "/api/run",
        "/api/orbit",
        "/api/sweep/start",
        "/api/sweep/stop",
        "/api/continue/start",
        "/api/continue/stop",
        #[cfg(test)]
        "/api/test/panic",
    ];
    if post_routes.contains(&req.path.as_str()) {
        if req.method != Method::Post {
            return Response::error(405, "this route takes POST with a JSON body", None);
        }
        if !is_json(req) {
            return Response::error(415, "the body must be Content-Type: application/json", None);
        }
        return match req.path.as_str() {
            "/api/run" => run(state, &req.body),
            "/api/orbit" => orbit(state, &req.body),
            "/api/sweep/start" => sweep_start(state, &req.body),
            "/api/continue/start" => continue_start(state, &req.body),
            "/api/continue/stop" => {
                let was = state.continuation.stop();
                Response::json(200, &json!({ "stopping": was }))
            }
            // A computation that panics, for the test that the panic becomes a JSON 500 and
            // the server keeps answering (compiled into the unit tests only).
            #[cfg(test)]
            "/api/test/panic" => panic!("a test panic in a computation"),
            _ => {
                let was = state.sweep.stop();
                Response::json(200, &json!({ "stopping": was }))
            }
        };
    }
    if req.method != Method::Get {
        return Response::error(405, "this route takes GET", None);
    }
    let page = |status, mime, body: &[u8]| {
        let mut r = Response::new(status, mime, body.to_vec());
        r.no_store = false;
        r
    };
    match req.path.as_str() {
        "/" => page(200, "text/html; charset=utf-8", assets::INDEX),
        "/favicon.ico" => page(204, "image/x-icon", &[]),
        "/api/config" => config(state),
        path => match path.strip_prefix("/assets/").and_then(assets::asset) {
            Some(a) => page(200, a.mime, a.bytes),
            None => Response::error(404, "no such route", None),
        },
    }
}

fn parse<T: serde::de::DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    serde_json::from_slice(body).map_err(|e| ApiError {
        status: 400,
        message: format!("invalid request body: {e}"),
        field: None,
    })
}

fn error(e: ApiError) -> Response {
    Response::json(e.status, &e.to_json())
}

/// The most (page, view) counters kept; past it the table starts afresh (a page whose
/// counter went keeps working: its next request is the newest again).
const MAX_COUNTERS: usize = 1024;

/// The generation counter of a page's view.
fn counter_of(state: &State, page: &str, view: &'static str) -> Arc<AtomicU64> {
    let mut table = state.generations.lock().unwrap_or_else(|e| e.into_inner());
    if table.len() >= MAX_COUNTERS {
        table.clear();
    }
    let key = (page.chars().take(64).collect::<String>(), view);
    Arc::clone(table.entry(key).or_default())
}

/// Makes `generation` the newest of the page's `view` (unless a newer one came) and returns
/// the counter and the cancellation test of its computation: stale, past the time limit,
/// or shutting down.
fn canceller<'a>(
    state: &'a State,
    page: &str,
    view: &'static str,
    generation: u64,
) -> (impl Fn() -> bool + 'a, Arc<AtomicU64>, Instant) {
    let counter = counter_of(state, page, view);
    counter.fetch_max(generation, Ordering::SeqCst);
    let deadline = Instant::now() + MAX_REQUEST_TIME;
    let newest = Arc::clone(&counter);
    let cancel = move || {
        newest.load(Ordering::Relaxed) > generation
            || state.shutdown.load(Ordering::Relaxed)
            || Instant::now() > deadline
    };
    (cancel, counter, deadline)
}

fn cancelled(state: &State, counter: &AtomicU64, generation: u64, deadline: Instant) -> Response {
    if counter.load(Ordering::SeqCst) > generation {
        state.superseded.fetch_add(1, Ordering::SeqCst);
        Response::json(
            409,
            &json!({"error": "superseded by a newer request", "field": null, "stale": true,
                    "gen": generation}),
        )
    } else if Instant::now() > deadline {
        Response::error(
            422,
            &format!(
                "the computation took longer than the explorer's limit of {} s per request: \
                 lower record or transient",
                MAX_REQUEST_TIME.as_secs()
            ),
            Some("record"),
        )
    } else {
        Response::error(503, "the explorer is shutting down", None)
    }
}

fn run(state: &State, body: &[u8]) -> Response {
    let req: RunRequest = match parse(body) {
        Ok(r) => r,
        Err(e) => return error(e),
    };
    let spec = match req.settings.spec(&state.options.base) {
        Ok(s) => s,
        Err(e) => return error(e),
    };
    let started = Instant::now();
    let (cancel, counter, deadline) = canceller(state, &req.page, "run", req.generation);
    // The orbit panel belongs to the run before: a new run makes it stale too, so that its
    // Lyapunov and Newton work stops and leaves the cores to this run.
    counter_of(state, &req.page, "orbit").fetch_max(req.generation, Ordering::SeqCst);
    let data = match api::compute_run(&spec, &cancel) {
        Ok(Some(d)) => d,
        Ok(None) => return cancelled(state, &counter, req.generation, deadline),
        Err(e) => return error(e),
    };
    let mut frame =
        match api::run_frame(&req, &data, &state.options.model_args, &state.options.base) {
            Ok(f) => f,
            Err(e) => return error(e),
        };
    frame.header["compute_ms"] = json!(started.elapsed().as_secs_f64() * 1e3);
    match req.format.as_deref() {
        None | Some("binary") => Response::new(200, "application/octet-stream", frame.encode()),
        Some("json") => Response::json(200, &frame.to_json()),
        Some(other) => Response::error(
            422,
            &format!("unknown format `{other}`; known: binary, json"),
            Some("format"),
        ),
    }
}

fn orbit(state: &State, body: &[u8]) -> Response {
    let req: OrbitRequest = match parse(body) {
        Ok(r) => r,
        Err(e) => return error(e),
    };
    let spec = match req.settings.spec(&state.options.base) {
        Ok(s) => s,
        Err(e) => return error(e),
    };
    let (cancel, counter, deadline) = canceller(state, &req.page, "orbit", req.generation);
    match api::compute_orbit(&spec, req.generation, &cancel) {
        Ok(Some(v)) => Response::json(200, &v),
        Ok(None) => cancelled(state, &counter, req.generation, deadline),
        Err(e) => error(e),
    }
}

fn sweep_start(state: &State, body: &[u8]) -> Response {
    let req: SweepRequest = match parse(body) {
        Ok(r) => r,
        Err(e) => return error(e),
    };
    let (plans, ordinate) = match sweep::plans(&req, &state.options.base) {
        Ok(p) => p,
        Err(e) => return error(e),
    };
    let values: Vec<serde_json::Value> = plans
        .iter()
        .map(|p| json!({"dir": p.label, "values": p.spec.values()}))
        .collect();
    match state.sweep.start(
        plans,
        ordinate,
        Arc::clone(&state.hub),
        Arc::clone(&state.shutdown),
    ) {
        Ok(total) => Response::json(200, &json!({"total": total, "plans": values})),
        Err(e) => error(e),
    }
}

fn continue_start(state: &State, body: &[u8]) -> Response {
    let req: ContinueRequest = match parse(body) {
        Ok(r) => r,
        Err(e) => return error(e),
    };
    let plan = match continuation::plan(&req, &state.options.base, &state.options.model_args) {
        Ok(p) => p,
        Err(e) => return error(e),
    };
    let answer = json!({"from": plan.spec.from, "to": plan.spec.to,
                        "param": plan.spec.param.name(), "command": plan.command});
    match state
        .continuation
        .start(plan, Arc::clone(&state.hub), Arc::clone(&state.shutdown))
    {
        Ok(()) => Response::json(200, &answer),
        Err(e) => error(e),
    }
}

fn config(state: &State) -> Response {
    let base = &state.options.base;
    Response::json(
        200,
        &json!({
            "preset": state.options.preset,
            "contact": base.contact,
            "params": api::params_json(&base.params),
            "transient": base.transient_periods,
            "record": base.record_periods,
            "section": base.section.name(),
            "model_args": state.options.model_args,
            "version": env!("CARGO_PKG_VERSION"),
            "superseded": state.superseded.load(Ordering::SeqCst),
            "limits": {
                "max_periods": api::MAX_PERIODS,
                "max_view_points": api::MAX_VIEW_POINTS,
                "max_sweep_points": sweep::MAX_SWEEP_POINTS,
                "max_request_s": MAX_REQUEST_TIME.as_secs(),
            },
        }),
    )
}

fn serve_events(state: &State, mut stream: TcpStream) {
    // Subscribe before the headers go out: the page's EventSource fires `open` on the headers,
    // and a sweep it starts after that must not lose its first events to a late subscription.
    let rx = state.hub.subscribe();
    let mut head = Response::new(200, "text/event-stream", Vec::new());
    head.extra.push(("X-Accel-Buffering", "no".into()));
    if stream.write_all(&head.head_bytes(None)).is_err() {
        return;
    }
    let _ = stream.set_write_timeout(Some(READ_TIMEOUT));
    crate::events::Hub::pump(&rx, &mut stream, &|| state.shutdown.load(Ordering::SeqCst));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exchange(addr: SocketAddr, head: &str) -> (u16, String) {
        let mut c = TcpStream::connect(addr).unwrap();
        c.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
        c.write_all(head.as_bytes()).unwrap();
        let mut out = String::new();
        c.read_to_string(&mut out).unwrap();
        let status = out[9..12].parse().unwrap();
        let body = out.split("\r\n\r\n").nth(1).unwrap_or("").to_string();
        (status, body)
    }

    /// A panic inside a computation (the test-only route panics) is answered as a JSON 500
    /// naming it, and the server goes on answering: a server that let the connection thread
    /// die would send no response, one that died would refuse the next request.
    #[test]
    fn a_panic_in_a_computation_is_a_json_500_and_the_server_goes_on() {
        let explorer = Explorer::bind(Options {
            base: RunSpec {
                transient_periods: 10,
                record_periods: 5,
                ..RunSpec::default()
            },
            preset: "paper".into(),
            model_args: vec![],
            port: 0,
            idle_exit: None,
        })
        .unwrap();
        let (addr, token, stopper) = (
            explorer.addr(),
            explorer.token().hex().to_string(),
            explorer.stopper(),
        );
        let serving = std::thread::spawn(move || explorer.serve());
        let auth = format!("Host: 127.0.0.1\r\nAuthorization: token {token}\r\n");
        let (status, body) = exchange(
            addr,
            &format!(
                "POST /api/test/panic HTTP/1.1\r\n{auth}Content-Type: application/json\r\n\
                 Content-Length: 2\r\n\r\n{{}}"
            ),
        );
        assert_eq!(status, 500, "{body}");
        let v: serde_json::Value = serde_json::from_str(&body).unwrap();
        assert!(
            v["error"]
                .as_str()
                .unwrap()
                .contains("a test panic in a computation"),
            "{v}"
        );
        for _ in 0..2 {
            let (status, body) = exchange(addr, &format!("GET /api/config HTTP/1.1\r\n{auth}\r\n"));
            assert_eq!(status, 200, "{body}");
        }
        stopper.stop();
        serving.join().unwrap().unwrap();
    }
}
