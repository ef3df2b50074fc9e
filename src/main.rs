//! The vibration-api server: configuration → telemetry → bind → serve, with a bounded drain.

mod malloc;

use clap::Parser;
use std::net::SocketAddr;
use std::process::ExitCode;
use std::time::Duration;
use tracing_subscriber::EnvFilter;
use vibration_api::api::transport::serve::{self, ConnLimits};
use vibration_api::api::{self, Config, CorsOrigins, FrameAncestors, Limits};

/// How log lines are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum LogFormat {
    // Human-readable lines. (Plain comments: a documented value would switch --help to its
    // long form.)
    Text,
    // One JSON object a line.
    Json,
}

/// Log lines waiting for the log thread at most; past it a line is dropped and counted.
const LOG_QUEUE_LINES: usize = 65_536;

/// Single-degree-of-freedom vibration analysis over HTTP/JSON.
///
/// Every option can also be set by the environment variable shown; a flag wins. Logging:
/// RUST_LOG (e.g. RUST_LOG=debug), default info.
#[derive(Parser, Debug)]
#[command(name = "vibration-api", version, about, long_about = None)]
struct Args {
    /// Address to listen on.
    #[arg(long, env = "HOST", default_value = "127.0.0.1")]
    host: String,
    /// Port to listen on.
    #[arg(long, env = "PORT", default_value_t = 8080)]
    port: u16,
    /// Largest request body, bytes (the routes that take tables take at least 8 MiB:
    /// transient-response, shock-response-spectrum, vibration-severity, identify,
    /// damage-spectrum; 48 MiB for a million-sample record: spectral-density,
    /// fatigue-damage; and 96 MiB for two of them: frf).
    #[arg(long, env = "MAX_BODY_BYTES", default_value_t = api::DEFAULT_MAX_BODY_BYTES)]
    max_body_bytes: usize,
    /// Time limit to answer one request, s (then 503).
    #[arg(long, env = "REQUEST_TIMEOUT_SECS", default_value_t = api::DEFAULT_REQUEST_TIMEOUT.as_secs_f64(), value_parser = seconds)]
    request_timeout_secs: f64,
    /// Samples in a series.
    #[arg(long, env = "MAX_SERIES_POINTS", default_value_t = Limits::default().max_series_points, value_parser = positive::<u64>)]
    max_series_points: u64,
    /// Values in a sweep.
    #[arg(long, env = "MAX_SWEEP_POINTS", default_value_t = Limits::default().max_sweep_points, value_parser = positive::<u64>)]
    max_sweep_points: u64,
    /// Pairs in a force table.
    #[arg(long, env = "MAX_TABLE_PAIRS", default_value_t = Limits::default().max_table_pairs, value_parser = positive::<usize>)]
    max_table_pairs: usize,
    /// Items in a batch.
    #[arg(long, env = "MAX_BATCH_ITEMS", default_value_t = Limits::default().max_batch_items, value_parser = positive::<usize>)]
    max_batch_items: usize,
    /// Large requests computed at once [default: the number of CPUs].
    #[arg(long, env = "HEAVY_CONCURRENCY", value_parser = positive::<usize>)]
    heavy_concurrency: Option<usize>,
    /// Estimated points (samples, sweep values, evaluations) that make a request large.
    #[arg(long, env = "HEAVY_THRESHOLD", default_value_t = Limits::default().heavy_threshold, value_parser = positive::<u64>)]
    heavy_threshold: u64,
    /// Estimated points (samples, sweep values, evaluations) a GET may cost: above it, a GET
    /// is refused (422) and the same request is taken as a POST.
    #[arg(long, env = "MAX_GET_COST", default_value_t = Limits::default().max_get_cost, value_parser = positive::<u64>)]
    max_get_cost: u64,
    /// Origins allowed to call from a browser, comma-separated, or * for any (without
    /// credentials).
    #[arg(long, env = "CORS_ALLOWED_ORIGINS", default_value = "*", value_parser = CorsOrigins::parse)]
    cors_origins: CorsOrigins,
    /// Pages that may frame the playground and the /embed views (CSP frame-ancestors): 'self',
    /// *, or a comma-separated list of origins.
    #[arg(long, env = "FRAME_ANCESTORS", default_value = "'self'", value_parser = FrameAncestors::parse)]
    frame_ancestors: FrameAncestors,
    /// Time to receive a request's headers, s (from the connection's opening, or from the
    /// first byte of a later request).
    #[arg(long, env = "HEADER_READ_TIMEOUT_SECS", default_value_t = ConnLimits::default().header_read_timeout.as_secs_f64(), value_parser = seconds)]
    header_read_timeout_secs: f64,
    /// Time to receive a request's whole body, s (then 408).
    #[arg(long, env = "BODY_READ_TIMEOUT_SECS", default_value_t = ConnLimits::default().body_read_timeout.as_secs_f64(), value_parser = seconds)]
    body_read_timeout_secs: f64,
    /// Time an idle connection is kept open for the next request, s.
    #[arg(long, env = "KEEP_ALIVE_TIMEOUT_SECS", default_value_t = ConnLimits::default().keep_alive_timeout.as_secs_f64(), value_parser = seconds)]
    keep_alive_timeout_secs: f64,
    /// Time a client may take none of a pending answer before it is dropped, s.
    #[arg(long, env = "WRITE_TIMEOUT_SECS", default_value_t = ConnLimits::default().write_timeout.as_secs_f64(), value_parser = seconds)]
    write_timeout_secs: f64,
    /// Connections open at once; at the cap the oldest idle one is closed for a new one.
    #[arg(long, env = "MAX_CONNECTIONS", default_value_t = ConnLimits::default().max_connections, value_parser = positive::<usize>)]
    max_connections: usize,
    /// Time given to in-flight requests after SIGTERM or Ctrl-C, s; then the process exits.
    #[arg(long, env = "DRAIN_TIMEOUT_SECS", default_value_t = ConnLimits::default().drain_timeout.as_secs_f64(), value_parser = seconds)]
    drain_timeout_secs: f64,
    /// Log lines as text or as JSON lines (for log shippers); written by a thread of their
    /// own, what overflows its queue counted in /metrics (log_lines_dropped_total).
    #[arg(long, env = "LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    log_format: LogFormat,
    /// Print the OpenAPI document and exit.
    #[arg(long)]
    openapi: bool,
}

/// A positive, finite number of seconds.
fn seconds(text: &str) -> Result<f64, String> {
    let secs: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    if secs.is_finite() && secs > 0.0 && secs < 1e9 {
        Ok(secs)
    } else {
        Err(format!(
            "{text:?}: must be a positive number of seconds (below 1e9)"
        ))
    }
}

/// A whole number greater than 0.
fn positive<T: std::str::FromStr + PartialOrd + Default>(text: &str) -> Result<T, String> {
    text.trim()
        .parse::<T>()
        .ok()
        .filter(|n| *n > T::default())
        .ok_or(format!("{text:?}: expected a whole number greater than 0"))
}

impl Args {
    fn config(&self) -> Config {
        let defaults = Limits::default();
        Config {
            max_body_bytes: self.max_body_bytes,
            request_timeout: Duration::from_secs_f64(self.request_timeout_secs),
            limits: Limits {
                max_series_points: self.max_series_points,
                max_sweep_points: self.max_sweep_points,
                max_table_pairs: self.max_table_pairs,
                max_batch_items: self.max_batch_items,
                heavy_concurrency: self.heavy_concurrency.unwrap_or(defaults.heavy_concurrency),
                heavy_threshold: self.heavy_threshold,
                max_get_cost: self.max_get_cost,
            },
            cors: self.cors_origins.clone(),
            frame_ancestors: self.frame_ancestors.clone(),
            connections: ConnLimits {
                header_read_timeout: Duration::from_secs_f64(self.header_read_timeout_secs),
                keep_alive_timeout: Duration::from_secs_f64(self.keep_alive_timeout_secs),
                write_timeout: Duration::from_secs_f64(self.write_timeout_secs),
                body_read_timeout: Duration::from_secs_f64(self.body_read_timeout_secs),
                max_connections: self.max_connections,
                drain_timeout: Duration::from_secs_f64(self.drain_timeout_secs),
            },
        }
    }
}

async fn shutdown_signal() {
    let ctrl_c = async {
        if let Err(e) = tokio::signal::ctrl_c().await {
            tracing::error!(error = %e, "cannot listen for Ctrl-C");
            std::future::pending::<()>().await;
        }
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(e) => {
                tracing::error!(error = %e, "cannot listen for SIGTERM");
                std::future::pending::<()>().await;
            }
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {},
        () = terminate => {},
    }
    tracing::info!("shutting down: finishing in-flight requests");
}

async fn run(args: Args) -> ExitCode {
    let config = args.config();
    let addr = format!("{}:{}", args.host, args.port);
    let listener = match tokio::net::TcpListener::bind(&addr).await {
        Ok(l) => l,
        Err(e) => {
            tracing::error!(error = %e, %addr, "cannot bind");
            return ExitCode::FAILURE;
        }
    };
    let local: Option<SocketAddr> = listener.local_addr().ok();
    tracing::info!(
        address = ?local,
        max_body_bytes = config.max_body_bytes,
        request_timeout_s = config.request_timeout.as_secs_f64(),
        limits = ?config.limits,
        connections = ?config.connections,
        "vibration-api {} listening", env!("CARGO_PKG_VERSION")
    );
    let app = api::router(&config);
    serve::serve(listener, app, config.connections, shutdown_signal()).await;
    ExitCode::SUCCESS
}

fn main() -> ExitCode {
    malloc::tune_malloc();
    let args = Args::parse();
    if args.openapi {
        print!("{}", api::openapi_json());
        return ExitCode::SUCCESS;
    }
    // Lines are formatted on the thread that logs and written to stdout by a thread of their
    // own, so that a slow stdout (a pipe, a collector) never blocks a request; a full queue
    // drops the line and counts it (/metrics). The guard flushes what is queued at exit.
    let (writer, _log_guard) = tracing_appender::non_blocking::NonBlockingBuilder::default()
        .lossy(true)
        .buffered_lines_limit(LOG_QUEUE_LINES)
        .thread_name("log-writer")
        .finish(std::io::stdout());
    api::observe::count_dropped_log_lines(writer.error_counter());
    // Access lines are formatted by their own thread, as the others look, into the same queue.
    api::observe::write_access_lines_to(
        writer.clone(),
        match args.log_format {
            LogFormat::Text => api::observe::LineFormat::Text,
            LogFormat::Json => api::observe::LineFormat::Json,
        },
    );
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    let logs = tracing_subscriber::fmt()
        .with_writer(writer)
        .with_env_filter(filter);
    match args.log_format {
        // Colours only on a terminal: log files and collectors get plain text.
        LogFormat::Text => logs
            .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stdout()))
            .init(),
        LogFormat::Json => logs.json().init(),
    }
    // Computations below the heavy threshold are not gated one by one; the blocking pool is
    // what bounds how many run at once (the rest wait in its queue, holding only their inputs).
    let cpus = std::thread::available_parallelism().map_or(2, |n| n.get());
    let heavy = args.heavy_concurrency.unwrap_or(cpus);
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .max_blocking_threads(4 * cpus + heavy)
        .build()
    {
        Ok(rt) => rt,
        Err(e) => {
            tracing::error!(error = %e, "cannot start the runtime");
            return ExitCode::FAILURE;
        }
    };
    let code = runtime.block_on(run(args));
    // Computations still running past the drain deadline were told to stop when their
    // requests were dropped; the process does not wait on them for long.
    runtime.shutdown_timeout(Duration::from_secs(1));
    api::observe::flush_access_log(Duration::from_secs(1));
    tracing::info!("stopped");
    code
}
