//! Every example in the README, run against the real server and compared with the answer shown.
//!
//! An example is a ```` ```sh ```` block whose command is `curl … localhost:8080…`, followed by
//! the block of its answer (```` ```json ```` or ```` ```text ````). The shown answer is compared
//! with the served one:
//!
//! - numbers to 12 significant digits (relative 1e-12), everything else exactly;
//! - an object lists every member of the answer, unless it has a member `"..."` (its value is
//!   a comment for the reader): then the members not shown are elided;
//! - the string `"..."` stands for any value;
//! - arrays have the answer's length;
//! - CSV text is compared line by line and cell by cell (numbers as above).
//!
//! So the README cannot drift from the service without this test failing.

use crate::helpers::spawn_app;
use serde_json::Value;
use std::process::Command;

const ELIDED: &str = "...";

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).expect("README.md")
}

/// The fenced blocks of a Markdown text as (info string, body), in order.
fn fenced_blocks(markdown: &str) -> Vec<(String, String)> {
    let mut blocks = Vec::new();
    let mut open: Option<(String, String)> = None;
    for line in markdown.lines() {
        let trimmed = line.trim_start();
        match open.as_mut() {
            None if trimmed.starts_with("```") => {
                open = Some((
                    trimmed.trim_start_matches('`').trim().to_string(),
                    String::new(),
                ));
            }
            None => {}
            Some(_) if trimmed.starts_with("```") => blocks.extend(open.take()),
            Some((_, body)) => {
                body.push_str(line);
                body.push('\n');
            }
        }
    }
    blocks
}

/// A shell command's words: single and double quotes, backslash escapes, `\` + newline joins.
fn shell_words(command: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut chars = command.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                let w = word.get_or_insert_with(String::new);
                for c in chars.by_ref() {
                    if c == '\'' {
                        break;
                    }
                    w.push(c);
                }
            }
            '"' => {
                let w = word.get_or_insert_with(String::new);
                while let Some(c) = chars.next() {
                    match c {
                        '"' => break,
                        '\\' => w.extend(chars.next()),
                        c => w.push(c),
                    }
                }
            }
            '\\' => match chars.next() {
                Some('\n') | None => {}
                Some(c) => word.get_or_insert_with(String::new).push(c),
            },
            c if c.is_whitespace() => words.extend(word.take()),
            c => word.get_or_insert_with(String::new).push(c),
        }
    }
    words.extend(word);
    words
}

/// One README example: the request a curl command makes, and the answer shown after it.
struct Example {
    line: String,
    url: String,
    headers: Vec<(String, String)>,
    body: Option<String>,
    shown: String,
    shown_kind: String,
}

fn examples(markdown: &str) -> Vec<Example> {
    let blocks = fenced_blocks(markdown);
    let mut examples = Vec::new();
    for (i, (info, command)) in blocks.iter().enumerate() {
        if info != "sh" || !command.trim_start().starts_with("curl ") {
            continue;
        }
        let (kind, shown) = blocks
            .get(i + 1)
            .filter(|(kind, _)| kind == "json" || kind == "text")
            .unwrap_or_else(|| panic!("the example `{command}` has no answer after it"));
        let words = shell_words(command);
        let mut url = None;
        let mut headers = Vec::new();
        let mut body = None;
        let mut args = words.iter().skip(1);
        while let Some(arg) = args.next() {
            match arg.as_str() {
                "-s" => {}
                "-H" => {
                    let header = args.next().expect("-H takes a header");
                    let (name, value) = header.split_once(':').expect("a header is name: value");
                    headers.push((name.trim().to_string(), value.trim().to_string()));
                }
                "-d" | "--data-binary" => {
                    body = Some(args.next().expect("-d takes a body").clone())
                }
                other if other.starts_with("localhost:8080/") => url = Some(other.to_string()),
                other => {
                    panic!("the example `{command}` uses `{other}`, which this test cannot run")
                }
            }
        }
        examples.push(Example {
            line: command.lines().next().unwrap_or_default().to_string(),
            url: url.unwrap_or_else(|| panic!("the example `{command}` names no URL")),
            headers,
            body,
            shown: shown.clone(),
            shown_kind: kind.clone(),
        });
    }
    examples
}

fn numbers_agree(shown: f64, served: f64) -> bool {
    shown == served || (shown - served).abs() <= 1e-12 * shown.abs().max(served.abs())
}

/// Where the served JSON differs from the shown one, by JSON pointer.
fn json_differences(shown: &Value, served: &Value, at: &str, out: &mut Vec<String>) {
    match (shown, served) {
        (Value::String(s), _) if s == ELIDED => {}
        (Value::Object(shown), Value::Object(served)) => {
            for (key, value) in shown {
                if key == ELIDED {
                    continue;
                }
                match served.get(key) {
                    Some(got) => json_differences(value, got, &format!("{at}/{key}"), out),
                    None => out.push(format!("{at}/{key}: shown, but not in the answer")),
                }
            }
            if !shown.contains_key(ELIDED) {
                for key in served.keys().filter(|k| !shown.contains_key(*k)) {
                    out.push(format!(
                        "{at}/{key}: in the answer ({}), not shown and no \"...\" member",
                        served[key]
                    ));
                }
            }
        }
        (Value::Array(shown), Value::Array(served)) => {
            if shown.len() != served.len() {
                out.push(format!(
                    "{at}: {} items shown, {} served",
                    shown.len(),
                    served.len()
                ));
            }
            for (i, (s, g)) in shown.iter().zip(served).enumerate() {
                json_differences(s, g, &format!("{at}/{i}"), out);
            }
        }
        (Value::Number(s), Value::Number(g)) => {
            let (s, g) = (
                s.as_f64().unwrap_or(f64::NAN),
                g.as_f64().unwrap_or(f64::NAN),
            );
            if !numbers_agree(s, g) {
                out.push(format!("{at}: shown {s}, served {g}"));
            }
        }
        (s, g) if s == g => {}
        (s, g) => out.push(format!("{at}: shown {s}, served {g}")),
    }
}

fn text_differences(shown: &str, served: &str, out: &mut Vec<String>) {
    let (shown, served): (Vec<_>, Vec<_>) = (shown.lines().collect(), served.lines().collect());
    if shown.len() != served.len() {
        out.push(format!(
            "{} lines shown, {} served",
            shown.len(),
            served.len()
        ));
    }
    for (n, (s, g)) in shown.iter().zip(&served).enumerate() {
        let (s_cells, g_cells): (Vec<_>, Vec<_>) = (s.split(',').collect(), g.split(',').collect());
        let agree = s_cells.len() == g_cells.len()
            && s_cells.iter().zip(&g_cells).all(|(a, b)| {
                match (a.parse::<f64>(), b.parse::<f64>()) {
                    (Ok(a), Ok(b)) => numbers_agree(a, b),
                    _ => a == b,
                }
            });
        if !agree {
            out.push(format!("line {}: shown `{s}`, served `{g}`", n + 1));
        }
    }
}

#[test]
fn the_comparison_catches_what_it_must() {
    let served: Value = serde_json::json!({"a": 1.0, "b": {"c": [1, 2], "d": "x"}, "e": null});
    let differences = |shown: Value| {
        let mut out = Vec::new();
        json_differences(&shown, &served, "", &mut out);
        out
    };
    assert!(
        differences(serde_json::json!({"a": 1.0, "b": {"...": "", "c": [1, 2]}, "e": null}))
            .is_empty()
    );
    assert!(differences(serde_json::json!({"a": "...", "b": "...", "e": null})).is_empty());
    // A member left out without "...", a wrong number at the 11th digit, a short array.
    assert_eq!(
        differences(serde_json::json!({"a": 1.0, "b": "..."})).len(),
        1
    );
    assert_eq!(
        differences(serde_json::json!({"a": 1.00000000001, "b": "...", "e": null})).len(),
        1
    );
    assert_eq!(
        differences(serde_json::json!({"...": "", "b": {"...": "", "c": [1]}})).len(),
        1
    );
    let mut out = Vec::new();
    text_differences("t,x\n0.0,1.0\n", "t,x\n0.0,1.0000000000001\n", &mut out);
    assert!(out.is_empty(), "{out:?}");
    text_differences("t,x\n0.0,1.0\n", "t,x\n0.0,1.01\n", &mut out);
    assert_eq!(out.len(), 1);
}

#[tokio::test]
async fn every_readme_example_answers_as_shown() {
    let readme = readme();
    let examples = examples(&readme);
    assert!(
        examples.len() >= 17,
        "found only {} curl examples in the README",
        examples.len()
    );
    let app = spawn_app().await;
    let mut failures = Vec::new();
    for example in &examples {
        let url = example.url.replacen("localhost:8080", &app.base, 1);
        let mut request = match example.body {
            Some(ref body) => app.client.post(&url).body(body.clone()),
            None => app.client.get(&url),
        };
        for (name, value) in &example.headers {
            request = request.header(name, value);
        }
        let response = request
            .send()
            .await
            .expect("the example's request was sent");
        let served = response.text().await.expect("the answer was read");
        let mut out = Vec::new();
        if example.shown_kind == "json" {
            let shown: Value = serde_json::from_str(&example.shown).unwrap_or_else(|e| {
                panic!("the answer shown for `{}` is not JSON: {e}", example.line)
            });
            match serde_json::from_str::<Value>(&served) {
                Ok(served) => json_differences(&shown, &served, "", &mut out),
                Err(_) => out.push(format!("the answer is not JSON: {served}")),
            }
        } else {
            text_differences(&example.shown, &served, &mut out);
        }
        if !out.is_empty() {
            failures.push(format!(
                "`{}`:\n  {}\n  served: {served}",
                example.line,
                out.join("\n  ")
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "README examples that no longer answer as shown:\n{}",
        failures.join("\n")
    );
}

/// The `--help` shown in the README is the binary's, word for word.
#[test]
fn the_readme_shows_the_binarys_help() {
    let readme = readme();
    let blocks = fenced_blocks(&readme);
    let shown = blocks
        .windows(2)
        .find(|pair| pair[0].0 == "sh" && pair[0].1.trim() == "target/release/vibration-api --help")
        .map(|pair| pair[1].1.clone())
        .expect("the README shows `target/release/vibration-api --help` and its output");
    // With no environment: a variable that is set (HOST, PORT) would show in the help.
    let output = Command::new(env!("CARGO_BIN_EXE_vibration-api"))
        .arg("--help")
        .env_clear()
        .output()
        .expect("the binary runs");
    assert!(output.status.success());
    let help = String::from_utf8(output.stdout).expect("UTF-8 help");
    assert_eq!(
        shown.trim_end(),
        help.trim_end(),
        "the README's --help is out of date"
    );
}

/// Every route whose body limit is raised for its tables is named where the limit is stated:
/// in `--help` and in the README's configuration table, from the list the router uses.
#[test]
fn every_route_with_a_larger_body_limit_is_named_in_help_and_readme() {
    let output = Command::new(env!("CARGO_BIN_EXE_vibration-api"))
        .arg("--help")
        .env_clear()
        .output()
        .expect("the binary runs");
    let help = String::from_utf8(output.stdout).expect("UTF-8 help");
    let readme = readme();
    let row = readme
        .lines()
        .find(|l| l.starts_with("| `--max-body-bytes`"))
        .expect("the configuration table has --max-body-bytes");
    let routes = vibration_api::api::large_body_routes();
    assert!(!routes.is_empty());
    for (name, bytes) in routes {
        let stated = if ["spectral-density", "fatigue-damage"].contains(&name) {
            48
        } else if name == "frf" {
            96
        } else {
            8
        };
        assert_eq!(
            bytes,
            stated * 1024 * 1024,
            "{name}: the {stated} MiB stated"
        );
        // --help wraps its lines: compare without the wrapping.
        let flat = help.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(flat.contains(name), "--help does not name {name}");
        assert!(
            row.contains(name),
            "the README's table does not name {name}"
        );
    }
}

/// The field tables of each analysis, generated from the spec (so that they say what the spec
/// says): in the README between `<!-- fields: <analysis> -->` and `<!-- /fields -->`.
/// Regenerate with `UPDATE_README=1 cargo test --test api readme`.
/// The README's Rust example is the solver crate's own, which runs as its doc test: the two
/// cannot drift apart.
#[test]
fn the_readme_rust_example_is_the_solver_crates_doc_test() {
    let readme = readme();
    let shown = readme
        .split_once("```rust\n")
        .and_then(|(_, rest)| rest.split_once("```"))
        .map(|(code, _)| code.to_string())
        .expect("a ```rust block in the README");
    let lib = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/solver/src/lib.rs"
    ))
    .expect("the solver crate's lib.rs");
    let doc: String = lib
        .lines()
        .take_while(|l| l.starts_with("//!"))
        .map(|l| {
            l.strip_prefix("//! ")
                .unwrap_or(l.strip_prefix("//!").unwrap_or(l))
        })
        .collect::<Vec<_>>()
        .join("\n");
    let example = doc
        .split_once("```\nuse ")
        .and_then(|(_, rest)| rest.split_once("\n```"))
        .map(|(code, _)| format!("use {code}\n"))
        .expect("an example in the crate's docs");
    assert_eq!(
        shown, example,
        "the README's example differs from the crate's doc test"
    );
}

#[test]
fn the_readme_field_tables_are_the_specs() {
    let spec: Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json"))
            .expect("openapi/openapi.json"),
    )
    .expect("the spec is JSON");
    let readme = readme();
    let mut updated = String::new();
    let mut rest = readme.as_str();
    let mut seen = Vec::new();
    while let Some((before, after)) = rest.split_once("<!-- fields: ") {
        let (analysis, after) = after
            .split_once(" -->")
            .expect("a fields marker ends with -->");
        let (_, after) = after
            .split_once("<!-- /fields -->")
            .expect("a fields marker is closed by <!-- /fields -->");
        updated.push_str(before);
        updated.push_str(&format!("<!-- fields: {analysis} -->\n"));
        updated.push_str(&field_tables(&spec, analysis));
        updated.push_str("<!-- /fields -->");
        seen.push(analysis.to_string());
        rest = after;
    }
    updated.push_str(rest);
    // Every analysis has its tables.
    let analyses: Vec<String> = spec["paths"]
        .as_object()
        .expect("paths")
        .iter()
        .filter(|(path, item)| path.starts_with("/v1/") && item.get("post").is_some())
        .map(|(path, _)| path["/v1/".len()..].to_string())
        .collect();
    for analysis in &analyses {
        assert!(
            seen.contains(analysis),
            "the README has no field tables for {analysis}: add `<!-- fields: {analysis} --><!-- /fields -->` to its section"
        );
    }
    if std::env::var_os("UPDATE_README").is_some() {
        std::fs::write(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"), &updated)
            .expect("README.md written");
        return;
    }
    assert!(
        updated == readme,
        "the README's field tables differ from the spec: run `UPDATE_README=1 cargo test --test api readme`"
    );
}

/// A schema with its `$ref` followed.
fn resolved<'a>(spec: &'a Value, schema: &'a Value) -> &'a Value {
    let mut schema = schema;
    for _ in 0..8 {
        match schema["$ref"].as_str() {
            Some(r) => {
                schema = spec
                    .pointer(r.trim_start_matches('#'))
                    .unwrap_or(&Value::Null)
            }
            None => break,
        }
    }
    schema
}

/// The object schema among a schema and its `oneOf` alternatives.
fn object_schema<'a>(spec: &'a Value, schema: &'a Value) -> Option<&'a Value> {
    let schema = resolved(spec, schema);
    if schema.get("properties").is_some() {
        return Some(schema);
    }
    schema["oneOf"]
        .as_array()?
        .iter()
        .map(|alt| resolved(spec, alt))
        .find(|alt| alt.get("properties").is_some())
}

/// Rows (dotted name, required, description) of an object's fields, nested objects flattened
/// to three levels; `skip` names the prefixes documented elsewhere (the system object, the
/// properties block), whose own row is kept.
fn field_rows(
    spec: &Value,
    schema: &Value,
    prefix: &str,
    skip: &[&str],
    trail: &mut Vec<String>,
    rows: &mut Vec<(String, bool, String, String)>,
) {
    let Some(object) = object_schema(spec, schema) else {
        return;
    };
    let required: Vec<&str> = object["required"]
        .as_array()
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let Some(properties) = object["properties"].as_object() else {
        return;
    };
    for (name, field) in properties {
        let dotted = format!("{prefix}{name}");
        let target = resolved(spec, field);
        // utoipa writes the doc of an optional nested object beside the `$ref` in its `oneOf`.
        let beside_ref = field["oneOf"]
            .as_array()
            .and_then(|alts| alts.iter().find_map(|alt| alt["description"].as_str()));
        let description = field["description"]
            .as_str()
            .or(beside_ref)
            .or(target["description"].as_str())
            .or_else(|| object_schema(spec, field).and_then(|o| o["description"].as_str()))
            .unwrap_or("");
        // The first paragraph: the rest is the spec's note on units, said once in the README.
        let description = description
            .split("\n\n")
            .next()
            .unwrap_or("")
            .replace('\n', " ")
            .replace('|', "\\|");
        // The spec's `x-unit` (on an array's items), with a torsional system's beside it.
        let unit_of = |key: &str| {
            [field, &field["items"], target, &target["items"]]
                .iter()
                .find_map(|n| n[key].as_str())
                .map(|u| format!("`{}`", u.replace('|', "\\|")))
        };
        let unit = match (unit_of("x-unit"), unit_of("x-unit-torsional")) {
            (Some(u), Some(t)) => format!("{u} ({t} torsional)"),
            (Some(u), None) => u,
            _ => String::new(),
        };
        rows.push((
            dotted.clone(),
            required.contains(&name.as_str()),
            description,
            unit,
        ));
        let reference = field["$ref"]
            .as_str()
            .map(str::to_string)
            .unwrap_or_default();
        if skip.contains(&dotted.as_str()) || trail.len() >= 2 || trail.contains(&reference) {
            continue;
        }
        trail.push(reference);
        let nested = if target["type"] == "array" || target["items"].is_object() {
            &target["items"]
        } else {
            field
        };
        field_rows(spec, nested, &format!("{dotted}."), skip, trail, rows);
        trail.pop();
    }
}

fn field_tables(spec: &Value, analysis: &str) -> String {
    if analysis == "properties" {
        // The block every answer about a system carries, documented once.
        let mut rows = Vec::new();
        let schema = serde_json::json!({"$ref": "#/components/schemas/Properties"});
        field_rows(
            spec,
            &schema,
            "properties.",
            &[],
            &mut Vec::new(),
            &mut rows,
        );
        let mut out = String::from("| field | unit | meaning |\n| --- | --- | --- |\n");
        for (name, _, description, unit) in rows {
            out.push_str(&format!("| `{name}` | {unit} | {description} |\n"));
        }
        return out;
    }
    let post = &spec["paths"][format!("/v1/{analysis}")]["post"];
    let request = &post["requestBody"]["content"]["application/json"]["schema"];
    let answer = &post["responses"]["200"]["content"]["application/json"]["schema"];
    let table = |schema: &Value, skip: &[&str], with_required: bool| {
        let mut rows = Vec::new();
        field_rows(spec, schema, "", skip, &mut Vec::new(), &mut rows);
        let mut out = if with_required {
            String::from(
                "| field | required | meaning, unit, limits, default |\n| --- | --- | --- |\n",
            )
        } else {
            String::from("| field | unit | meaning |\n| --- | --- | --- |\n")
        };
        for (name, required, description, unit) in rows {
            if with_required {
                let required = if required { "yes" } else { "" };
                out.push_str(&format!("| `{name}` | {required} | {description} |\n"));
            } else {
                out.push_str(&format!("| `{name}` | {unit} | {description} |\n"));
            }
        }
        out
    };
    format!(
        "<details><summary>Request and answer fields</summary>\n\n{}\n{}\n</details>\n",
        table(request, &["system", "items.input"], true),
        table(answer, &["properties", "results.body"], false)
    )
}

/// The client examples (```` ```python ```` and ```` ```js ````), run against the server: each
/// prints what the README shows under it.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_readme_client_examples_print_what_is_shown() {
    let readme = readme();
    let blocks = fenced_blocks(&readme);
    let app = spawn_app().await;
    let mut ran = 0;
    for (language, program, args, needs) in [
        (
            "python",
            "python3",
            &["-"][..],
            "python3 with requests (pip install requests)",
        ),
        (
            "js",
            "node",
            &["--input-type=module", "-"][..],
            "Node.js 18 or later",
        ),
    ] {
        let (code, shown) = blocks
            .windows(2)
            .find(|pair| pair[0].0 == language && pair[1].0 == "text")
            .map(|pair| (pair[0].1.clone(), pair[1].1.clone()))
            .unwrap_or_else(|| panic!("the README has a {language} example with its output"));
        let code = code.replace("http://localhost:8080", &app.base);
        let run = tokio::task::spawn_blocking({
            let args = args.to_vec();
            move || {
                use std::io::Write;
                let mut child = Command::new(program)
                    .args(&args)
                    .stdin(std::process::Stdio::piped())
                    .stdout(std::process::Stdio::piped())
                    .stderr(std::process::Stdio::piped())
                    .spawn()
                    .ok()?;
                child
                    .stdin
                    .take()
                    .expect("stdin")
                    .write_all(code.as_bytes())
                    .expect("the example written to the interpreter");
                child.wait_with_output().ok()
            }
        })
        .await
        .expect("the interpreter ran");
        let usable = run.as_ref().filter(|out| {
            // Missing interpreter or library: a skip outside CI, a failure under it.
            let stderr = String::from_utf8_lossy(&out.stderr);
            !stderr.contains("No module named 'requests'")
        });
        let Some(out) = usable else {
            assert!(
                std::env::var_os("CI").is_none(),
                "the {language} example needs {needs}: CI must install it"
            );
            eprintln!("\n*** NOT RUN: the README's {language} example needs {needs} ***\n");
            continue;
        };
        assert!(
            out.status.success(),
            "the README's {language} example failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            String::from_utf8_lossy(&out.stdout),
            shown,
            "the README's {language} example printed something else"
        );
        ran += 1;
    }
    eprintln!("{ran} of 2 client examples run");
}

/// The plot in the README is the one its URL gives today (`UPDATE_README=1` redraws it), and
/// every flag the README passes to the binary is one it has.
#[tokio::test]
async fn the_readme_plot_and_flags_are_current() {
    let readme = readme();
    let (_, after) = readme
        .split_once("(`docs/forced-response.svg` is `…")
        .expect("the README says which URL draws docs/forced-response.svg");
    let (query, _) = after.split_once('`').expect("the URL ends with a backtick");
    let app = spawn_app().await;
    let drawn = app.get(query).await;
    assert_eq!(drawn.status, 200, "{}", drawn.text);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/forced-response.svg");
    if std::env::var_os("UPDATE_README").is_some() {
        std::fs::write(path, &drawn.text).expect("docs/forced-response.svg written");
    }
    let committed = std::fs::read_to_string(path).expect("docs/forced-response.svg");
    assert!(
        committed == drawn.text,
        "docs/forced-response.svg is not what its URL draws: run `UPDATE_README=1 cargo test --test api readme`"
    );

    let help = Command::new(env!("CARGO_BIN_EXE_vibration-api"))
        .arg("--help")
        .env_clear()
        .output()
        .expect("the binary runs");
    let help = String::from_utf8_lossy(&help.stdout);
    // The flags of the configuration table, as `--flag`.
    for flag in readme
        .split("`--")
        .skip(1)
        .filter_map(|rest| rest.split_once('`'))
    {
        let flag = format!("--{}", flag.0);
        assert!(
            help.contains(&format!("{flag} ")),
            "the README documents {flag}, which the binary does not have"
        );
    }
    for (_, block) in fenced_blocks(&readme)
        .iter()
        .filter(|(kind, _)| kind == "sh")
    {
        for line in block.lines().filter(|l| l.contains("vibration-api --")) {
            for flag in line.split_whitespace().filter(|w| w.starts_with("--")) {
                assert!(
                    help.contains(&format!("{flag} ")) || help.contains(&format!("{flag}\n")),
                    "the README runs the binary with {flag}, which it does not have"
                );
            }
        }
    }
}
