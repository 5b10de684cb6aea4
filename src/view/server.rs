//! The viewer's HTTP server (tiny_http): the page, the run directory's own files under
//! `/run/`, and the run's event stream at `/events`. It binds 127.0.0.1 unless told otherwise,
//! answers only GET and HEAD, and refuses a request whose `Host` is not the address it serves
//! (a web page elsewhere cannot reach it by DNS rebinding).

use std::io;
use std::net::{IpAddr, SocketAddr};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use tiny_http::{Header, Method, Request, Response, Server};

use super::events::{self, Offsets};
use super::files::{self, Refusal};
use sous_report::TREE_MAP;

const INDEX_HTML: &str = include_str!("page/index.html");
const VIEWER_JS: &str = include_str!("page/viewer.js");
const VIEWER_CSS: &str = include_str!("page/viewer.css");

/// Requests served at once; more get 503 (each holds a thread, an event stream for its life).
const MAX_REQUESTS: usize = 32;

/// Why a viewer could not start.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The directory cannot be opened or holds no `tree.json`.
    #[error("{dir} is not a run directory: {why}")]
    NotARun {
        /// The directory as given.
        dir: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// The server could not listen on the address asked for.
    #[error("cannot listen on {addr}: {why} (pass another --port, or --port 0 for a free one)")]
    Bind {
        /// The address asked for (`--bind`, `--port`).
        addr: SocketAddr,
        /// The system's reason.
        why: String,
    },
}

/// A running viewer; dropping it stops the server (open event streams end within a poll).
pub struct ViewServer {
    server: Arc<Server>,
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    busy: Arc<AtomicUsize>,
    acceptor: Option<JoinHandle<()>>,
}

impl ViewServer {
    /// Serves the run in `dir` on `bind:port` (port 0: any free one). The directory must hold
    /// `tree.json`, which `sous run` writes before the first tick.
    pub fn start(dir: &Path, bind: IpAddr, port: u16) -> Result<ViewServer, ViewError> {
        let not_a_run = |why: String| ViewError::NotARun {
            dir: dir.to_path_buf(),
            why,
        };
        let root = dir.canonicalize().map_err(|e| not_a_run(e.to_string()))?;
        if !root.join(TREE_MAP).is_file() {
            return Err(not_a_run(format!(
                "it has no {TREE_MAP} (written by `sous run`; a run recorded before the viewer \
                 existed has to be run again)"
            )));
        }
        let wanted = SocketAddr::new(bind, port);
        let server = Server::http(wanted).map_err(|e| ViewError::Bind {
            addr: wanted,
            why: e.to_string(),
        })?;
        let addr = server
            .server_addr()
            .to_ip()
            .ok_or_else(|| ViewError::Bind {
                addr: wanted,
                why: "not an IP socket".into(),
            })?;
        let server = Arc::new(server);
        let stop = Arc::new(AtomicBool::new(false));
        let busy = Arc::new(AtomicUsize::new(0));
        let site = Arc::new(Site { root, addr });
        let acceptor = {
            let (server, stop, busy) = (server.clone(), stop.clone(), busy.clone());
            std::thread::spawn(move || accept(&server, &site, &stop, &busy))
        };
        Ok(ViewServer {
            server,
            addr,
            stop,
            busy,
            acceptor: Some(acceptor),
        })
    }

    /// The page's address.
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// Lets the open pages receive the rest of a finished run (their streams end by themselves
    /// once `report.json` is there) for at most `grace`, then stops.
    pub fn finish(self, grace: Duration) {
        let until = Instant::now() + grace;
        while self.busy.load(Ordering::Acquire) > 0 && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for ViewServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        self.server.unblock();
        if let Some(acceptor) = self.acceptor.take() {
            let _ = acceptor.join();
        }
    }
}

struct Site {
    root: PathBuf,
    addr: SocketAddr,
}

fn accept(server: &Server, site: &Arc<Site>, stop: &Arc<AtomicBool>, busy: &Arc<AtomicUsize>) {
    while !stop.load(Ordering::Acquire) {
        let Ok(request) = server.recv() else {
            break;
        };
        if busy.fetch_add(1, Ordering::AcqRel) >= MAX_REQUESTS {
            busy.fetch_sub(1, Ordering::AcqRel);
            let _ = request.respond(text(503, "too many requests at once"));
            continue;
        }
        let (site, stop, busy) = (site.clone(), stop.clone(), busy.clone());
        std::thread::spawn(move || {
            // A page that went away is no error of the server's.
            let _ = handle(request, &site, &stop);
            busy.fetch_sub(1, Ordering::AcqRel);
        });
    }
}

fn handle(request: Request, site: &Site, stop: &AtomicBool) -> io::Result<()> {
    if !matches!(request.method(), Method::Get | Method::Head) {
        return request.respond(text(405, "only GET and HEAD"));
    }
    if !host_allowed(&request, site.addr) {
        return request.respond(text(403, "unexpected Host header"));
    }
    let url = request.url().to_string();
    let (path, _query) = url.split_once('?').unwrap_or((&url, ""));
    match path {
        "/" | "/index.html" => request.respond(asset(INDEX_HTML, "text/html; charset=utf-8")),
        "/viewer.js" => request.respond(asset(VIEWER_JS, "text/javascript; charset=utf-8")),
        "/viewer.css" => request.respond(asset(VIEWER_CSS, "text/css; charset=utf-8")),
        "/events" => {
            let from = request
                .headers()
                .iter()
                .find(|h| h.field.equiv("Last-Event-ID"))
                .map(|h| Offsets::parse(h.value.as_str()))
                .unwrap_or_default();
            let mut out = request.into_writer();
            events::stream(&site.root, &mut *out, from, stop)
        }
        _ => match path.strip_prefix("/run/") {
            Some(rel) => match files::resolve(&site.root, rel) {
                Ok(file) => {
                    let kind = files::content_type(&file);
                    match std::fs::File::open(&file) {
                        Ok(f) => request.respond(headers(
                            Response::from_file(f),
                            &[
                                ("Content-Type", kind),
                                ("Cache-Control", "no-store"),
                                ("X-Content-Type-Options", "nosniff"),
                            ],
                        )),
                        Err(_) => request.respond(text(404, "not found")),
                    }
                }
                Err(Refusal::Outside) => request.respond(text(403, "outside the run directory")),
                Err(Refusal::Missing) => request.respond(text(404, "not found")),
            },
            None => request.respond(text(404, "not found")),
        },
    }
}

/// The `Host` a browser sends for the address served: a loopback server answers only to its
/// own loopback names, so that a page of another site cannot read it by DNS rebinding.
fn host_allowed(request: &Request, addr: SocketAddr) -> bool {
    if !addr.ip().is_loopback() {
        return true;
    }
    let Some(host) = request
        .headers()
        .iter()
        .find(|h| h.field.equiv("Host"))
        .map(|h| h.value.as_str().to_ascii_lowercase())
    else {
        return false;
    };
    let port = addr.port();
    [
        format!("127.0.0.1:{port}"),
        format!("localhost:{port}"),
        format!("[::1]:{port}"),
    ]
    .contains(&host)
}

fn asset(body: &'static str, kind: &'static str) -> Response<io::Cursor<Vec<u8>>> {
    headers(
        Response::from_data(body.as_bytes().to_vec()),
        &[
            ("Content-Type", kind),
            ("Cache-Control", "no-store"),
            (
                "Content-Security-Policy",
                "default-src 'self'; img-src 'self'; style-src 'self'",
            ),
        ],
    )
}

fn text(code: u16, body: &str) -> Response<io::Cursor<Vec<u8>>> {
    headers(
        Response::from_string(format!("{body}\n")).with_status_code(code),
        &[("Content-Type", "text/plain; charset=utf-8")],
    )
}

/// Adds the headers, all ASCII constants of this file (tiny_http refuses only non-ASCII).
fn headers<R: io::Read>(mut r: Response<R>, list: &[(&str, &str)]) -> Response<R> {
    for (name, value) in list {
        if let Ok(h) = Header::from_bytes(name.as_bytes(), value.as_bytes()) {
            r = r.with_header(h);
        }
    }
    r
}
