use crate::helpers::spawn_app;
use serde_json::Value;

const SPEC_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");

#[tokio::test]
async fn health_reports_ok_and_the_crate_version() {
    let app = spawn_app().await;
    let answer = app.get("/health").await;
    assert_eq!(answer.status, 200);
    assert_eq!(answer.body["status"], "ok");
    assert_eq!(answer.body["version"], env!("CARGO_PKG_VERSION"));
}

/// Regenerate with `UPDATE_OPENAPI=1 cargo test --test api openapi`.
#[test]
fn committed_openapi_matches_the_generated_spec() {
    let generated = vibration_api::api::openapi_json();
    if std::env::var_os("UPDATE_OPENAPI").is_some() {
        std::fs::write(SPEC_PATH, &generated).expect("write openapi/openapi.json");
    }
    let committed = std::fs::read_to_string(SPEC_PATH).expect("openapi/openapi.json exists");
    assert!(
        committed == generated,
        "openapi/openapi.json is stale: run `UPDATE_OPENAPI=1 cargo test --test api openapi`"
    );
}

#[tokio::test]
async fn served_openapi_is_the_committed_file_byte_for_byte() {
    let app = spawn_app().await;
    let answer = app.get("/openapi.json").await;
    assert_eq!(answer.status, 200);
    assert_eq!(answer.content_type(), "application/json");
    let committed = std::fs::read_to_string(SPEC_PATH).expect("openapi/openapi.json exists");
    assert_eq!(answer.text, committed);
    assert_eq!(
        answer.body["openapi"].as_str().map(|v| &v[..3]),
        Some("3.1")
    );
}

/// Every property of every schema has a description; every scalar one an example.
#[test]
fn every_schema_field_has_a_description_and_an_example() {
    let spec = vibration_api::api::openapi();
    let schemas = spec["components"]["schemas"].as_object().expect("schemas");
    let mut missing = Vec::new();
    for (name, schema) in schemas {
        let Some(props) = schema["properties"].as_object() else {
            continue;
        };
        for (field, prop) in props {
            let is_ref = prop.get("$ref").is_some()
                || prop["oneOf"]
                    .as_array()
                    .is_some_and(|v| v.iter().any(|s| s.get("$ref").is_some()))
                || prop["items"].get("$ref").is_some()
                || prop["prefixItems"].is_array();
            // utoipa puts the description of an optional `$ref` field beside the `$ref`.
            let described = prop["description"].as_str().is_some_and(|d| !d.is_empty())
                || prop["oneOf"].as_array().is_some_and(|v| {
                    v.iter()
                        .any(|s| s["description"].as_str().is_some_and(|d| !d.is_empty()))
                });
            if !described {
                missing.push(format!("{name}.{field}: no description"));
            }
            if !is_ref && prop.get("example").is_none() && prop.get("examples").is_none() {
                missing.push(format!("{name}.{field}: no example"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "undocumented fields:\n{}",
        missing.join("\n")
    );
}

/// Every analysis but the batch has a GET form whose every query parameter is described, has
/// an example, and whose 200 lists the same content types as the POST's.
#[test]
fn every_get_parameter_has_a_description_and_an_example() {
    let spec = vibration_api::api::openapi();
    let mut missing = Vec::new();
    for (path, ops) in spec["paths"].as_object().expect("paths") {
        if !path.starts_with("/v1/") {
            continue;
        }
        if path == "/v1/batch" {
            assert!(ops.get("get").is_none());
            continue;
        }
        let get = &ops["get"];
        assert_eq!(
            get["responses"]["200"]["content"], ops["post"]["responses"]["200"]["content"],
            "{path}"
        );
        for code in ["304", "414", "422"] {
            assert!(
                get["responses"].get(code).is_some(),
                "{path} GET: no {code}"
            );
        }
        let params = get["parameters"].as_array().expect("parameters");
        assert!(params.len() > 1, "{path}");
        for p in params {
            let name = p["name"].as_str().unwrap_or("?");
            if p["description"].as_str().is_none_or(str::is_empty) {
                missing.push(format!("{path} {name}: no description"));
            }
            // A parameter given as JSON (`content`) has its example in its media type.
            let in_content = p["content"]
                .as_object()
                .is_some_and(|c| c.values().all(|m| m.get("example").is_some()));
            if p.get("example").is_none() && !in_content {
                missing.push(format!("{path} {name}: no example"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "undocumented parameters:\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_analysis_route_documents_its_error_responses() {
    let spec = vibration_api::api::openapi();
    for (path, item) in spec["paths"].as_object().expect("paths") {
        if !path.starts_with("/v1/") {
            continue;
        }
        let responses = &item["post"]["responses"];
        for status in ["200", "400", "404", "413", "415", "422", "500", "503"] {
            assert!(responses.get(status).is_some(), "{path} lacks {status}");
        }
        assert!(
            responses["422"]["content"]["application/problem+json"].is_object(),
            "{path}: 422 is not problem+json"
        );
    }
}

#[tokio::test]
async fn docs_page_is_served_and_points_at_the_local_spec() {
    let app = spawn_app().await;
    let page = app.get("/docs/").await;
    assert_eq!(page.status, 200);
    assert!(page.content_type().starts_with("text/html"));
    assert!(page.text.contains("swagger-ui"), "not the Swagger UI page");
    let init = app.get("/docs/swagger-initializer.js").await;
    assert_eq!(init.status, 200);
    assert!(init.text.contains("\"/openapi.json\""), "{}", init.text);
    assert!(
        init.text.contains("\"validatorUrl\": \"none\""),
        "{}",
        init.text
    );
    // Vendored assets: no CDN address anywhere in the page.
    assert!(
        !page.text.contains("https://"),
        "the docs page loads something remote"
    );
    let bundle = app.get("/docs/swagger-ui-bundle.js").await;
    assert_eq!(bundle.status, 200);
}

#[tokio::test]
async fn cors_allows_any_origin_without_credentials() {
    let app = spawn_app().await;
    let preflight = app
        .client
        .request(
            reqwest::Method::OPTIONS,
            format!("{}/v1/free-response", app.base),
        )
        .header("origin", "https://lab.example")
        .header("access-control-request-method", "POST")
        .header("access-control-request-headers", "content-type")
        .send()
        .await
        .expect("preflight");
    assert!(preflight.status().is_success());
    let headers = preflight.headers();
    assert_eq!(headers["access-control-allow-origin"], "*");
    assert!(headers.get("access-control-allow-credentials").is_none());
}

#[tokio::test]
async fn responses_are_gzipped_when_the_client_accepts_it() {
    let app = spawn_app().await;
    let send = |accept_encoding: Option<&str>| {
        let mut request = app
            .client
            .post(format!("{}/v1/free-response", app.base))
            .json(
                &serde_json::json!({"system": {"natural_frequency": 1, "damping_ratio": 0.1},
                                      "initial": {"displacement": 1}}),
            );
        if let Some(coding) = accept_encoding {
            request = request.header("accept-encoding", coding);
        }
        request.send()
    };
    let response = send(Some("gzip")).await.expect("request");
    assert_eq!(response.status(), 200);
    assert_eq!(response.headers()["content-encoding"], "gzip");
    let vary: Vec<_> = response.headers().get_all("vary").iter().cloned().collect();
    let bytes = response.bytes().await.expect("body");
    assert_eq!(&bytes[..2], &[0x1f, 0x8b], "not a gzip stream");
    // Without Accept-Encoding (the edge skips compression then) the same answer goes out as it
    // is, and says to caches that it depends on the header all the same.
    let plain = send(None).await.expect("request");
    assert!(plain.headers().get("content-encoding").is_none());
    let plain_vary: Vec<_> = plain.headers().get_all("vary").iter().cloned().collect();
    assert_eq!(plain_vary, vary);
    assert!(vary.iter().any(|v| v == "accept-encoding"), "{vary:?}");
}

#[tokio::test]
async fn openapi_lists_every_route_the_server_answers() {
    let app = spawn_app().await;
    let spec: Value = app.get("/openapi.json").await.body;
    let paths: Vec<&str> = spec["paths"]
        .as_object()
        .expect("paths")
        .keys()
        .map(String::as_str)
        .collect();
    for path in [
        "/health",
        "/openapi.json",
        "/v1/free-response",
        "/v1/damping-conversions",
    ] {
        assert!(paths.contains(&path), "{path} missing from the spec");
    }
}

#[tokio::test]
async fn every_answer_carries_a_request_id_kept_from_the_client_or_generated() {
    let app = spawn_app().await;
    let given = app
        .client
        .get(format!("{}/health", app.base))
        .header("x-request-id", "portal-42")
        .send()
        .await
        .expect("sent");
    assert_eq!(given.headers()["x-request-id"], "portal-42");
    let a = app.get("/nope").await;
    let b = app.get("/health").await;
    let (ida, idb) = (
        a.headers["x-request-id"].to_str().unwrap(),
        b.headers["x-request-id"].to_str().unwrap(),
    );
    assert!(!ida.is_empty() && ida != idb, "{ida} vs {idb}");
}

#[tokio::test]
async fn metrics_count_requests_per_route_and_status() {
    let app = spawn_app().await;
    app.get("/health").await;
    app.post(
        "/v1/free-response",
        serde_json::json!({"system": {"natural_frequency": 1}}),
    )
    .await;
    app.post("/v1/free-response", serde_json::json!({"system": {}}))
        .await;
    app.get("/nope").await;
    let m = app.get("/metrics").await;
    assert_eq!(m.status, 200);
    // Served exactly as the spec documents it.
    let spec = app.get("/openapi.json").await;
    let documented = spec.body["paths"]["/metrics"]["get"]["responses"]["200"]["content"]
        .as_object()
        .expect("the spec documents /metrics' content")
        .keys()
        .cloned()
        .collect::<Vec<_>>();
    assert_eq!(documented, [m.content_type()]);
    for line in [
        r#"http_requests_total{route="/health",method="GET",status="200"} 1"#,
        r#"http_requests_total{route="/v1/free-response",method="POST",status="200"} 1"#,
        r#"http_requests_total{route="/v1/free-response",method="POST",status="422"} 1"#,
        r#"http_requests_total{route="unmatched",method="GET",status="404"} 1"#,
        r#"http_request_duration_seconds_count{route="/health",method="GET",status="200"} 1"#,
        // No log writer in this process (its logs go nowhere): none dropped.
        "log_lines_dropped_total 0",
    ] {
        assert!(m.text.contains(line), "missing {line} in\n{}", m.text);
    }
}

#[tokio::test]
async fn small_answers_are_gzipped_large_and_streamed_ones_are_sent_whole_uncompressed() {
    // Compressing a streamed answer (up to 85 MB) would hold an async worker for seconds: it
    // goes out as it is, complete, even to a client that takes gzip.
    let app = spawn_app().await;
    let ask = |points: u32| {
        app.client
            .post(format!("{}/v1/free-response", app.base))
            .header("accept-encoding", "gzip")
            .json(&serde_json::json!({"system": {"natural_frequency": 3},
                                      "initial": {"displacement": 1},
                                      "samples": {"points": points}}))
            .send()
    };
    let streamed = ask(50_000).await.expect("sent");
    assert_eq!(streamed.status(), 200);
    assert!(streamed.headers().get("content-encoding").is_none());
    let bytes = streamed.bytes().await.expect("the whole stream arrives");
    let body: serde_json::Value = serde_json::from_slice(&bytes).expect("complete JSON");
    assert_eq!(
        body["series"]["time_s"].as_array().map(Vec::len),
        Some(50_000)
    );
    let small = ask(500).await.expect("sent");
    assert_eq!(small.status(), 200);
    assert_eq!(small.headers()["content-encoding"], "gzip");
    let gz = small.bytes().await.expect("the gzip body arrives");
    assert_eq!(&gz[..2], &[0x1f, 0x8b]);
    assert_eq!(app.get("/health").await.status, 200);
}

/// The `.rs` files under `dir`, in its folders too, in order.
fn rust_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// Every schema component has one name: utoipa keys components by the type's name, so two
/// documented types called alike (`InitialInput` in two modules) would silently share one
/// schema, and one of them be documented wrong.
#[test]
fn no_two_documented_types_share_a_component_name() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/api");
    let mut seen = std::collections::BTreeMap::new();
    for path in rust_files(&dir) {
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            if !(line.contains("derive(") && line.contains("ToSchema")) {
                continue;
            }
            // The item the derive is on: the next `pub struct` or `pub enum` line.
            let Some(item) = lines[i + 1..]
                .iter()
                .take(8)
                .find(|l| l.starts_with("pub struct ") || l.starts_with("pub enum "))
            else {
                continue;
            };
            let name: String = item
                .split_whitespace()
                .nth(2)
                .unwrap()
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let file = path
                .strip_prefix(&dir)
                .unwrap()
                .to_string_lossy()
                .to_string();
            if let Some(other) = seen.insert(name.clone(), file.clone()) {
                panic!("{name} is documented in both {other} and {file}");
            }
        }
    }
    assert!(
        seen.len() > 50,
        "found only {} documented types",
        seen.len()
    );
}

/// Every analysis names its key answers (`x-summary`), and each is in the answer to its own
/// example: the playground's and the embeds' results cannot point at nothing.
#[tokio::test]
async fn every_analysis_summary_points_into_its_answer() {
    let app = spawn_app().await;
    let spec = app.get("/openapi.json").await.body;
    let schemas = &spec["components"]["schemas"];
    for route in vibration_api::api::ANALYSES {
        let post = &spec["paths"][format!("/v1/{route}")]["post"];
        let summary = post["x-summary"]
            .as_array()
            .unwrap_or_else(|| panic!("{route}: no x-summary"));
        assert!(summary.len() >= 3, "{route}: {} key answers", summary.len());
        assert_eq!(
            spec["paths"][format!("/v1/{route}")]["get"]["x-summary"],
            post["x-summary"]
        );
        let request = post["requestBody"]["content"]["application/json"]["schema"]["$ref"]
            .as_str()
            .unwrap()
            .rsplit('/')
            .next()
            .unwrap();
        let example = schemas[request]["example"].clone();
        let a = app.post(&format!("/v1/{route}"), example).await;
        assert_eq!(a.status, 200, "{route}: {}", a.text);
        for item in summary {
            let pointer = item["pointer"].as_str().unwrap();
            assert!(!item["label"].as_str().unwrap().is_empty());
            // Present (it may be null, when it does not apply to this request).
            let parent = pointer.rsplit_once('/').map_or("", |(p, _)| p);
            let here = a.body.pointer(pointer).is_some()
                || a.body.pointer(parent).is_some_and(Value::is_null);
            // An optional item of a list (a second balancing plane) may be absent.
            let optional_item = pointer
                .split('/')
                .any(|part| part.parse::<usize>().is_ok_and(|i| i > 0));
            assert!(
                here || optional_item,
                "{route}: {pointer} is not in the answer {}",
                a.text
            );
        }
    }
}

/// The modules of `src/` as paths (`api::request::input`), each with its file.
fn modules() -> std::collections::BTreeMap<String, std::path::PathBuf> {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    rust_files(&src)
        .into_iter()
        .filter_map(|path| {
            let rel = path.strip_prefix(&src).ok()?.with_extension("");
            let mut parts: Vec<String> = rel
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if parts.last().is_some_and(|p| p == "mod") {
                parts.pop();
            }
            let name = parts.join("::");
            (name != "lib" && name != "main").then_some((name, path))
        })
        .collect()
}

/// The modules a module's code (not its comments or tests) names by `crate::` paths, braces
/// included (`crate::api::{ctx::Ctx, config::Config}`).
fn uses(
    me: &str,
    text: &str,
    known: &std::collections::BTreeMap<String, std::path::PathBuf>,
) -> std::collections::BTreeSet<String> {
    let code: String = text
        .split("#[cfg(test)]")
        .next()
        .unwrap_or("")
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    let ident = |c: char| c.is_alphanumeric() || c == '_' || c == ':';
    let mut paths = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        let head: String = rest.chars().take_while(|c| ident(*c)).collect();
        let after = &rest[head.len()..];
        if head.ends_with("::") && after.starts_with('{') {
            let inner = &after[1..after.find('}').unwrap_or(1)];
            paths.extend(
                inner
                    .split(',')
                    .map(|item| format!("{head}{}", item.trim())),
            );
        } else {
            paths.push(head);
        }
    }
    let mut out = std::collections::BTreeSet::new();
    for path in paths {
        let segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
        let module = (1..=segments.len())
            .rev()
            .map(|k| segments[..k].join("::"))
            .find(|m| known.contains_key(m));
        if let Some(m) = module
            && m != me
            && !me.starts_with(&format!("{m}::"))
        {
            out.insert(m);
        }
    }
    out
}

/// The layout's rule, held: no import cycle among the modules of `src/`, and no analysis
/// module named by any module but the registry (`api::analyses`), so none imports another.
#[test]
fn the_modules_import_one_way_and_analyses_only_through_the_registry() {
    let known = modules();
    let graph: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> = known
        .iter()
        .map(|(m, path)| {
            (
                m.clone(),
                uses(m, &std::fs::read_to_string(path).unwrap(), &known),
            )
        })
        .collect();
    for (m, deps) in &graph {
        for d in deps {
            if d.starts_with("api::analyses::") {
                assert_eq!(m, "api::analyses", "{m} imports the analysis {d}");
            }
        }
    }
    // A depth-first walk: a module met again on the current path closes a cycle.
    fn walk<'a>(
        m: &'a str,
        graph: &'a std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
        path: &mut Vec<&'a str>,
        done: &mut std::collections::BTreeSet<&'a str>,
    ) {
        if let Some(i) = path.iter().position(|p| *p == m) {
            panic!("an import cycle: {} → {m}", path[i..].join(" → "));
        }
        if !done.insert(m) {
            return;
        }
        path.push(m);
        for d in &graph[m] {
            walk(d, graph, path, done);
        }
        path.pop();
    }
    let mut done = std::collections::BTreeSet::new();
    for m in graph.keys() {
        walk(m, &graph, &mut Vec::new(), &mut done);
    }
    // The HTTP layer's modules (the solver is a crate of its own: `crates/solver`).
    assert!(graph.len() > 40, "found {} modules", graph.len());
    // And between the folders of src/api (each a part: `request`, `response`, …; a file of
    // its own at the top, `ctx.rs`, is a part too): the arrows point one way there as well.
    let api = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/api");
    let part = |m: &str| -> String {
        let segments: Vec<&str> = m.split("::").collect();
        match segments.as_slice() {
            ["api", folder, _, ..] if api.join(folder).is_dir() => format!("api::{folder}"),
            _ => m.to_string(),
        }
    };
    let mut parts: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> =
        std::collections::BTreeMap::new();
    for (m, deps) in &graph {
        let from = part(m);
        let entry = parts.entry(from.clone()).or_default();
        entry.extend(deps.iter().map(|d| part(d)).filter(|d| *d != from));
    }
    for deps in parts.clone().values() {
        for d in deps {
            parts.entry(d.clone()).or_default();
        }
    }
    let mut done = std::collections::BTreeSet::new();
    for m in parts.keys() {
        walk(m, &parts, &mut Vec::new(), &mut done);
    }
    assert!(parts.len() > 12, "found {} parts", parts.len());
}

/// Code lines of a Rust file as `scripts/code-lines.py` counts them: not blank, not a
/// comment, before the file's `#[cfg(test)]`.
fn code_lines(text: &str) -> usize {
    let mut n = 0;
    let mut in_block = false;
    for line in text.lines() {
        let s = line.trim();
        if s.starts_with("#[cfg(test)]") {
            break;
        }
        if in_block {
            in_block = !s.contains("*/");
            continue;
        }
        if s.starts_with("/*") {
            in_block = !s.contains("*/");
            continue;
        }
        if !s.is_empty() && !s.starts_with("//") {
            n += 1;
        }
    }
    n
}

/// A file holds one thing: none of the service's or its crates' sources is over 900 code
/// lines before its tests (a file that grows past it is split where it holds several).
#[test]
fn no_source_file_is_over_nine_hundred_code_lines() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    assert_eq!(code_lines("a\n\n// c\n/* x\ny */\nb\n#[cfg(test)]\nc\n"), 2);
    let mut dirs = vec![root.join("src")];
    for entry in std::fs::read_dir(root.join("crates")).unwrap() {
        dirs.push(entry.unwrap().path().join("src"));
    }
    let mut seen = 0;
    let mut over = Vec::new();
    for dir in &dirs {
        for path in rust_files(dir) {
            seen += 1;
            let n = code_lines(&std::fs::read_to_string(&path).unwrap());
            if n > 900 {
                over.push(format!("{} has {n}", path.display()));
            }
        }
    }
    assert!(seen > 60, "found {seen} files");
    assert!(over.is_empty(), "over 900 code lines: {over:?}");
}

/// The field names of the `#[request]`-declared types of an analysis module, and the lines
/// their declarations take (the attribute, the type's own attributes and its fields).
fn declared_fields(lines: &[&str]) -> (std::collections::BTreeSet<String>, Vec<(usize, usize)>) {
    let mut names = std::collections::BTreeSet::new();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].starts_with("#[request") {
            let start = i;
            while i < lines.len() && !lines[i].starts_with("pub struct") {
                i += 1;
            }
            while i < lines.len() && lines[i] != "}" {
                let field = lines[i].trim_start().trim_start_matches("pub ");
                if !field.starts_with("///")
                    && !field.starts_with("#[")
                    && let Some((name, _)) = field.split_once(": ")
                    && name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '#')
                {
                    names.insert(name.trim_start_matches("r#").to_string());
                }
                i += 1;
            }
            spans.push((start, i));
        }
        i += 1;
    }
    (names, spans)
}

/// Issue "Say each request once": a request's fields are named in its declaration and
/// nowhere else in its module. Outside the `#[request]` types, no string literal is a JSON
/// Pointer or a path (`/force/frequency`, `sweep.points`) through a request field, nor a
/// field's name handed to a pointer, a path or the solver (`Param::Request("frequency")`):
/// those are built from `Type::KEYS`. The answers' own pointers (`SUMMARY`) and the labels of
/// tables and plots name the answer, not the request, and are not looked at.
#[test]
fn no_analysis_restates_a_request_field_outside_its_declaration() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/api/analyses");
    let mut found = Vec::new();
    let mut declared = 0;
    for path in rust_files(&dir) {
        if path.ends_with("mod.rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        let lines: Vec<&str> = code.lines().collect();
        let (names, spans) = declared_fields(&lines);
        assert!(!names.is_empty(), "{}: no #[request] type", path.display());
        declared += names.len();
        let mut in_summary = false;
        for (n, line) in lines.iter().enumerate() {
            if line.contains("const SUMMARY") {
                in_summary = true;
            }
            if in_summary {
                in_summary = !line.trim_end().ends_with("];");
                continue;
            }
            let t = line.trim_start();
            if t.starts_with("//") || spans.iter().any(|(a, b)| (*a..=*b).contains(&n)) {
                continue;
            }
            for (i, literal) in line.split('"').enumerate().filter(|(i, _)| i % 2 == 1) {
                let pathlike = !literal.is_empty()
                    && literal
                        .chars()
                        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_/.".contains(c));
                if !pathlike {
                    continue;
                }
                let segments: Vec<&str> = literal.split(['/', '.']).collect();
                let named = segments.iter().any(|s| names.contains(*s));
                let before = line.split('"').take(i).collect::<Vec<_>>().join("\"");
                let handed = ["Param::Request(", "pointer(", "path(", ".error(", "field("]
                    .iter()
                    .any(|call| {
                        before.trim_end().ends_with(call) || before.contains(&format!("{call}&"))
                    });
                if named && (segments.len() > 1 || handed) {
                    found.push(format!(
                        "{}:{}: \"{literal}\"",
                        path.file_name().unwrap().to_string_lossy(),
                        n + 1
                    ));
                }
            }
        }
    }
    assert!(declared > 150, "only {declared} declared fields found");
    // Nor is a request read by hand: the Reader's field-by-field calls are the declarations'.
    for path in rust_files(&dir) {
        let text = std::fs::read_to_string(&path).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        for call in [
            ".quantity(",
            ".child(",
            ".count(",
            ".one_of(",
            ".at_most_one(",
            ".list(",
            "present(",
            "read_columns(",
            ".object(",
            "schema_fields",
        ] {
            if code.contains(call) {
                found.push(format!("{}: reads `{call}` by hand", path.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "request fields restated as strings:\n{}",
        found.join("\n")
    );
}

/// `--log-format json`: the binary's log lines are JSON objects, the request's id in its line,
/// and the last line (written at shutdown by the log thread) is not lost.
#[test]
fn the_binary_logs_json_lines_with_the_request_id() {
    use std::io::{BufRead, BufReader, Read, Write};
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_vibration-api"))
        .args(["--port", &port.to_string(), "--log-format", "json"])
        .env_remove("RUST_LOG")
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let stdout = child.stdout.take().expect("its stdout");
    let mut lines = BufReader::new(stdout).lines();
    let first = lines.next().expect("a line").expect("text");
    let started: serde_json::Value = serde_json::from_str(&first).expect("a JSON line");
    assert_eq!(started["level"], "INFO", "{first}");
    let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).expect("connects");
    s.write_all(b"GET /health HTTP/1.1\r\nHost: x\r\nx-request-id: log-test-42\r\nConnection: close\r\n\r\n")
        .expect("sent");
    let mut answer = String::new();
    s.read_to_string(&mut answer).expect("answered");
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    let line = lines
        .by_ref()
        .map(|l| l.expect("text"))
        .find(|l| l.contains("log-test-42"))
        .expect("the request's line");
    let logged: serde_json::Value = serde_json::from_str(&line).expect("a JSON line");
    assert_eq!(logged["span"]["request_id"], "log-test-42", "{line}");
    assert_eq!(logged["span"]["uri"], "/health", "{line}");
    assert_eq!(logged["target"], "vibration_api::access", "{line}");
    assert_eq!(logged["fields"]["status"], 200, "{line}");
    assert!(logged["fields"]["latency_ms"].as_f64().is_some(), "{line}");
    // SIGTERM: the lines written at shutdown reach stdout (the log thread is flushed).
    let pid = child.id().to_string();
    std::process::Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .expect("kill runs");
    let rest: Vec<String> = lines.map(|l| l.expect("text")).collect();
    assert!(child.wait().expect("exits").success());
    assert!(
        rest.iter().any(|l| l.contains("\"stopped\"")),
        "the last line: {rest:?}"
    );
}
