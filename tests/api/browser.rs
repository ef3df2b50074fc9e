//! The playground page end to end in headless Chromium: load it, fill a form, submit, see the
//! plot, and no console errors.
//!
//! Chromium is driven through its DevTools protocol over `--remote-debugging-pipe` (JSON
//! messages ending in NUL on file descriptors 3 and 4), so no browser download, driver or
//! WebSocket library is needed: only Debian's `chromium`, which `.ci/run` installs. Without
//! a browser the test fails under CI (`CI` set) and says so loudly elsewhere.

// Chromium's DevTools pipe is fds 3 and 4 of its process: set up with dup2 between fork and
// exec, which std does not offer safely. Test code only.
#![allow(unsafe_code)]

use crate::helpers::spawn_app;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Write};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

const WAIT: Duration = Duration::from_secs(60);

/// The playground is not running a request (Run is disabled while one is under way: a test
/// that clicks it must wait, as a person would).
const IDLE: &str = "!document.getElementById('run').disabled";

fn find_browser() -> Option<String> {
    if let Ok(path) = std::env::var("CHROMIUM") {
        return Some(path);
    }
    let dirs = std::env::var("PATH").unwrap_or_default();
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .flat_map(|name| dirs.split(':').map(move |d| format!("{d}/{name}")))
        .find(|p| std::path::Path::new(p).is_file())
}

unsafe extern "C" {
    fn dup2(old: i32, new: i32) -> i32;
    fn fcntl(fd: i32, cmd: i32, ...) -> i32;
}
const F_DUPFD: i32 = 0;

/// A browser and its DevTools session on one page.
struct Browser {
    child: Child,
    to: std::io::PipeWriter,
    from: mpsc::Receiver<Value>,
    next_id: u64,
    session: Option<String>,
    /// Console errors, exceptions and error log entries, as text.
    errors: Vec<String>,
    profile: std::path::PathBuf,
}

impl Browser {
    fn launch(path: &str) -> Browser {
        let (command_read, command_write) = std::io::pipe().expect("pipe");
        let (event_read, event_write) = std::io::pipe().expect("pipe");
        let (cr, ew) = (command_read.as_raw_fd(), event_write.as_raw_fd());
        // A profile of its own per browser: Chromium refuses a profile already in use.
        static LAUNCHED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = LAUNCHED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let profile =
            std::env::temp_dir().join(format!("vibration-api-chromium-{}-{n}", std::process::id()));
        let mut command = Command::new(path);
        command
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-dev-shm-usage",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-default-apps",
                "--disable-extensions",
                "--disable-sync",
                "--no-first-run",
                "--mute-audio",
                "--remote-debugging-pipe",
                "about:blank",
            ])
            .arg(format!("--user-data-dir={}", profile.display()))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        // SAFETY: between fork and exec only async-signal-safe calls: fcntl and dup2 put the
        // pipe ends on the descriptors 3 (commands) and 4 (answers) where Chromium expects
        // them, going through descriptors ≥ 10 so that neither end is overwritten.
        unsafe {
            command.pre_exec(move || {
                let (a, b) = (fcntl(cr, F_DUPFD, 10), fcntl(ew, F_DUPFD, 10));
                if a < 0 || b < 0 || dup2(a, 3) < 0 || dup2(b, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = command.spawn().expect("chromium starts");
        drop(command_read);
        drop(event_write);
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(event_read);
            let mut message = Vec::new();
            while reader.read_until(0, &mut message).is_ok_and(|n| n > 0) {
                message.pop();
                if let Ok(v) = serde_json::from_slice::<Value>(&message)
                    && tx.send(v).is_err()
                {
                    break;
                }
                message.clear();
            }
        });
        Browser {
            child,
            to: command_write,
            from: rx,
            next_id: 0,
            session: None,
            errors: Vec::new(),
            profile,
        }
    }

    /// A browser with one page open at `url`, its console and log watched.
    fn open(path: &str, url: &str) -> Browser {
        let mut b = Browser::launch(path);
        let target = b.call("Target.createTarget", json!({"url": "about:blank"}));
        let attached = b.call(
            "Target.attachToTarget",
            json!({"targetId": target["targetId"], "flatten": true}),
        );
        b.session = attached["sessionId"].as_str().map(str::to_string);
        for domain in ["Runtime.enable", "Log.enable", "Page.enable"] {
            b.call(domain, json!({}));
        }
        b.call("Page.navigate", json!({"url": url}));
        b
    }

    /// Sends a command and waits for its result, recording the events met on the way.
    fn call(&mut self, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({"id": id, "method": method, "params": params});
        if let Some(s) = &self.session {
            message["sessionId"] = Value::from(s.clone());
        }
        let mut bytes = serde_json::to_vec(&message).expect("json");
        bytes.push(0);
        self.to.write_all(&bytes).expect("chromium reads commands");
        let deadline = Instant::now() + WAIT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let msg = self
                .from
                .recv_timeout(left)
                .unwrap_or_else(|_| panic!("no answer to {method} in {WAIT:?}"));
            if msg["id"] == id {
                assert!(msg.get("error").is_none(), "{method} failed: {msg}");
                return msg["result"].clone();
            }
            self.record(&msg);
        }
    }

    fn record(&mut self, msg: &Value) {
        let p = &msg["params"];
        match msg["method"].as_str() {
            Some("Runtime.consoleAPICalled") if p["type"] == "error" => {
                self.errors.push(format!("console.error: {}", p["args"]));
            }
            Some("Runtime.exceptionThrown") => {
                self.errors
                    .push(format!("exception: {}", p["exceptionDetails"]));
            }
            Some("Log.entryAdded") if p["entry"]["level"] == "error" => {
                self.errors.push(format!(
                    "log ({}): {}",
                    p["entry"]["source"], p["entry"]["text"]
                ));
            }
            _ => {}
        }
    }

    /// Evaluates an expression in the page (awaiting a promise) and returns its value.
    fn eval(&mut self, expression: &str) -> Value {
        let r = self.call(
            "Runtime.evaluate",
            json!({"expression": expression, "returnByValue": true, "awaitPromise": true}),
        );
        assert!(
            r.get("exceptionDetails").is_none(),
            "{expression} threw: {}",
            r["exceptionDetails"]
        );
        r["result"]["value"].clone()
    }

    /// Waits until an expression is true in the page.
    fn wait_for(&mut self, expression: &str) {
        let deadline = Instant::now() + WAIT;
        while self.eval(expression) != Value::Bool(true) {
            assert!(
                Instant::now() < deadline,
                "{expression} still false after {WAIT:?}; status: {}",
                self.eval("document.getElementById('status')?.textContent")
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.profile);
    }
}

/// The browser, or `None` (with a loud message) where there is none and this is not CI.
fn browser_or_skip(test: &str) -> Option<String> {
    let found = find_browser();
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "no chromium on PATH: CI must install it (apt-get install chromium)"
        );
        eprintln!("\n*** NOT RUN: {test} needs chromium (apt-get install chromium) ***\n");
    }
    found
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_playground_runs_an_analysis_and_shows_its_plot_in_chromium() {
    let Some(path) = browser_or_skip("the playground test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || drive(&path, &base))
        .await
        .expect("the browser test ran");
}

/// A 1,000,000-sample answer (85 MB) never freezes the playground: while it arrives, is read and
/// is plotted, no task of the page's thread takes 200 ms (the Long Tasks API: what an input
/// waits behind), and a 10 ms timer never waits a second (its longest gap also counts the
/// machine's other work: on 2 cores, the server computing the same million samples again for the
/// figure and the other browsers of the suite took it from 67 to 301 ms while the page's
/// longest task stayed at 52–105 ms); Run is disabled with the bytes received beside it; the old
/// results are cleared; the answer is shown as a bounded digest with its size and a download of
/// all of it; and Cancel stops a request under way.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_million_sample_answer_never_freezes_the_playground() {
    let Some(path) = browser_or_skip("the large-answer playground test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || large_answer(&path, &base))
        .await
        .expect("the browser test ran");
}

/// Since the page's `watch` started: its timer's longest gap, and its longest task (0 when none
/// took 50 ms, the Long Tasks API's threshold), ms.
fn stalls(b: &mut Browser) -> (f64, f64) {
    let gap = b.eval("window.gap").as_f64().expect("a number");
    let longest = b
        .eval("Math.max(0, ...window.tasks)")
        .as_f64()
        .expect("a number");
    (gap, longest)
}

fn large_answer(path: &str, base: &str) {
    let mut b = Browser::open(path, &format!("{base}/#analysis=transient-response"));
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    let el = |id: &str, what: &str| format!("document.getElementById('{id}').{what}");
    assert_eq!(
        b.eval(&el("key-results", "hidden")),
        false,
        "the example's results"
    );
    // The page's event loop, watched from inside: the longest gap between ticks of a 10 ms timer.
    let watch = "window.tasks = []; if (!window.longs) { window.longs = new PerformanceObserver(l => \
                 window.tasks.push(...l.getEntries().map(e => Math.round(e.duration)))); \
                 window.longs.observe({type: 'longtask'}); } \
                 window.gap = 0; window.last = performance.now(); clearInterval(window.ticks); \
                 window.ticks = setInterval(() => { const t = performance.now(); \
                 window.gap = Math.max(window.gap, t - window.last); window.last = t; }, 10); true";
    b.eval(watch);
    b.wait_for(IDLE);
    b.eval(
        "document.getElementById('f-samples-points').value = '1000000'; \
         document.getElementById('run').click(); true",
    );
    assert_eq!(
        b.eval(&el("run", "disabled")),
        true,
        "Run disabled while it runs"
    );
    assert_eq!(b.eval(&el("cancel", "hidden")), false, "Cancel offered");
    assert_eq!(
        b.eval(&el("answer", "textContent")),
        "",
        "the old answer cleared"
    );
    assert_eq!(
        b.eval(&el("key-results", "hidden")),
        true,
        "the old results cleared"
    );
    assert_eq!(
        b.eval(&el("plot-box", "hidden")),
        true,
        "the old plot cleared"
    );
    b.wait_for("/receiving… [0-9.]+ MB/.test(document.getElementById('progress').textContent)");
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    // Then its plot: the figure (each line reduced by the service) drawn, and Run enabled again.
    b.wait_for(IDLE);
    assert_eq!(
        b.eval(&el("plot", "dataset.state")),
        "loaded",
        "its plot drawn"
    );
    let (gap, longest) = stalls(&mut b);
    eprintln!(
        "while a 1,000,000-sample answer arrived and was plotted: the page's longest task \
         {longest:.0} ms, its timer's longest gap {gap:.0} ms"
    );
    assert!(
        longest < 200.0 && gap < 1000.0,
        "a task of {longest:.0} ms (the timer's gap {gap:.0} ms) while a 1,000,000-sample answer \
         arrived, was read and plotted"
    );
    let shown = b.eval(&el("answer", "textContent.length")).as_u64();
    assert!(
        shown.is_some_and(|n| (1_000..100_000).contains(&n)),
        "the answer is shown as a bounded digest: {shown:?} characters"
    );
    let digest = b.eval(&el("answer", "textContent")).to_string();
    assert!(digest.contains("more"), "the digest says what it cut");
    let size = b.eval(&el("answer-size", "textContent"));
    assert!(
        size.as_str().is_some_and(|s| s.ends_with(" MB")),
        "the answer's size: {size}"
    );
    assert_eq!(b.eval(&el("download-json", "hidden")), false);
    assert_eq!(
        b.eval(&el("download-json", "href.startsWith('blob:')")),
        true,
        "all of the answer to download"
    );
    assert_eq!(
        b.eval(&el("key-results", "hidden")),
        false,
        "its results shown"
    );
    assert_eq!(b.eval(&el("run", "disabled")), false, "Run enabled again");
    assert_eq!(b.eval(&el("cancel", "hidden")), true);
    assert_eq!(b.eval(&el("progress", "textContent")), "");

    // Cancel, while the next large answer is on its way.
    b.eval(watch);
    b.wait_for(IDLE);
    b.eval("document.getElementById('run').click(); true");
    b.wait_for("document.getElementById('progress').textContent !== ''");
    b.eval("document.getElementById('cancel').click(); true");
    b.wait_for("document.getElementById('status').textContent === 'Cancelled'");
    assert_eq!(
        b.eval(&el("run", "disabled")),
        false,
        "Run enabled after Cancel"
    );
    assert_eq!(b.eval(&el("cancel", "hidden")), true);
    assert_eq!(
        b.eval(&el("answer", "textContent")),
        "",
        "nothing half-shown"
    );
    let (gap, longest) = stalls(&mut b);
    assert!(
        longest < 200.0 && gap < 1000.0,
        "a task of {longest:.0} ms (the timer's gap {gap:.0} ms) around a cancel"
    );
    assert!(b.errors.is_empty(), "errors in the page: {:?}", b.errors);
}

/// The playground's plots answer the pointer (uPlot on the service's `format=figure`): hovering
/// reads the values under the cursor into the legend — the amplitude there is the closed form's
/// at the frequency read, within the rounding of the four digits shown; dragging zooms both
/// panels to the same frequencies; a double-click returns; the log switch makes the frequency
/// axis linear.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_playground_plots_read_zoom_and_switch_axes() {
    let Some(path) = browser_or_skip("the interactive plot test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || interactive_plot(&path, &base))
        .await
        .expect("the browser test ran");
}

/// Where panel `n`'s plotting area is on the page: left, top, width, height (CSS px).
fn plot_area(b: &mut Browser, n: usize) -> (f64, f64, f64, f64) {
    let r = b.eval(&format!(
        "(() => {{ const o = document.querySelectorAll('#plot .u-over')[{n}]; \
         o.scrollIntoView({{block: 'center'}}); const r = o.getBoundingClientRect(); \
         return [r.left, r.top, r.width, r.height]; }})()"
    ));
    let v = |i: usize| r[i].as_f64().expect("a number");
    (v(0), v(1), v(2), v(3))
}

fn mouse(b: &mut Browser, kind: &str, (x, y): (f64, f64), clicks: u32) {
    b.call(
        "Input.dispatchMouseEvent",
        json!({"type": kind, "x": x, "y": y, "button": if kind == "mouseMoved" { "none" } else { "left" },
               "buttons": if kind == "mouseReleased" || kind == "mouseMoved" { 0 } else { 1 }, "clickCount": clicks}),
    );
}

/// The legend's readout of panel `n` after the pointer moved to `fraction` of its width, at
/// mid-height: (x, first line's y).
fn readout(b: &mut Browser, n: usize, fraction: f64) -> (f64, f64) {
    let (left, top, width, height) = plot_area(b, n);
    mouse(
        b,
        "mouseMoved",
        (left + fraction * width, top + height / 2.0),
        0,
    );
    // uPlot writes the readout on the next frame.
    b.eval(
        "new Promise(done => requestAnimationFrame(() => requestAnimationFrame(() => done(true))))",
    );
    let values = format!(
        "document.querySelectorAll('#plot .figure-panel')[{n}].querySelectorAll('.u-legend .u-value')"
    );
    b.wait_for(&format!(
        "[...{values}].every(v => /[0-9]/.test(v.textContent))"
    ));
    let read = |b: &mut Browser, i: usize| -> f64 {
        let text = b.eval(&format!("{values}[{i}].textContent"));
        text.as_str()
            .and_then(|t| t.parse().ok())
            .unwrap_or_else(|| panic!("the readout {text} is not a number"))
    };
    (read(b, 0), read(b, 1))
}

fn interactive_plot(path: &str, base: &str) {
    let mut b = Browser::open(path, &format!("{base}/#analysis=forced-response"));
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for("document.getElementById('plot').dataset.state === 'loaded'");
    assert_eq!(
        b.eval("document.querySelectorAll('#plot .figure-panel').length"),
        2,
        "amplitude and phase"
    );
    // The example: 10 kg, 1000 N/m, ζ = 0.05, 10 N, swept 0.1–10 Hz on log axes.
    let amplitude = |f: f64| {
        let r = f / (1000.0f64 / 10.0).sqrt() * std::f64::consts::TAU;
        10.0 / 1000.0 / ((1.0 - r * r).powi(2) + (0.1 * r).powi(2)).sqrt()
    };
    let (f, a) = readout(&mut b, 0, 0.5);
    assert!(
        (0.9..1.11).contains(&f),
        "the middle of 0.1–10 Hz on a log axis: {f}"
    );
    assert!(
        (a / amplitude(f) - 1.0).abs() < 2e-3,
        "the amplitude read at {f} Hz: {a}, the closed form {}",
        amplitude(f)
    );
    // Drag across the upper panel from a quarter to a half of its width: both panels zoom to
    // about 0.32–1 Hz.
    let (left, top, width, height) = plot_area(&mut b, 0);
    let y = top + height / 2.0;
    mouse(&mut b, "mouseMoved", (left + 0.25 * width, y), 0);
    mouse(&mut b, "mousePressed", (left + 0.25 * width, y), 1);
    mouse(&mut b, "mouseMoved", (left + 0.375 * width, y + 2.0), 0);
    mouse(&mut b, "mouseMoved", (left + 0.5 * width, y + 2.0), 0);
    mouse(&mut b, "mouseReleased", (left + 0.5 * width, y + 2.0), 1);
    for panel in [0, 1] {
        let (from, _) = readout(&mut b, panel, 0.002);
        let (to, _) = readout(&mut b, panel, 0.998);
        assert!(
            (0.28..0.36).contains(&from) && (0.9..1.1).contains(&to),
            "panel {panel} zoomed to {from}–{to} Hz"
        );
    }
    // A double-click returns to the whole sweep.
    let (left, top, width, height) = plot_area(&mut b, 0);
    let middle = (left + width / 2.0, top + height / 2.0);
    mouse(&mut b, "mousePressed", middle, 1);
    mouse(&mut b, "mouseReleased", middle, 1);
    mouse(&mut b, "mousePressed", middle, 2);
    mouse(&mut b, "mouseReleased", middle, 2);
    let (from, _) = readout(&mut b, 1, 0.002);
    assert!((0.09..0.11).contains(&from), "back to 0.1 Hz: {from}");
    // A linear frequency axis: its middle is 5 Hz.
    b.eval(
        "(() => { const box = [...document.querySelectorAll('#plot .figure-controls label')] \
         .find(l => l.textContent.includes('log frequency')).querySelector('input'); \
         box.click(); return true; })()",
    );
    let (f, a) = readout(&mut b, 0, 0.5);
    assert!(
        (4.8..5.3).contains(&f),
        "the middle of 0.1–10 Hz on a linear axis: {f}"
    );
    assert!((a / amplitude(f) - 1.0).abs() < 2e-3, "{a} at {f} Hz");
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);
}

/// On a phone (390 CSS px) the page fits its width, header included; the answer can be
/// downloaded as JSON, CSV, SVG and Arrow; a copy button says it copied, also where the
/// clipboard API is missing; an analysis without a plot has no "Embed the plot"; status
/// changes are announced and a field's error is tied to its box; `/docs` has a phone's
/// viewport and a link back.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_playground_downloads_copies_and_fits_a_phone() {
    let Some(path) = browser_or_skip("the phone and downloads playground test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || phone_and_downloads(&path, &base))
        .await
        .expect("the browser test ran");
}

/// No horizontal scrolling at the page's width, and every child of `selector` inside it.
const FITS: &str = "document.documentElement.scrollWidth <= window.innerWidth";

fn phone_and_downloads(path: &str, base: &str) {
    let mut b = Browser::open(path, &format!("{base}/"));
    b.call(
        "Emulation.setDeviceMetricsOverride",
        json!({"width": 390, "height": 844, "deviceScaleFactor": 2, "mobile": true}),
    );
    b.call("Page.reload", json!({}));
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    assert_eq!(b.eval("window.innerWidth"), 390);
    assert_eq!(
        b.eval(FITS),
        true,
        "the playground scrolls sideways on a phone"
    );
    assert_eq!(
        b.eval(
            "[...document.querySelectorAll('header > *')].every(e => \
             e.getBoundingClientRect().right <= window.innerWidth)"
        ),
        true,
        "the header wraps on a phone"
    );
    assert_eq!(
        b.eval("document.getElementById('status').getAttribute('aria-live')"),
        "polite"
    );

    // Downloads: the JSON as received, the other formats from the same URL; each answers.
    assert_eq!(
        b.eval("document.getElementById('embed-heading').textContent"),
        "Embed the plot"
    );
    for (format, mime) in [
        ("json", "application/json"),
        ("csv", "text/csv"),
        ("svg", "image/svg+xml"),
        ("arrow", "application/vnd.apache.arrow.stream"),
    ] {
        let link = format!("document.getElementById('download-{format}')");
        assert_eq!(b.eval(&format!("{link}.hidden")), false, "{format} offered");
        let name = b.eval(&format!("{link}.download"));
        assert!(
            name.as_str()
                .is_some_and(|n| n.starts_with("forced-response.")),
            "{format}: {name}"
        );
        if format == "json" {
            // The bytes received, kept (the page's CSP keeps it from fetching blob: URLs).
            assert_eq!(b.eval(&format!("{link}.href.startsWith('blob:')")), true);
            continue;
        }
        let fetched = b.eval(&format!(
            "fetch({link}.href).then(r => r.status + ' ' + r.headers.get('content-type'))"
        ));
        assert!(
            fetched
                .as_str()
                .is_some_and(|f| f.starts_with(&format!("200 {mime}"))),
            "{format}: {fetched}"
        );
    }

    // Copy: feedback on the button, with the clipboard API and without it.
    let button = "document.querySelector('[data-copy=\"curl\"]')";
    b.eval(&format!("{button}.click(); true"));
    b.wait_for(&format!("{button}.textContent !== 'Copy'"));
    let said = b.eval(&format!("{button}.textContent"));
    assert!(
        ["Copied", "Selected: press Ctrl+C"].contains(&said.as_str().unwrap_or_default()),
        "{said}"
    );
    b.wait_for(&format!("{button}.textContent === 'Copy'"));
    b.eval(&format!(
        "Object.defineProperty(navigator, 'clipboard', {{ value: undefined }}); {button}.click(); true"
    ));
    b.wait_for(&format!("{button}.textContent !== 'Copy'"));
    let said = b.eval(&format!("{button}.textContent"));
    assert!(
        ["Copied", "Selected: press Ctrl+C"].contains(&said.as_str().unwrap_or_default()),
        "without the clipboard API: {said}"
    );
    let selected = b.eval("window.getSelection().toString()");
    assert!(
        selected
            .as_str()
            .is_some_and(|s| s.starts_with("curl -s -X POST")),
        "the snippet selected for the fallback: {selected}"
    );

    // A field's error, tied to its box.
    b.wait_for(IDLE);
    b.eval(
        "document.querySelector('[name=\"system.mass\"]').value = '-2 kg'; \
         document.getElementById('run').click(); true",
    );
    b.wait_for("document.getElementById('status').textContent.startsWith('422')");
    let input = "document.querySelector('[name=\"system.mass\"]')";
    assert_eq!(
        b.eval(&format!("{input}.getAttribute('aria-invalid')")),
        "true"
    );
    let described = b.eval(&format!(
        "document.getElementById({input}.getAttribute('aria-describedby')).textContent"
    ));
    assert!(
        described.as_str().is_some_and(|d| d.contains("-2")),
        "the error tied to the box: {described}"
    );
    assert_eq!(b.eval(FITS), true, "an error does not widen the page");

    // An analysis without a plot says how to call it, not "Embed the plot".
    b.wait_for(IDLE);
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/damping-conversions'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    assert_eq!(
        b.eval("document.getElementById('embed-heading').textContent"),
        "Call it from a page"
    );
    assert_eq!(
        b.eval("document.getElementById('download-svg').hidden"),
        true
    );
    // The 422 asked for above, as the browser logs it.
    b.errors
        .retain(|e| !(e.starts_with("log (\"network\")") && e.contains("422")));
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);

    // The docs: a phone's viewport, a way back.
    b.call("Page.navigate", json!({"url": format!("{base}/docs")}));
    b.wait_for("document.querySelector('.swagger-ui .info') !== null");
    assert_eq!(
        b.eval("document.querySelector('meta[name=viewport]')?.content"),
        "width=device-width, initial-scale=1"
    );
    assert_eq!(
        b.eval("[...document.querySelectorAll('a')].some(a => a.getAttribute('href') === '/')"),
        true,
        "a link back to the playground"
    );
    assert_eq!(b.eval(FITS), true, "/docs scrolls sideways on a phone");
}

/// Errors always land somewhere visible: a partial link is the example with what it gives
/// (and without the example's rivals of it), a group's error is marked on its group, the
/// page's own link keeps a field left empty empty, and the torsional switch keeps what was
/// typed and names the torsional fields it needs.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_playground_places_every_error_and_reads_partial_links() {
    let Some(path) = browser_or_skip("the partial-link playground test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || partial_links(&path, &base))
        .await
        .expect("the browser test ran");
}

fn partial_links(path: &str, base: &str) {
    let value = |name: &str| format!("document.querySelector('[name=\"{name}\"]').value");
    let open = |b: &mut Browser, hash: &str| {
        // Through a blank page: a new document, not a change of the fragment.
        b.call("Page.navigate", json!({"url": "about:blank"}));
        b.wait_for("location.href === 'about:blank'");
        b.call("Page.navigate", json!({"url": format!("{base}/#{hash}")}));
        b.wait_for("document.body?.dataset.ready === 'true'");
        b.wait_for(IDLE);
    };
    let mut b = Browser::open(path, &format!("{base}/"));
    b.wait_for("document.body?.dataset.ready === 'true'");

    // The issue's link: the example, with the damping ratio it gives.
    open(&mut b, "analysis=forced-response&system.damping_ratio=0.3");
    assert_eq!(
        b.eval("document.getElementById('status').textContent"),
        "200 OK"
    );
    assert_eq!(b.eval(&value("system.damping_ratio")), "0.3");
    assert_eq!(b.eval(&value("system.mass")), "10 kg", "the example's mass");
    // A damping coefficient instead: the example's ratio goes, the damper choice follows.
    open(&mut b, "analysis=forced-response&system.damping=20");
    assert_eq!(
        b.eval("document.getElementById('status').textContent"),
        "200 OK"
    );
    assert_eq!(b.eval(&value("system.damping_ratio")), "");
    assert_eq!(
        b.eval("document.getElementById('damper-choice').value"),
        "damping"
    );

    // Errors of whole groups, on their groups.
    b.eval(
        "(() => { for (const i of document.querySelectorAll('#fields [name^=\"force.\"], \
         #fields [name=\"system.stiffness\"]')) i.value = ''; \
         document.getElementById('run').click(); })()",
    );
    b.wait_for("document.getElementById('status').textContent.startsWith('422')");
    for group in ["system", "force"] {
        let fs = format!("document.querySelector('fieldset[data-group=\"{group}\"]')");
        assert_eq!(
            b.eval(&format!("{fs}.classList.contains('invalid')")),
            true,
            "{group} marked"
        );
        let said = b.eval(&format!("{fs}.querySelector('.group-error').textContent"));
        assert!(
            said.as_str().is_some_and(|s| !s.is_empty()),
            "{group}'s error shown"
        );
        assert_eq!(
            b.eval(&format!(
                "document.getElementById({fs}.getAttribute('aria-describedby')) === {fs}.querySelector('.group-error')"
            )),
            true
        );
    }
    assert_eq!(
        b.eval("document.querySelectorAll('.field.invalid, fieldset.invalid').length > 0"),
        true
    );

    // The page's own link keeps a field of the example left empty, empty.
    open(&mut b, "analysis=forced-response");
    b.eval(&format!(
        "{} = ''; document.getElementById('run').click(); true",
        value("sweep.points")
    ));
    b.wait_for(IDLE);
    let hash = b.eval("location.hash");
    assert!(
        hash.as_str()
            .is_some_and(|h| h.contains("sweep.points=&") || h.ends_with("sweep.points=")),
        "{hash}"
    );
    b.call("Page.reload", json!({}));
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for(IDLE);
    assert_eq!(
        b.eval(&value("sweep.points")),
        "",
        "a cleared field stays cleared"
    );

    // The switch keeps what was typed; an empty torsional system names its own fields.
    let kind = |k: &str| {
        format!(
            "(() => {{ const r = document.querySelector('[data-kind=\"{k}\"]'); r.checked = true; \
             r.dispatchEvent(new Event('change')); }})()"
        )
    };
    open(&mut b, "analysis=forced-response");
    b.eval(&kind("torsional"));
    assert_eq!(
        b.eval("document.querySelector('[data-name=\"system.mass\"]').hidden"),
        true
    );
    b.eval(&kind("translational"));
    assert_eq!(
        b.eval(&value("system.mass")),
        "10 kg",
        "the mass back after the switch"
    );
    assert_eq!(
        b.eval(&value("system.stiffness")),
        "1000 N/m",
        "the stiffness back"
    );
    b.eval(&kind("torsional"));
    b.eval("document.getElementById('run').click(); true");
    b.wait_for("document.getElementById('status').textContent.includes('required')");
    let error = b.eval(
        "document.querySelector('[data-name=\"system.moment_of_inertia\"] .error').textContent",
    );
    assert!(
        error.as_str().is_some_and(|e| e.contains("torsional")),
        "the torsional field named: {error}"
    );
    assert_eq!(
        b.eval("[...document.querySelectorAll('.field.invalid')].every(f => !f.hidden)"),
        true,
        "no hidden field marked"
    );
    b.errors
        .retain(|e| !(e.starts_with("log (\"network\")") && e.contains("422")));
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);
}

/// Forms follow the choice: a transient's excitation shows the fields of its `type` only (from
/// the spec's `x-variants`) and keeps a hidden value for when its type comes back; labels lead
/// with the quantity's name and symbol, the API path beside; a short range of integers
/// (`machine_group`) is a select.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_playground_forms_follow_the_chosen_type() {
    let Some(path) = browser_or_skip("the form-variants playground test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || forms_follow(&path, &base))
        .await
        .expect("the browser test ran");
}

fn forms_follow(path: &str, base: &str) {
    let mut b = Browser::open(path, &format!("{base}/#analysis=transient-response"));
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for(IDLE);
    let shown = "[...document.querySelectorAll('fieldset[data-group=\"excitation\"] .field')]\
                 .filter(f => !f.hidden).map(f => f.dataset.name).join(',')";
    assert_eq!(
        b.eval(shown),
        "excitation.duration,excitation.force,excitation.type",
        "a half-sine pulse's fields only"
    );
    let pick = |t: &str| {
        format!(
            "(() => {{ const s = document.querySelector('[name=\"excitation.type\"]'); \
             s.value = '{t}'; s.dispatchEvent(new Event('change')); }})()"
        )
    };
    b.eval(&pick("table"));
    assert_eq!(
        b.eval(shown),
        "excitation.forces,excitation.times,excitation.type"
    );
    b.eval(&pick("step"));
    assert_eq!(b.eval(shown), "excitation.force,excitation.type");
    b.eval(&pick("half_sine_pulse"));
    assert_eq!(
        b.eval("document.querySelector('[name=\"excitation.duration\"]').value"),
        "20 ms",
        "the duration back with its type"
    );
    // A type without the example's force: runs as the form shows it.
    b.eval(&pick("ramp"));
    b.eval(
        "document.querySelector('[name=\"excitation.rate\"]').value = '5 kN/s'; \
         document.getElementById('run').click(); true",
    );
    b.wait_for(IDLE);
    assert_eq!(
        b.eval("document.getElementById('status').textContent"),
        "200 OK",
        "{}",
        b.eval("document.getElementById('answer').textContent")
    );

    // Results outside 1e-3 … 1e6 in scientific notation.
    assert_eq!(
        b.eval(
            "[figureNumber(6.907e-5), figureNumber(12000000), figureNumber(-1.05e-12)].join(' ')"
        ),
        "6.907e-5 1.2e7 -1.05e-12"
    );

    // Labels: the quantity first, the path beside.
    let label = |name: &str, part: &str| {
        format!("document.querySelector('[data-name=\"{name}\"] label .{part}').textContent")
    };
    assert_eq!(b.eval(&label("system.mass", "name")), "Mass m");
    assert_eq!(b.eval(&label("system.mass", "path")), "system.mass");
    assert_eq!(b.eval(&label("excitation.rate", "name")), "Rate of a ramp");

    // A short range of integers is a choice.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/vibration-severity'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for(IDLE);
    assert_eq!(
        b.eval("document.querySelector('[name=\"machine_group\"]').tagName"),
        "SELECT"
    );
    assert_eq!(
        b.eval("[...document.querySelector('[name=\"machine_group\"]').options].map(o => o.value).join(',')"),
        ",1,2"
    );
    assert_eq!(
        b.eval("document.getElementById('status').textContent"),
        "200 OK"
    );
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);
}

/// An embed fills the frame it is given and shows all of itself without scrolling: the
/// README's frame (600×520, read from the README), a forced sweep at 600×500 and at 320 px wide,
/// a short and wide frame; where there is nothing to draw it says so instead of showing a
/// broken image.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_embed_fits_every_frame_it_is_given() {
    let Some(path) = browser_or_skip("the embed sizes test") else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || embeds_fit(&path, &base))
        .await
        .expect("the browser test ran");
}

fn embeds_fit(path: &str, base: &str) {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let frame = readme
        .split("<iframe src=\"…")
        .nth(1)
        .and_then(|rest| rest.split("></iframe>").next())
        .expect("the README's iframe");
    let (src, size) = frame.split_once('"').expect("its src");
    let number = |name: &str| -> u32 {
        size.split(&format!("{name}=\""))
            .nth(1)
            .and_then(|v| v.split('"').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("the README's iframe {name}: {size}"))
    };
    let sweep = "/embed/forced-response?system.mass=10&system.stiffness=1000\
                 &system.damping_ratio=0.05&force.amplitude=10&force.frequency=1.5\
                 &sweep.from=0.1&sweep.to=10&sweep.points=400&sweep.spacing=log";
    let single = "/embed/forced-response?system.mass=10&system.stiffness=1000\
                  &system.damping_ratio=0.05&force.amplitude=10&force.frequency=1.5";
    let cases = [
        (src.to_string(), (number("width"), number("height")), true),
        (sweep.to_string(), (600, 500), true),
        (sweep.to_string(), (320, 480), true),
        (sweep.to_string(), (900, 260), true),
        (single.to_string(), (600, 300), false),
    ];
    let mut b = Browser::open(path, "about:blank");
    for (url, (width, height), plotted) in cases {
        b.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": width, "height": height, "deviceScaleFactor": 1, "mobile": false}),
        );
        b.call("Page.navigate", json!({"url": format!("{base}{url}")}));
        b.wait_for("['true', 'failed'].includes(document.body?.dataset.ready)");
        let what = format!("{url} in {width}×{height}");
        assert_eq!(b.eval("document.body.dataset.ready"), "true", "{what}");
        assert_eq!(
            b.eval(
                "document.documentElement.scrollHeight <= innerHeight && \
                 document.documentElement.scrollWidth <= innerWidth"
            ),
            true,
            "{what} scrolls: {}",
            b.eval("[document.documentElement.scrollWidth, document.documentElement.scrollHeight].join('×')")
        );
        assert_eq!(
            b.eval("document.getElementById('open').getBoundingClientRect().bottom <= innerHeight"),
            true,
            "{what}: the link to the playground in view"
        );
        assert_eq!(
            b.eval("document.getElementById('results').children.length > 0"),
            true,
            "{what}: results"
        );
        if plotted {
            // The plot drawn inside the frame at its size (uPlot from the figure: its ticks at
            // their own font size, whatever the width), its panels sharing the height.
            let (w, h) = (f64::from(width), f64::from(height));
            b.wait_for("document.getElementById('plot').dataset.state === 'loaded'");
            let drawn = b.eval(
                "(() => { const panels = [...document.querySelectorAll('#plot .figure-panel')]; \
                 const rects = panels.map(p => p.getBoundingClientRect()); \
                 const canvas = [...document.querySelectorAll('#plot canvas')].map(c => c.getBoundingClientRect()); \
                 return [panels.length, Math.max(...rects.map(r => r.bottom)), Math.min(...rects.map(r => r.width)), \
                         Math.min(...canvas.map(c => c.height)), Math.max(...rects.map(r => r.right))]; })()",
            );
            let n = |i: usize| drawn[i].as_f64().unwrap_or(f64::NAN);
            assert!(n(0) >= 1.0, "{what}: panels drawn");
            assert!(n(1) <= h, "{what}: the plot's bottom at {}", n(1));
            assert!(n(4) <= w, "{what}: the plot's right at {}", n(4));
            assert!(n(2) >= 0.9 * (w - 16.0), "{what}: the panels {} wide", n(2));
            assert!(n(3) >= 50.0, "{what}: a panel {} high", n(3));
        } else {
            assert_eq!(
                b.eval("document.getElementById('plot').hidden"),
                true,
                "{what}"
            );
            let said = b.eval("document.getElementById('nothing').textContent");
            assert!(
                said.as_str().is_some_and(|s| s.starts_with("No plot")),
                "{what}: {said}"
            );
        }
    }
    b.errors
        .retain(|e| !(e.starts_with("log (\"network\")") && e.contains("status of 4")));
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);
}

/// The README's portal page, served from another origin, embeds a plot and reads an answer:
/// CORS for real, preflight included (a JSON POST), and the README's example kept working.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_readme_portal_page_calls_the_service_from_another_origin() {
    let Some(path) = browser_or_skip("the portal page test") else {
        return;
    };
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    let section = readme
        .split_once("### From a portal page (CORS)")
        .map(|(_, rest)| rest)
        .expect("the README has a portal page section");
    let html = section
        .split_once("```html\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(html, _)| html)
        .expect("the section has an html block");
    let app = spawn_app().await;
    let page = html.replace("http://vibration.internal:8080", &app.base);
    assert_ne!(
        page, html,
        "the example names its service as http://vibration.internal:8080"
    );
    // The portal: another server, so another origin (another port).
    let portal = portal_serving(page);
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let portal_url = format!("http://{}/", listener.local_addr().expect("address"));
    tokio::spawn(async move { axum::serve(listener, portal).await });
    tokio::task::spawn_blocking(move || {
        let mut b = Browser::open(&path, &portal_url);
        b.wait_for("(document.getElementById('t')?.value ?? '') !== ''");
        assert_eq!(b.eval("document.getElementById('t').value"), "0.212");
        b.wait_for("document.querySelector('img').complete");
        assert_eq!(
            b.eval("document.querySelector('img').naturalWidth > 0"),
            true
        );
        b.eval("0");
        assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);
    })
    .await
    .expect("the browser test ran");
}

fn drive(path: &str, base: &str) {
    let mut b = Browser::open(path, &format!("{base}/"));

    // The page builds its forms from /openapi.json and runs the example at once.
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    let options = b.eval("[...document.querySelectorAll('#analysis option')].map(o => o.value)");
    let options: Vec<&str> = options
        .as_array()
        .expect("a list of analyses")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    for route in [
        "/v1/free-response",
        "/v1/forced-response",
        "/v1/base-excitation",
        "/v1/transient-response",
        "/v1/damping-conversions",
        "/v1/random-synthesis",
        "/v1/shock-synthesis",
        "/v1/frf",
    ] {
        assert!(options.contains(&route), "{route} missing from {options:?}");
    }

    // Every analysis's example runs as filled in, and those with a plot show it.
    for route in &options {
        b.eval(&format!(
            "(() => {{ const s = document.getElementById('analysis'); s.value = '{route}'; \
             document.getElementById('status').textContent = ''; \
             document.getElementById('plot').dataset.state = ''; \
             s.dispatchEvent(new Event('change')); }})()"
        ));
        b.wait_for("document.getElementById('status').textContent !== '' && document.getElementById('status').textContent !== 'Running…'");
        assert_eq!(
            b.eval("document.getElementById('status').textContent"),
            "200 OK",
            "the example of {route} fails in the playground: {}",
            b.eval("document.getElementById('answer').textContent")
        );
        if b.eval("!document.getElementById('plot-box').hidden") == true {
            b.wait_for(
                "['loaded', 'failed'].includes(document.getElementById('plot').dataset.state)",
            );
            assert_eq!(
                b.eval("document.getElementById('plot').dataset.state"),
                "loaded",
                "the plot of {route}"
            );
            // Drawn from the figure as data (uPlot's canvases), not an image.
            let plotted = b.eval("document.getElementById('plot').dataset.src");
            assert!(
                plotted
                    .as_str()
                    .is_some_and(|s| s.contains("format=figure")),
                "{plotted}"
            );
            assert_eq!(
                b.eval("document.querySelectorAll('#plot canvas').length > 0"),
                true,
                "the plot of {route} drawn"
            );
            // The example gets the plot defaults the spec gives (x-plot-defaults): a sweep.
            if *route == "/v1/forced-response" {
                let src = b.eval("document.getElementById('plot').dataset.src");
                assert!(
                    src.as_str().is_some_and(|s| s.contains("sweep.points=400")),
                    "{src}"
                );
            }
        }
    }
    // The last analysis's answer has no plot: none is left from an earlier one.
    if b.eval("document.getElementById('plot-box').hidden") == true {
        assert_eq!(
            b.eval("document.getElementById('plot').hasAttribute('data-src')"),
            false
        );
    }

    // A measured record's PSD: its example asks for third octaves finer than its resolution,
    // and the answer's warning shows beside the results, with the log-log plot.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/spectral-density'; \
         document.getElementById('status').textContent = ''; \
         document.getElementById('plot').dataset.state = ''; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.getElementById('plot').dataset.state === 'loaded'");
    assert_eq!(b.eval("document.getElementById('warnings').hidden"), false);
    let warning = b.eval("document.querySelector('#warnings li').textContent");
    assert!(
        warning
            .as_str()
            .is_some_and(|w| w.contains("narrower than the resolution")),
        "{warning}"
    );
    // An undersampled shock table: the SRS says so where the results are.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/shock-response-spectrum'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.querySelector('[name=\"excitation.times\"]') !== null");
    b.wait_for(IDLE);
    b.eval(
        "(() => { const set = (n, v) => { document.querySelector(`[name=\"${n}\"]`).value = v; }; \
         set('excitation.type', 'table'); set('excitation.peak', ''); set('excitation.duration', ''); \
         set('excitation.times', '0,0.001,0.002,0.003'); set('excitation.accelerations', '0,100,-50,0'); \
         document.getElementById('status').textContent = ''; \
         document.getElementById('run').click(); })()",
    );
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    b.wait_for("!document.getElementById('warnings').hidden");
    let warning = b.eval("document.querySelector('#warnings li').textContent");
    assert!(
        warning
            .as_str()
            .is_some_and(|w| w.contains("samples per cycle")),
        "{warning}"
    );

    // Choose the free response, fill the form, submit.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/free-response'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.querySelector('[name=\"system.mass\"]') !== null");
    b.wait_for(IDLE);
    b.eval(
        "(() => { const set = (n, v) => { document.querySelector(`[name=\"${n}\"]`).value = v; }; \
         for (const i of document.querySelectorAll('#fields input, #fields select')) i.value = ''; \
         set('system.mass', '2 kg'); set('system.stiffness', '800 N/m'); \
         set('system.damping_ratio', '0.1'); set('initial.displacement', '5 mm'); \
         set('samples.points', '500'); document.getElementById('run').click(); })()",
    );
    b.wait_for(
        "(document.getElementById('plot').dataset.src || '').includes('system.mass=2+kg') && \
         document.getElementById('plot').dataset.state === 'loaded'",
    );
    assert_eq!(
        b.eval("document.getElementById('status').textContent"),
        "200 OK"
    );
    // The plot is the figure of this request, drawn (a canvas of non-zero size), and the JSON
    // is its answer.
    assert_eq!(
        b.eval(
            "[...document.querySelectorAll('#plot canvas')].some(c => c.width > 0 && c.height > 0)"
        ),
        true
    );
    let answer: Value = serde_json::from_str(
        b.eval("document.getElementById('answer').textContent")
            .as_str()
            .unwrap_or("null"),
    )
    .expect("the answer shown is JSON");
    assert_eq!(answer["properties"]["mass"], 2.0);
    assert_eq!(answer["properties"]["natural_frequency_rad_s"], 20.0);
    // The results: the key answers (the spec's x-summary), labelled, as in the JSON.
    let shown = b.eval(
        "document.querySelector('#results-list dd[data-pointer=\"/properties/natural_frequency_hz\"]').textContent",
    );
    let fn_hz = answer["properties"]["natural_frequency_hz"]
        .as_f64()
        .unwrap_or(0.0);
    assert_eq!(
        shown.as_str(),
        Some(format!("{}", (fn_hz * 1e3).round() / 1e3).as_str()),
        "fn shown"
    );
    let regime = b.eval(
        "document.querySelector('#results-list dd[data-pointer=\"/properties/regime\"]').textContent",
    );
    assert_eq!(regime.as_str(), Some("underdamped"));
    assert_eq!(
        answer["series"]["time_s"].as_array().map(Vec::len),
        Some(500)
    );
    let embed = b.eval("document.getElementById('embed').textContent");
    let embed = embed.as_str().unwrap_or("");
    assert!(embed.starts_with("<img src=\""), "{embed}");
    assert!(embed.contains("format=svg"), "{embed}");
    let curl = b.eval("document.getElementById('curl').textContent");
    assert!(
        curl.as_str()
            .unwrap_or("")
            // In textbook order: the form follows the model (mass, spring, damper).
            .contains(r#""system":{"mass":"2 kg","stiffness":"800 N/m","damping_ratio":0.1}"#),
        "{curl}"
    );
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);

    // The address keeps the form: opened again from it, the page comes back filled in.
    let hash = b.eval("window.location.hash");
    let hash = hash.as_str().unwrap_or("").to_string();
    assert!(hash.starts_with("#analysis=free-response&"), "{hash}");
    b.call("Page.navigate", json!({"url": "about:blank"}));
    b.wait_for("window.location.href === 'about:blank'");
    b.call("Page.navigate", json!({"url": format!("{base}/{hash}")}));
    b.wait_for("document.body?.dataset.ready === 'true'");
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    assert_eq!(
        b.eval("document.querySelector('[name=\"system.mass\"]').value"),
        "2 kg"
    );
    assert_eq!(
        b.eval("document.querySelector('[name=\"system.damping\"]').value"),
        ""
    );
    assert_eq!(
        b.eval("document.getElementById('analysis').value"),
        "/v1/free-response"
    );

    // A plot the inputs do not allow (a forced response without a sweep): the service's reason.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/forced-response'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.getElementById('plot').dataset.state === 'loaded'");
    b.wait_for(IDLE);
    b.eval(
        "(() => { for (const i of document.querySelectorAll('#fields input, #fields select')) \
         if (i.name.startsWith('sweep.')) i.value = ''; \
         document.getElementById('run').click(); })()",
    );
    b.wait_for("document.getElementById('status').textContent.includes('no plot')");
    let status = b.eval("document.getElementById('status').textContent");
    assert!(
        status.as_str().unwrap_or("").contains("no sweep"),
        "{status}"
    );
    // (Chromium logs the 406 of the image and of the fetch that asks why.)
    b.errors
        .retain(|e| !(e.starts_with("log (\"network\")") && e.contains("406")));
    assert!(b.errors.is_empty(), "console errors: {:#?}", b.errors);

    // A bad value: the field is marked with the service's message.
    b.wait_for(IDLE);
    b.eval(
        "(() => { document.querySelector('[name=\"system.mass\"]').value = '-2 kg'; \
         document.getElementById('run').click(); })()",
    );
    b.wait_for("document.getElementById('status').textContent.startsWith('422')");
    let message = b.eval(
        "document.querySelector('.field.invalid[data-name=\"system.mass\"] .error').textContent",
    );
    assert!(
        message.as_str().unwrap_or("").contains("greater than 0"),
        "{message}"
    );
    // The only error logged is the 422 itself (Chromium logs failed responses).
    b.eval("0");
    let others: Vec<&String> = b
        .errors
        .iter()
        .filter(|e| !(e.starts_with("log (\"network\")") && e.contains("422")))
        .collect();
    assert!(others.is_empty(), "console errors: {others:#?}");

    // The system as the model has it: a torsional system by the switch, its spring and damper
    // each one choice; only the chosen boxes shown, in textbook order.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/free-response'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    let visible = |b: &mut Browser| {
        b.eval(
            "[...document.querySelectorAll('fieldset .field')].filter(f => !f.hidden && f.dataset.name.startsWith('system.')).map(f => f.dataset.name).join(',')",
        )
    };
    assert_eq!(
        visible(&mut b).as_str(),
        Some("system.mass,system.stiffness,system.damping_ratio"),
        "the example's system"
    );
    b.eval(
        "(() => { const r = document.querySelector('[data-kind=\"torsional\"]'); r.checked = true; \
         r.dispatchEvent(new Event('change')); })()",
    );
    assert_eq!(
        b.eval("[...document.getElementById('spring-choice').options].map(o => o.value).join(',')")
            .as_str(),
        Some("torsional_stiffness,natural_frequency")
    );
    b.wait_for(IDLE);
    b.eval(
        "(() => { const d = document.getElementById('damper-choice'); d.value = 'damping_ratio'; \
         d.dispatchEvent(new Event('change')); \
         document.querySelector('[name=\"system.moment_of_inertia\"]').value = '0.5 kg*m^2'; \
         document.querySelector('[name=\"system.torsional_stiffness\"]').value = '200 N*m/rad'; \
         document.querySelector('[name=\"system.damping_ratio\"]').value = '0.05'; \
         document.querySelector('[name=\"initial.displacement\"]').value = '0.1 rad'; \
         document.getElementById('status').textContent = ''; \
         document.getElementById('run').click(); })()",
    );
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    assert_eq!(
        visible(&mut b).as_str(),
        Some("system.moment_of_inertia,system.torsional_stiffness,system.damping_ratio")
    );
    let answer: Value = serde_json::from_str(
        b.eval("document.getElementById('answer').textContent")
            .as_str()
            .unwrap_or("null"),
    )
    .expect("the answer shown is JSON");
    assert_eq!(answer["properties"]["moment_of_inertia"], 0.5, "{answer}");
    assert_eq!(answer["properties"]["kind"], "torsional", "{answer}");

    // A table pasted for identify: sent as text/csv, its fit plotted over the data; a bad
    // cell is marked at the table's box with its line and column.
    b.eval(
        "(() => { const s = document.getElementById('analysis'); s.value = '/v1/identify'; \
         s.dispatchEvent(new Event('change')); })()",
    );
    b.wait_for("document.getElementById('csv') !== null");
    // The example's own run (and its plot) done first: its image must not answer for the table's.
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    b.wait_for("['loaded', 'failed'].includes(document.getElementById('plot').dataset.state)");
    let mut table = String::from("time [ms],displacement [mm]\\n");
    for i in 0..60 {
        let t = i as f64 * 0.01;
        let x = (-0.6 * t).exp() * (std::f64::consts::TAU * 6.0 * t).cos();
        table.push_str(&format!("{},{x}\\n", t * 1e3));
    }
    b.wait_for(IDLE);
    b.eval(&format!(
        "(() => {{ document.getElementById('status').textContent = ''; \
         document.getElementById('plot').dataset.state = ''; \
         document.getElementById('csv').value = '{table}'; \
         document.querySelector('[name=\"mass\"]').value = '2 kg'; \
         document.getElementById('run').click(); }})()"
    ));
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    b.wait_for("['loaded', 'failed'].includes(document.getElementById('plot').dataset.state)");
    assert_eq!(
        b.eval("document.getElementById('plot').dataset.state"),
        "loaded"
    );
    // With a mass: k and c among the results, and the standard errors.
    let results = b.eval("document.getElementById('results-list').textContent");
    for shown in [
        "stiffness k [N/m]",
        "damping c [N·s/m]",
        "± natural frequency [Hz]",
        "± damping ratio",
    ] {
        assert!(
            results.as_str().is_some_and(|r| r.contains(shown)),
            "{shown} in {results}"
        );
    }
    // The link keeps the other fields, not the table, nor the example's record in its place.
    let hash = b.eval("location.hash");
    assert!(
        hash.as_str()
            .is_some_and(|h| h.contains("mass=2+kg") && !gives_a_record(h)),
        "{hash}"
    );
    let answer: Value = serde_json::from_str(
        b.eval("document.getElementById('answer').textContent")
            .as_str()
            .unwrap_or("null"),
    )
    .expect("the answer shown is JSON");
    let fn_hz = answer["natural_frequency_hz"].as_f64().unwrap_or(0.0);
    assert!(
        (fn_hz - (36.0f64 + (0.6f64 / std::f64::consts::TAU).powi(2)).sqrt()).abs() < 1e-6,
        "{answer}"
    );
    assert!(
        b.eval("document.getElementById('curl').textContent")
            .as_str()
            .unwrap_or("")
            .contains("text/csv")
    );
    // The same table from a file, through the file control (DevTools sets its file, as a
    // person picking it would): read into the table's box, sent and answered alike.
    let path = std::env::temp_dir().join(format!("playground-{}.csv", std::process::id()));
    std::fs::write(&path, table.replace("\\n", "\n")).expect("a temporary file");
    b.eval(
        "(() => { document.getElementById('csv').value = ''; \
         document.getElementById('status').textContent = ''; })()",
    );
    let document = b.call("DOM.getDocument", json!({}));
    let node = b.call(
        "DOM.querySelector",
        json!({"nodeId": document["root"]["nodeId"], "selector": "#csv-file"}),
    );
    b.call(
        "DOM.setFileInputFiles",
        json!({"files": [path.to_string_lossy()], "nodeId": node["nodeId"]}),
    );
    b.wait_for("document.getElementById('csv').value.startsWith('time [ms],displacement [mm]')");
    b.wait_for(IDLE);
    b.eval("document.getElementById('run').click()");
    b.wait_for("document.getElementById('status').textContent === '200 OK'");
    let from_file: Value = serde_json::from_str(
        b.eval("document.getElementById('answer').textContent")
            .as_str()
            .unwrap_or("null"),
    )
    .expect("the answer shown is JSON");
    assert_eq!(
        from_file["natural_frequency_hz"], answer["natural_frequency_hz"],
        "{from_file}"
    );
    let _ = std::fs::remove_file(&path);
    b.wait_for(IDLE);
    b.eval(
        "(() => { document.getElementById('csv').value = 'time,x\\n0,1\\n0.1,oops\\n'; \
         document.getElementById('run').click(); })()",
    );
    b.wait_for("document.getElementById('status').textContent.startsWith('422')");
    let message =
        b.eval("document.querySelector('.field.invalid[data-name=\"\"] .error').textContent");
    assert!(
        message.as_str().unwrap_or("").contains("line 3, column 2"),
        "{message}"
    );
}

/// `/embed/<analysis>` in a portal's iframe, from another origin: shown (its results and plot,
/// and a message with its height) when `FRAME_ANCESTORS` names the portal, refused by the
/// browser otherwise.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_embed_shows_in_an_allowed_portal_and_is_refused_elsewhere() {
    let Some(path) = browser_or_skip("the embed test") else {
        return;
    };
    // The portal first, for its origin.
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let portal_origin = format!("http://{}", listener.local_addr().expect("address"));
    let allowed = crate::helpers::spawn_app_with(vibration_api::api::Config {
        frame_ancestors: vibration_api::api::FrameAncestors::parse(&portal_origin)
            .expect("an origin"),
        ..vibration_api::api::Config::default()
    })
    .await;
    let refused = spawn_app().await;
    let query = "system.mass=2&system.stiffness=800&system.damping_ratio=0.1&initial.displacement=0.01&samples.points=200";
    let page = format!(
        "<!doctype html><html lang=\"en\"><head><title>portal</title></head><body>\
         <iframe id=\"ok\" title=\"allowed\" width=\"600\" height=\"500\" src=\"{}/embed/free-response?{query}\"></iframe>\
         <iframe id=\"no\" title=\"refused\" width=\"600\" height=\"500\" src=\"{}/embed/free-response?{query}\"></iframe>\
         <script>window.messages = []; addEventListener('message', e => window.messages.push([e.origin, e.data]));</script>\
         </body></html>",
        allowed.base, refused.base
    );
    let portal = portal_serving(page);
    tokio::spawn(async move { axum::serve(listener, portal).await });
    let (allowed_base, refused_base) = (allowed.base.clone(), refused.base.clone());
    tokio::task::spawn_blocking(move || {
        let mut b = Browser::open(&path, &format!("{portal_origin}/"));
        b.wait_for("window.messages && window.messages.length >= 1");
        std::thread::sleep(std::time::Duration::from_millis(800));
        let messages = b.eval("JSON.stringify(window.messages)");
        let messages: Value =
            serde_json::from_str(messages.as_str().unwrap_or("[]")).expect("JSON");
        let list = messages.as_array().expect("a list");
        assert_eq!(
            list.len(),
            1,
            "one embed shown, the other refused: {messages}"
        );
        assert_eq!(list[0][0], Value::from(allowed_base.clone()));
        assert_eq!(list[0][1]["status"], "ready");
        assert!(
            list[0][1]["height"].as_f64().unwrap_or(0.0) > 100.0,
            "{messages}"
        );
        // The refused frame: the browser says why (its console), and never loaded the page.
        let refusals: Vec<&String> = b
            .errors
            .iter()
            .filter(|e| e.contains("frame-ancestors") || e.contains("Refused to frame"))
            .collect();
        assert!(
            !refusals.is_empty() || b.errors.iter().any(|e| e.contains(&refused_base)),
            "no refusal logged: {:#?}",
            b.errors
        );
    })
    .await
    .expect("the browser test ran");
    // The embed page itself, and an unknown analysis.
    let page = allowed.get("/embed/free-response").await;
    assert_eq!(page.status, 200);
    let csp = page.headers["content-security-policy"]
        .to_str()
        .unwrap_or("");
    assert!(
        csp.contains("frame-ancestors 'self' http://127.0.0.1:"),
        "{csp}"
    );
    allowed.get("/embed/nothing").await.assert_problem(404);
}

/// A portal: one page at `/` (and its own icon, so that its absence is not logged as an
/// error), served from another port than the service, so from another origin.
fn portal_serving(page: String) -> axum::Router {
    axum::Router::new()
        .route(
            "/",
            axum::routing::get(move || {
                let page = page.clone();
                async move { axum::response::Html(page) }
            }),
        )
        .route(
            "/favicon.ico",
            axum::routing::get(|| async { axum::http::StatusCode::NO_CONTENT }),
        )
}

/// axe-core (from `scripts/clients/node_modules`, installed by `npm ci` there), or `None`
/// (loudly) where it is not installed and this is not CI.
fn axe_or_skip() -> Option<String> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scripts/clients/node_modules/axe-core/axe.min.js"
    );
    match std::fs::read_to_string(path) {
        Ok(source) => Some(source),
        Err(_) => {
            assert!(
                std::env::var_os("CI").is_none(),
                "no {path}: CI must install it (npm ci in scripts/clients)"
            );
            eprintln!(
                "\n*** NOT RUN: the accessibility audit needs axe-core (npm ci in scripts/clients) ***\n"
            );
            None
        }
    }
}

/// The serious and critical axe-core violations of the page as it stands (WCAG 2.1 A and AA).
fn audit(b: &mut Browser, axe: &str) -> Vec<String> {
    b.eval(&format!("{axe}\n;0"));
    let found = b.eval(
        "axe.run(document, {runOnly: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa']}).then(r => \
         r.violations.filter(v => ['serious', 'critical'].includes(v.impact)).map(v => \
         v.id + ' (' + v.impact + '): ' + v.nodes.slice(0, 3).map(n => n.target.join(' ')).join('; ')))",
    );
    found
        .as_array()
        .map(|list| {
            list.iter()
                .filter_map(|v| v.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

/// The page as a PNG, written to `docs/<name>` when `UPDATE_README` is set (the README shows
/// it); otherwise the committed file must be there.
fn screenshot(b: &mut Browser, name: &str, (width, height): (u32, u32)) {
    let path = format!("{}/docs/{name}", env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))
        .expect("README.md");
    assert!(
        readme.contains(&format!("(docs/{name})")),
        "the README shows docs/{name}"
    );
    if std::env::var_os("UPDATE_README").is_some() {
        b.call(
            "Emulation.setDeviceMetricsOverride",
            json!({"width": width, "height": height, "deviceScaleFactor": 1, "mobile": false}),
        );
        std::thread::sleep(Duration::from_millis(500));
        let shot = b.call("Page.captureScreenshot", json!({"format": "png"}));
        let data = shot["data"].as_str().expect("a screenshot");
        let bytes = base64_decode(data);
        std::fs::write(&path, bytes).expect("write the screenshot");
    }
    let bytes = std::fs::read(&path)
        .unwrap_or_else(|_| panic!("{path}: UPDATE_README=1 cargo test --test api browser"));
    assert!(bytes.starts_with(b"\x89PNG"), "{path} is a PNG");
}

/// Standard base64 (the screenshot's encoding), without a crate for one test.
fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let clean: Vec<u8> = text
        .bytes()
        .filter(|c| *c != b'=' && !c.is_ascii_whitespace())
        .collect();
    let mut out = Vec::with_capacity(clean.len() * 3 / 4);
    for chunk in clean.chunks(4) {
        let v: Vec<u32> = chunk.iter().map(|c| u32::from(value(*c))).collect();
        let n = v.iter().fold(0u32, |acc, x| (acc << 6) | x) << (6 * (4 - v.len()));
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..v.len() - 1]);
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_playground_and_an_embed_pass_an_accessibility_audit() {
    let Some(path) = browser_or_skip("the accessibility audit") else {
        return;
    };
    let Some(axe) = axe_or_skip() else {
        return;
    };
    let app = spawn_app().await;
    let base = app.base.clone();
    tokio::task::spawn_blocking(move || {
        let mut b = Browser::open(&path, &format!("{base}/#analysis=forced-response"));
        b.wait_for("document.body?.dataset.ready === 'true'");
        b.wait_for("document.getElementById('status').textContent === '200 OK'");
        b.wait_for("document.getElementById('plot').dataset.state === 'loaded'");
        let found = audit(&mut b, &axe);
        assert!(found.is_empty(), "the playground: {found:#?}");
        screenshot(&mut b, "playground.png", (1280, 1000));
        let mut e = Browser::open(
            &path,
            &format!(
                "{base}/embed/forced-response?system.mass=10&system.stiffness=1000&system.damping_ratio=0.05\
                 &force.amplitude=10&force.frequency=1.5&sweep.from=0.1&sweep.to=5&sweep.points=400"
            ),
        );
        e.wait_for("document.body?.dataset.ready === 'true'");
        let found = audit(&mut e, &axe);
        assert!(found.is_empty(), "the embed: {found:#?}");
        screenshot(&mut e, "embed.png", (640, 620));
    })
    .await
    .expect("the audit ran");
}

/// Whether an address gives a record's field a value (`record.times=0,0.01…`).
fn gives_a_record(hash: &str) -> bool {
    hash.split('&').any(|pair| {
        pair.split_once('=')
            .is_some_and(|(name, value)| name.starts_with("record.") && !value.is_empty())
    })
}
