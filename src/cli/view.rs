//! `sous view RUN_DIR [--port P] [--bind ADDR]`: serves the page that replays a run in the
//! browser until SIGINT or SIGTERM (exit 130 or 143). `sous run --view` serves the same page
//! while the mission runs ([`Serve`]).

use std::net::IpAddr;
use std::path::PathBuf;
use std::time::Duration;

use sous::view::ViewServer;

use super::{interrupt, CliResult, Outcome};

/// Where the viewer listens; shared by `sous view` and `sous run --view`.
#[derive(clap::Args, Clone, Debug)]
pub struct Serve {
    /// The viewer's port (0: a free one, printed) [default: 8765].
    #[arg(long)]
    pub port: Option<u16>,
    /// The address to listen on. The default serves only this machine; another address lets
    /// anyone who can reach it read the run's files [default: 127.0.0.1].
    #[arg(long)]
    pub bind: Option<IpAddr>,
}

impl Serve {
    pub fn port(&self) -> u16 {
        self.port.unwrap_or(8765)
    }

    pub fn bind(&self) -> IpAddr {
        self.bind.unwrap_or(std::net::Ipv4Addr::LOCALHOST.into())
    }

    /// Whether `--port` or `--bind` was given.
    pub fn given(&self) -> bool {
        self.port.is_some() || self.bind.is_some()
    }
}

#[derive(clap::Args)]
pub struct Args {
    /// A run's output directory (what `sous run` wrote: tree.json, trace.jsonl, …).
    pub run_dir: PathBuf,
    #[command(flatten)]
    pub serve: Serve,
}

pub fn run(args: &Args) -> CliResult {
    interrupt::install()?;
    let server = match ViewServer::start(&args.run_dir, args.serve.bind(), args.serve.port()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(Outcome::Failed);
        }
    };
    eprintln!(
        "viewing {} at {} (Ctrl-C to stop)",
        args.run_dir.display(),
        server.url()
    );
    while interrupt::requested().is_none() {
        std::thread::sleep(Duration::from_millis(100));
    }
    drop(server);
    Ok(Outcome::Ok)
}
