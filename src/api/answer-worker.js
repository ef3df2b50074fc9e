"use strict";
// The playground's requests, made off the page's thread (served at
// /playground/answer-worker.js). The worker fetches the answer, tells the page how many bytes
// have arrived, parses it and sends back what the page shows: the answer itself when it is
// small, a digest when it is large (every scalar kept, every list cut to its first values with
// a note of how many more), and the bytes received as a Blob to download. A 1,000,000-sample
// answer (85 MB) takes about a second to parse and holds 85 MB of chunks: on the page's thread
// either would freeze the tab.
const KEEP = 12;
// Bytes between two progress messages.
const TELL_EVERY = 256 * 1024;

function shorten(value) {
  if (Array.isArray(value)) {
    const head = value.slice(0, KEEP).map(shorten);
    if (value.length > KEEP) head.push("… " + (value.length - KEEP).toLocaleString("en") + " more");
    return head;
  }
  if (value !== null && typeof value === "object") {
    const out = {};
    for (const [k, v] of Object.entries(value)) out[k] = shorten(v);
    return out;
  }
  return value;
}

self.onmessage = async event => {
  const { id, url, init, inline } = event.data;
  try {
    const response = await fetch(url, init);
    const reader = response.body.getReader();
    const parts = [];
    let received = 0;
    let told = 0;
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      parts.push(value);
      received += value.length;
      if (received - told >= TELL_EVERY) {
        self.postMessage({ id, received });
        told = received;
      }
    }
    self.postMessage({ id, received, reading: true });
    const blob = new Blob(parts, { type: response.headers.get("content-type") || "application/json" });
    parts.length = 0;
    const answer = JSON.parse(await blob.text());
    const large = blob.size > inline;
    self.postMessage({
      id, status: response.status, ok: response.ok, blob, size: blob.size, large,
      answer: large ? shorten(answer) : answer,
    });
  } catch (e) {
    self.postMessage({ id, error: String(e) });
  }
};
