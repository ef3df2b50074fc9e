//! Spawns the real router on 127.0.0.1:0 and talks to it over HTTP.

use reqwest::StatusCode;
use reqwest::header::HeaderMap;
use serde_json::Value;
use vibration_api::api::{Config, router};

pub struct TestApp {
    pub base: String,
    pub client: reqwest::Client,
}

pub struct Answer {
    pub status: StatusCode,
    pub headers: HeaderMap,
    pub body: Value,
    pub text: String,
}

impl Answer {
    pub fn content_type(&self) -> &str {
        self.headers
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
    }

    /// The `errors[]` of a problem as (pointer, detail) pairs.
    pub fn field_errors(&self) -> Vec<(String, String)> {
        self.body["errors"]
            .as_array()
            .map(|errors| {
                errors
                    .iter()
                    .map(|e| {
                        (
                            e["pointer"].as_str().unwrap_or("").to_string(),
                            e["detail"].as_str().unwrap_or("").to_string(),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Asserts the answer is a problem+json with this status, with the RFC 9457 members.
    pub fn assert_problem(&self, status: u16) {
        assert_eq!(self.status.as_u16(), status, "body: {}", self.text);
        assert_eq!(
            self.content_type(),
            "application/problem+json",
            "{}",
            self.text
        );
        for member in ["type", "title", "detail"] {
            assert!(
                self.body[member].is_string(),
                "no {member} in {}",
                self.text
            );
        }
        assert_eq!(self.body["status"], status, "{}", self.text);
    }
}

pub async fn spawn_app() -> TestApp {
    spawn_app_with(Config::default()).await
}

pub async fn spawn_app_with(config: Config) -> TestApp {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind a port on loopback");
    let addr = listener.local_addr().expect("local address");
    let app = router(&config);
    // The server's own accept loop, with its connection limits and timeouts.
    tokio::spawn(vibration_api::api::transport::serve::serve(
        listener,
        app,
        config.connections.clone(),
        std::future::pending(),
    ));
    TestApp {
        base: format!("http://{addr}"),
        client: reqwest::Client::new(),
    }
}

impl TestApp {
    pub async fn post(&self, path: &str, body: Value) -> Answer {
        let response = self
            .client
            .post(format!("{}{path}", self.base))
            .json(&body)
            .send()
            .await
            .expect("request sent");
        Self::read(response).await
    }

    pub async fn post_raw(&self, path: &str, content_type: Option<&str>, body: Vec<u8>) -> Answer {
        let mut request = self.client.post(format!("{}{path}", self.base)).body(body);
        if let Some(ct) = content_type {
            request = request.header("content-type", ct);
        }
        Self::read(request.send().await.expect("request sent")).await
    }

    pub async fn get(&self, path: &str) -> Answer {
        let response = self
            .client
            .get(format!("{}{path}", self.base))
            .send()
            .await
            .expect("request sent");
        Self::read(response).await
    }

    pub async fn read(response: reqwest::Response) -> Answer {
        let status = response.status();
        let headers = response.headers().clone();
        let text = response.text().await.expect("body read");
        let body = serde_json::from_str(&text).unwrap_or(Value::Null);
        Answer {
            status,
            headers,
            body,
            text,
        }
    }
}

/// The spec a server at `base` serves.
pub async fn served_spec(client: &reqwest::Client, base: &str) -> Value {
    client
        .get(format!("{base}/openapi.json"))
        .send()
        .await
        .expect("the spec asked for")
        .json()
        .await
        .expect("the spec is JSON")
}

/// |got − want| ≤ tol·|want| (or ≤ tol when want is 0), with a message naming the value.
pub fn assert_close(got: &Value, want: f64, tol: f64, what: &str) {
    let got = got
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {got}"));
    let scale = if want == 0.0 { 1.0 } else { want.abs() };
    assert!(
        (got - want).abs() <= tol * scale,
        "{what}: got {got}, want {want} (tolerance {tol})"
    );
}

/// A JSON array of numbers as a Vec.
pub fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Posts each body to `path` and asserts a 422 with an error at `pointer` whose detail says
/// `words` (case aside).
pub async fn assert_each_refused(app: &TestApp, path: &str, cases: Vec<(Value, &str, &str)>) {
    for (body, pointer, words) in cases {
        let a = app.post(path, body.clone()).await;
        a.assert_problem(422);
        let errors = a.field_errors();
        assert!(
            errors
                .iter()
                .any(|(p, d)| p == pointer && d.to_lowercase().contains(&words.to_lowercase())),
            "{path} {body}: want {pointer} ({words}), got {errors:?}"
        );
    }
}

/// Requests the extreme-value and dimension sweeps take besides each analysis's spec example:
/// fields that example leaves out (a record's mean-stress correction and rainflow matrix, the
/// sine environments of the damage spectrum, the other method of a shock pulse and its seed).
pub fn further_examples() -> Vec<(&'static str, Value)> {
    vec![
        (
            "fatigue-damage",
            serde_json::json!({
                "sn_curve": {"exponent": 5, "reference_stress": "200 MPa", "reference_cycles": 1e6},
                "record": {"sample_rate": 100,
                           "values": ["120 MPa", "-30 MPa", "150 MPa", "10 MPa", "90 MPa", "-60 MPa", "130 MPa"]},
                "mean_stress": {"correction": "goodman", "ultimate_strength": "600 MPa"},
                "matrix": {"range_bins": 4, "mean_bins": 3}
            }),
        ),
        (
            "damage-spectrum",
            serde_json::json!({
                "sine_sweep": {"from": 5, "to": 500, "rate_octaves_per_min": 1,
                               "amplitude": "1 g", "sweeps": 4},
                "fatigue_exponent": 8, "test_duration": "1 h",
                "natural_frequencies": {"from": 20, "to": 320, "points_per_octave": 1}
            }),
        ),
        (
            "damage-spectrum",
            serde_json::json!({
                "sine": {"frequency": 80, "amplitude": "2 g", "duration": "30 min"},
                "fatigue_exponent": 6,
                "natural_frequencies": {"from": 20, "to": 320, "points_per_octave": 1}
            }),
        ),
        (
            "shock-synthesis",
            serde_json::json!({
                "srs": {"frequencies": [500, 2000], "values": ["50 g", "200 g"]},
                "duration": "10 ms", "method": "damped_sines", "seed": 3,
                "tolerance_db": {"lower": -2, "upper": 4}, "q_factor": 10
            }),
        ),
    ]
}
