//! The vibration-api server: configuration → telemetry → bind → serve, with graceful shutdown.

use std::net::SocketAddr;
use std::process::ExitCode;
use std::time::Duration;
use tracing_subscriber::EnvFilter;
use vibration_api::api::{self, Config};

const USAGE: &str = "\
vibration-api: single-degree-of-freedom vibration analysis over HTTP/JSON

Usage: vibration-api [OPTIONS]

Options (each also as an environment variable; a flag wins):
  --host <ADDR>                 address to listen on      [HOST, default 127.0.0.1]
  --port <PORT>                 port to listen on         [PORT, default 8080]
  --max-body-bytes <N>          largest request body      [MAX_BODY_BYTES, default 1048576]
  --request-timeout-secs <S>    time limit per request    [REQUEST_TIMEOUT_SECS, default 30]
  --max-series-points <N>       samples in a series       [MAX_SERIES_POINTS, default 1000000]
  --max-sweep-points <N>        values in a sweep         [MAX_SWEEP_POINTS, default 100000]
  --max-table-pairs <N>         pairs in a force table    [MAX_TABLE_PAIRS, default 100000]
  --max-batch-items <N>         items in a batch          [MAX_BATCH_ITEMS, default 100]
  --heavy-concurrency <N>       large requests at once    [HEAVY_CONCURRENCY, default: CPUs]
  --heavy-threshold <N>         points that make a request large [HEAVY_THRESHOLD, default 20000]
  --cors-origins <LIST>         origins allowed to call from a browser, comma-separated
                                [CORS_ALLOWED_ORIGINS, default * (any, without credentials)]
  --openapi                     print the OpenAPI document and exit
  -h, --help                    print this help
  -V, --version                 print the version

Logging: RUST_LOG (e.g. RUST_LOG=debug), default info.
";

struct Settings {
    host: String,
    port: u16,
    config: Config,
}

fn parse_args() -> Result<Option<Settings>, String> {
    let env = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
    let mut host = env("HOST").unwrap_or_else(|| "127.0.0.1".to_string());
    let mut port = env("PORT");
    let mut body = env("MAX_BODY_BYTES");
    let mut timeout = env("REQUEST_TIMEOUT_SECS");
    let mut cors = env("CORS_ALLOWED_ORIGINS");
    const LIMITS: [(&str, &str); 6] = [
        ("--max-series-points", "MAX_SERIES_POINTS"),
        ("--max-sweep-points", "MAX_SWEEP_POINTS"),
        ("--max-table-pairs", "MAX_TABLE_PAIRS"),
        ("--max-batch-items", "MAX_BATCH_ITEMS"),
        ("--heavy-concurrency", "HEAVY_CONCURRENCY"),
        ("--heavy-threshold", "HEAVY_THRESHOLD"),
    ];
    let mut limits: Vec<Option<String>> = LIMITS.iter().map(|(_, var)| env(var)).collect();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) => (f.to_string(), Some(v.to_string())),
            None => (arg.clone(), None),
        };
        let mut value = || {
            inline
                .clone()
                .or_else(|| args.next())
                .ok_or(format!("{flag} needs a value"))
        };
        match flag.as_str() {
            "--host" => host = value()?,
            "--port" => port = Some(value()?),
            "--max-body-bytes" => body = Some(value()?),
            "--request-timeout-secs" => timeout = Some(value()?),
            "--cors-origins" => cors = Some(value()?),
            f if LIMITS.iter().any(|(flag, _)| *flag == f) => {
                let i = LIMITS.iter().position(|(flag, _)| *flag == f).unwrap_or(0);
                limits[i] = Some(value()?);
            }
            "--openapi" => {
                print!("{}", api::openapi_json());
                return Ok(None);
            }
            "-h" | "--help" => {
                print!("{USAGE}");
                return Ok(None);
            }
            "-V" | "--version" => {
                println!("vibration-api {}", env!("CARGO_PKG_VERSION"));
                return Ok(None);
            }
            other => return Err(format!("unknown option {other}\n\n{USAGE}")),
        }
    }
    let port = match port {
        Some(p) => p.parse().map_err(|_| format!("invalid port {p:?}"))?,
        None => 8080,
    };
    let mut config = Config::default();
    if let Some(b) = body {
        config.max_body_bytes = b.parse().map_err(|_| format!("invalid body limit {b:?}"))?;
    }
    if let Some(t) = timeout {
        let secs: f64 = t.parse().map_err(|_| format!("invalid timeout {t:?}"))?;
        if !(secs.is_finite() && secs > 0.0) {
            return Err(format!(
                "invalid timeout {t:?}: must be a positive number of seconds"
            ));
        }
        config.request_timeout = Duration::from_secs_f64(secs);
    }
    if let Some(c) = cors {
        config.cors = vibration_api::api::CorsOrigins::parse(&c)
            .map_err(|e| format!("--cors-origins / CORS_ALLOWED_ORIGINS: {e}"))?;
    }
    let mut numbers = [0u64; 6];
    for (i, ((flag, var), given)) in LIMITS.iter().zip(&limits).enumerate() {
        let default = match i {
            0 => config.limits.max_series_points,
            1 => config.limits.max_sweep_points,
            2 => config.limits.max_table_pairs as u64,
            3 => config.limits.max_batch_items as u64,
            4 => config.limits.heavy_concurrency as u64,
            _ => config.limits.heavy_threshold,
        };
        numbers[i] = match given {
            Some(v) => v
                .parse::<u64>()
                .ok()
                .filter(|n| *n > 0)
                .ok_or(format!("invalid {flag} / {var} {v:?}: a whole number > 0"))?,
            None => default,
        };
    }
    let [series, sweep, table, batch, heavy, threshold] = numbers;
    config.limits = vibration_api::api::Limits {
        max_series_points: series,
        max_sweep_points: sweep,
        max_table_pairs: table as usize,
        max_batch_items: batch as usize,
        heavy_concurrency: heavy as usize,
        heavy_threshold: threshold,
    };
    Ok(Some(Settings { host, port, config }))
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

#[tokio::main]
async fn main() -> ExitCode {
    let settings = match parse_args() {
        Ok(Some(s)) => s,
        Ok(None) => return ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("vibration-api: {e}");
            return ExitCode::from(2);
        }
    };
    // Colours only on a terminal: log files and collectors get plain text.
    tracing_subscriber::fmt()
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stdout()))
        .with_env_filter(
            EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info")),
        )
        .init();

    let addr = format!("{}:{}", settings.host, settings.port);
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
        max_body_bytes = settings.config.max_body_bytes,
        request_timeout_s = settings.config.request_timeout.as_secs_f64(),
        limits = ?settings.config.limits,
        "vibration-api {} listening", env!("CARGO_PKG_VERSION")
    );
    let app = api::router(&settings.config);
    // Small answers go out at once rather than waiting on Nagle's algorithm.
    let listener = axum::serve::ListenerExt::tap_io(listener, |tcp| {
        if let Err(e) = tcp.set_nodelay(true) {
            tracing::debug!(error = %e, "cannot set TCP_NODELAY");
        }
    });
    if let Err(e) = axum::serve(listener, app)
        .with_graceful_shutdown(shutdown_signal())
        .await
    {
        tracing::error!(error = %e, "server error");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
