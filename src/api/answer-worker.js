"use strict";
// The playground's reader of large answers, off the page's thread (served at
// /playground/answer-worker.js). JSON.parse of a 1,000,000-sample answer (85 MB) takes about a
// second: on the page's thread it would freeze the tab. Here the answer is parsed and a digest
// sent back: every scalar kept (the results shown read them), every list cut to its first few
// values with a note of how many more there are (the preview shown).
const KEEP = 12;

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
  const { id, blob } = event.data;
  try {
    self.postMessage({ id, digest: shorten(JSON.parse(await blob.text())) });
  } catch (e) {
    self.postMessage({ id, error: String(e) });
  }
};
