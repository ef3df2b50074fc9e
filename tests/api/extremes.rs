//! The extreme-value sweep: every analysis's documented example with one numeric field at a
//! time (then pairs of fields of one object) set to each of the extreme magnitudes, by POST
//! and GET, as JSON, CSV, Arrow and the figure (`format=figure`). Each answer must come in time and be either a 200 whose
//! every number is finite, the same request answered alike in every format, or a 422 that
//! names a field (of the request, or the result that left the range of doubles).
//!
//! The analyses come from `ANALYSES` and the fields from the served spec's examples, so a new
//! analysis is swept without a line written here.
//!
//! - `cargo test` runs a bounded subset against an in-process server (a debug build).
//! - `EXTREMES=full` runs all of it: every value, every field, the pairs; with
//!   `EXTREMES_BASE=http://127.0.0.1:PORT` against a running (release) server, as `.ci/run`
//!   does, where each answer must come within 2 s.

use crate::helpers::spawn_app;
use serde_json::Value;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The magnitudes of the issue: the smallest subnormal up to the largest double, and negatives.
const MAGNITUDES: [f64; 9] = [
    5e-324, 1e-300, 1e-160, 1e-16, 1e16, 1e160, 1e300, 1.7e308, 1.0,
];

/// The subset `cargo test` sweeps: one per regime (subnormal, underflow of a square, overflow
/// of a square, overflow of the value itself), and a negative.
const SUBSET: [f64; 5] = [5e-324, 1e-160, 1e160, 1.7e308, -1e300];

fn values(full: bool) -> Vec<f64> {
    if full {
        MAGNITUDES
            .iter()
            .filter(|m| **m != 1.0)
            .flat_map(|m| [*m, -*m])
            .collect()
    } else {
        SUBSET.to_vec()
    }
}

/// A numeric leaf of an example: its path (object keys and array indices) and how its value
/// is written (a bare number, or a number before a unit).
#[derive(Clone, Debug)]
struct Leaf {
    path: Vec<PathSeg>,
    unit: Option<String>,
}

#[derive(Clone, Debug, PartialEq)]
enum PathSeg {
    Key(String),
    Index(usize),
}

fn leaves(value: &Value, path: &mut Vec<PathSeg>, out: &mut Vec<Leaf>) {
    match value {
        Value::Number(_) => out.push(Leaf {
            path: path.clone(),
            unit: None,
        }),
        Value::String(s) => {
            // "<number> <unit>": the number is swept, the unit kept.
            if let Some((n, unit)) = s.trim().split_once(' ')
                && n.parse::<f64>().is_ok()
            {
                out.push(Leaf {
                    path: path.clone(),
                    unit: Some(unit.to_string()),
                });
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                path.push(PathSeg::Key(k.clone()));
                leaves(v, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(PathSeg::Index(i));
                leaves(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn set(value: &mut Value, path: &[PathSeg], to: Value) {
    let mut at = value;
    for seg in path {
        at = match seg {
            PathSeg::Key(k) => &mut at[k.as_str()],
            PathSeg::Index(i) => &mut at[*i],
        };
    }
    *at = to;
}

fn written(leaf: &Leaf, x: f64) -> Value {
    match &leaf.unit {
        None => Value::from(x),
        Some(unit) => Value::from(format!("{} {unit}", Value::from(x))),
    }
}

fn shown(path: &[PathSeg]) -> String {
    path.iter()
        .map(|s| match s {
            PathSeg::Key(k) => k.clone(),
            PathSeg::Index(i) => i.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The request as a GET query: objects as dotted keys, arrays of scalars as comma lists,
/// arrays of objects indexed.
fn query(value: &Value, prefix: &str, out: &mut Vec<String>) {
    let encode = |s: &str| {
        s.bytes()
            .map(|b| match b {
                b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' => {
                    (b as char).to_string()
                }
                _ => format!("%{b:02X}"),
            })
            .collect::<String>()
    };
    let scalar = |v: &Value| match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                query(v, &key, out);
            }
        }
        Value::Array(items) if items.iter().all(|i| !i.is_object() && !i.is_array()) => {
            let list: Vec<String> = items.iter().map(scalar).collect();
            out.push(format!("{}={}", encode(prefix), encode(&list.join(","))));
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                query(v, &format!("{prefix}.{i}"), out);
            }
        }
        Value::Null => {}
        other => out.push(format!("{}={}", encode(prefix), encode(&scalar(other)))),
    }
}

/// One request of the sweep: an analysis's example with some fields changed.
struct Case {
    analysis: &'static str,
    what: String,
    body: Value,
    /// Also by GET, and as CSV and Arrow.
    every_form: bool,
}

/// What one form of a request was answered with: its status, and for a 422 the pointers.
#[derive(Debug, PartialEq, Clone)]
enum Outcome {
    Answered,
    Refused(Vec<String>),
    /// 406: no such representation of this analysis (or a GET over the ceiling GETs have,
    /// whose POST is the one answered).
    NoSuchForm,
}

struct Sweep {
    base: String,
    client: reqwest::Client,
    limit: Duration,
    sent: usize,
    failures: Vec<String>,
}

impl Sweep {
    /// Sends one form (`format` none: JSON) and checks what a user sees of it.
    async fn send(&mut self, case: &Case, format: Option<&str>, get: bool) -> Option<Outcome> {
        let path = format!("/v1/{}", case.analysis);
        let request = if get {
            let mut parts = Vec::new();
            query(&case.body, "", &mut parts);
            if let Some(f) = format {
                parts.push(format!("format={f}"));
            }
            self.client
                .get(format!("{}{path}?{}", self.base, parts.join("&")))
        } else {
            let url = match format {
                Some(f) => format!("{}{path}?format={f}", self.base),
                None => format!("{}{path}", self.base),
            };
            self.client.post(url).json(&case.body)
        };
        let form = format!(
            "{} {}{}",
            if get { "GET" } else { "POST" },
            path,
            format.map_or(String::new(), |f| format!(" as {f}"))
        );
        // A heavy analysis can meet both heavy slots taken by the other clients of the sweep:
        // its 503 says to retry, and a client does, a few times (each try timed on its own).
        let mut tries = 0;
        let (response, started) = loop {
            self.sent += 1;
            tries += 1;
            let started = Instant::now();
            let attempt = request
                .try_clone()
                .expect("a request without a stream body");
            let response = match tokio::time::timeout(self.limit, attempt.send()).await {
                Ok(Ok(r)) => r,
                Ok(Err(e)) => {
                    self.failures
                        .push(format!("{form} with {}: no answer: {e}", case.what));
                    return None;
                }
                Err(_) => {
                    self.failures.push(format!(
                        "{form} with {}: no answer within {:?}",
                        case.what, self.limit
                    ));
                    return None;
                }
            };
            let busy =
                response.status().as_u16() == 503 && response.headers().contains_key("retry-after");
            if !busy || tries >= 40 {
                break (response, started);
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        };
        let status = response.status().as_u16();
        let bytes = match tokio::time::timeout(self.limit, response.bytes()).await {
            Ok(Ok(b)) => b,
            _ => {
                self.failures.push(format!(
                    "{form} with {}: its body did not arrive within {:?}",
                    case.what, self.limit
                ));
                return None;
            }
        };
        let took = started.elapsed();
        if took > self.limit {
            self.failures.push(format!(
                "{form} with {}: answered in {took:?}, over {:?}",
                case.what, self.limit
            ));
        }
        let fail = |why: String| format!("{form} with {}: {why}", case.what);
        match status {
            200 => {
                let problem = match format {
                    None => json_problem(&bytes, case.analysis),
                    Some("csv") => csv_problem(&bytes),
                    Some("arrow") => arrow_problem(&bytes),
                    Some("figure") => figure_problem(&bytes),
                    _ => None,
                };
                if let Some(why) = problem {
                    self.failures.push(fail(why));
                }
                Some(Outcome::Answered)
            }
            406 if format.is_some() => Some(Outcome::NoSuchForm),
            422 => {
                let body: Value = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
                // A GET over the ceiling GETs have: the same request is a POST's.
                if get && body["type"] == "/problems/too-costly-for-get" {
                    return Some(Outcome::NoSuchForm);
                }
                let errors = body["errors"].as_array().cloned().unwrap_or_default();
                let named = !errors.is_empty()
                    && errors.iter().all(|e| {
                        let pointer = e["pointer"].as_str().unwrap_or("");
                        let detail = e["detail"].as_str().unwrap_or("");
                        // A request field, or the result that left the range of doubles.
                        !pointer.is_empty() || detail.contains("exceeds the range of a double")
                    });
                if !named {
                    self.failures
                        .push(fail(format!("a 422 that names no field: {body}")));
                }
                for e in &errors {
                    let detail = e["detail"].as_str().unwrap_or("");
                    // Shortest round-trip digits are at most 17 and a sign, a point, an
                    // exponent: a longer run of digits is a number printed with its zeros.
                    let longest = detail
                        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
                        .map(str::len)
                        .max()
                        .unwrap_or(0);
                    if longest > 24 {
                        self.failures.push(fail(format!(
                            "a number printed with its zeros (not in scientific form): {detail}"
                        )));
                    }
                }
                let mut pointers: Vec<String> = errors
                    .iter()
                    .map(|e| e["pointer"].as_str().unwrap_or("").to_string())
                    .collect();
                pointers.sort();
                Some(Outcome::Refused(pointers))
            }
            other => {
                let text = String::from_utf8_lossy(&bytes);
                self.failures.push(fail(format!(
                    "status {other}, expected 200 or 422: {}",
                    &text[..text.floor_char_boundary(300)]
                )));
                None
            }
        }
    }

    async fn run(&mut self, case: &Case) {
        let json = self.send(case, None, false).await;
        if !case.every_form {
            return;
        }
        let forms = [
            ("CSV", self.send(case, Some("csv"), false).await),
            ("Arrow", self.send(case, Some("arrow"), false).await),
            ("Figure", self.send(case, Some("figure"), false).await),
            ("GET", self.send(case, None, true).await),
        ];
        let Some(json) = json else { return };
        for (name, outcome) in forms {
            let Some(outcome) = outcome else { continue };
            if outcome != Outcome::NoSuchForm && outcome != json {
                self.failures.push(format!(
                    "/v1/{} with {}: JSON is {json:?} but {name} is {outcome:?}",
                    case.analysis, case.what
                ));
            }
        }
    }
}

/// A figure (`format=figure`): JSON with every number finite, and as many y values as x on
/// every line.
fn figure_problem(bytes: &[u8]) -> Option<String> {
    let body: Value = match serde_json::from_slice(bytes) {
        Ok(body) => body,
        Err(e) => return Some(format!("a figure that is not JSON: {e}")),
    };
    let lines = body["panels"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|p| p["lines"].as_array().into_iter().flatten());
    for line in lines {
        let (x, y) = (line["x"].as_array(), line["y"].as_array());
        match (x, y) {
            (Some(x), Some(y)) if x.len() == y.len() => {
                if x.iter().any(|v| !v.as_f64().is_some_and(f64::is_finite)) {
                    return Some("a figure's x that is not a finite number".into());
                }
            }
            _ => return Some(format!("a figure's line without as many y as x: {line}")),
        }
    }
    None
}

/// Every number of a JSON answer finite (the writer refuses others: checked all the same),
/// and no spectrum of only zeros.
fn json_problem(bytes: &[u8], analysis: &str) -> Option<String> {
    let text = std::str::from_utf8(bytes).ok()?;
    if text.contains("NaN") || text.contains("Infinity") {
        return Some("a non-finite number in the JSON".into());
    }
    let body: Value = serde_json::from_str(text).ok()?;
    if analysis == "shock-response-spectrum" {
        let maximax = body["spectrum"]["maximax"].as_array()?;
        if !maximax.is_empty() && maximax.iter().all(|v| v.as_f64() == Some(0.0)) {
            return Some(format!(
                "a spectrum of zeros presented as an answer: {}",
                &text[..text.floor_char_boundary(300)]
            ));
        }
    }
    None
}

/// No cell of a CSV answer that is not a number, a word or empty where JSON has null.
fn csv_problem(bytes: &[u8]) -> Option<String> {
    let text = std::str::from_utf8(bytes).ok()?;
    for line in text.lines().skip(1) {
        for cell in line.split(',') {
            let lower = cell.to_ascii_lowercase();
            if lower == "null" || lower.contains("nan") || lower.contains("inf") {
                return Some(format!("a CSV cell {cell:?} in {line:?}"));
            }
        }
    }
    None
}

/// Every value of an Arrow answer's float columns finite.
fn arrow_problem(bytes: &[u8]) -> Option<String> {
    use arrow_array::Array;
    use arrow_array::Float64Array;
    let reader = match arrow_ipc::reader::StreamReader::try_new(
        std::io::Cursor::new(bytes.to_vec()),
        None,
    ) {
        Ok(r) => r,
        Err(e) => return Some(format!("not an Arrow stream: {e}")),
    };
    for batch in reader {
        let batch = match batch {
            Ok(b) => b,
            Err(e) => return Some(format!("an Arrow batch that cannot be read: {e}")),
        };
        for (i, column) in batch.columns().iter().enumerate() {
            let Some(floats) = column.as_any().downcast_ref::<Float64Array>() else {
                continue;
            };
            if let Some(bad) = floats.iter().flatten().find(|v| !v.is_finite()) {
                return Some(format!(
                    "the Arrow column {} holds {bad}",
                    batch.schema().field(i).name()
                ));
            }
        }
    }
    None
}

/// Each analysis's documented example, from the served spec.
fn examples(spec: &Value) -> Vec<(&'static str, Value)> {
    vibration_api::api::ANALYSES
        .iter()
        .map(|name| {
            let post = &spec["paths"][format!("/v1/{name}")]["post"];
            let reference = post["requestBody"]["content"]["application/json"]["schema"]["$ref"]
                .as_str()
                .unwrap_or_else(|| panic!("{name}: no request schema"));
            let schema = reference.rsplit('/').next().unwrap_or("");
            let example = spec["components"]["schemas"][schema]["example"].clone();
            assert!(example.is_object(), "{name}: no example in the spec");
            (*name, example)
        })
        .collect()
}

/// The cases: one field at a time at each value (every form), then, in the full sweep, each
/// pair of sibling fields at each pair of values (POST JSON and CSV).
fn cases(examples: &[(&'static str, Value)], full: bool) -> Vec<Case> {
    let values = values(full);
    let mut out = Vec::new();
    for (analysis, example) in examples {
        let mut found = Vec::new();
        leaves(example, &mut Vec::new(), &mut found);
        for leaf in &found {
            for &x in &values {
                let mut body = example.clone();
                set(&mut body, &leaf.path, written(leaf, x));
                out.push(Case {
                    analysis,
                    what: format!("{} = {x:e}", shown(&leaf.path)),
                    body,
                    every_form: true,
                });
            }
        }
        if !full {
            continue;
        }
        for (i, a) in found.iter().enumerate() {
            for b in &found[i + 1..] {
                // Fields of one object (not items of one list).
                let parent = |l: &Leaf| l.path[..l.path.len() - 1].to_vec();
                let field = |l: &Leaf| matches!(l.path.last(), Some(PathSeg::Key(_)));
                if parent(a) != parent(b) || !field(a) || !field(b) {
                    continue;
                }
                for &x in &values {
                    for &y in &values {
                        let mut body = example.clone();
                        set(&mut body, &a.path, written(a, x));
                        set(&mut body, &b.path, written(b, y));
                        out.push(Case {
                            analysis,
                            what: format!("{} = {x:e}, {} = {y:e}", shown(&a.path), shown(&b.path)),
                            body,
                            every_form: false,
                        });
                    }
                }
            }
        }
    }
    out
}

#[tokio::test]
async fn every_analysis_answers_or_refuses_extreme_values_alike_in_every_form() {
    let full = std::env::var("EXTREMES").is_ok_and(|v| v == "full");
    let (base, limit) = match std::env::var("EXTREMES_BASE") {
        // A release server: the 2 s.
        Ok(base) => (base, Duration::from_secs(2)),
        // The in-process debug build is some 20 times slower than release.
        Err(_) => (spawn_app().await.base, Duration::from_secs(30)),
    };
    let client = reqwest::Client::new();
    let spec: Value = crate::helpers::served_spec(&client, &base).await;
    let mut examples = examples(&spec);
    examples.extend(crate::helpers::further_examples());
    let cases = Arc::new(Mutex::new(cases(&examples, full)));
    let total = cases.lock().unwrap().len();
    let started = Instant::now();
    // Four clients at once, each taking the next case.
    let mut workers = tokio::task::JoinSet::new();
    for _ in 0..4 {
        let cases = cases.clone();
        let mut sweep = Sweep {
            base: base.clone(),
            client: client.clone(),
            limit,
            sent: 0,
            failures: Vec::new(),
        };
        workers.spawn(async move {
            loop {
                let case = cases.lock().unwrap().pop();
                let Some(case) = case else { break };
                sweep.run(&case).await;
            }
            (sweep.sent, sweep.failures)
        });
    }
    let (mut sent, mut failures) = (0, Vec::new());
    while let Some(done) = workers.join_next().await {
        let (n, f) = done.unwrap();
        sent += n;
        failures.extend(f);
    }
    println!(
        "extreme-value sweep ({}): {} analyses, {total} cases, {sent} requests in {:.1} s",
        if full { "full" } else { "subset" },
        examples.len(),
        started.elapsed().as_secs_f64()
    );
    failures.sort();
    assert!(
        failures.is_empty(),
        "{} of {sent} answers failed the sweep:\n{}",
        failures.len(),
        failures
            .iter()
            .take(
                std::env::var("EXTREMES_SHOW")
                    .ok()
                    .and_then(|n| n.parse().ok())
                    .unwrap_or(60)
            )
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
