// A portal's batch, type-checked against the types generated from the committed spec
// (`generated/vibration-api.d.ts`, written by openapi-typescript in scripts/clients/check.sh).
import type { components } from "./generated/vibration-api";

type Schemas = components["schemas"];
type BatchRequest = Schemas["BatchRequest"];
type BatchResponse = Schemas["BatchResponse"];

export const study: BatchRequest = {
  items: [
    { analysis: "damping-conversions", input: { q_factor: 20 } },
    {
      analysis: "forced-response",
      input: {
        system: { mass: "10 kg", stiffness: "1000 N/m", damping_ratio: 0.05 },
        force: { amplitude: "10 N", frequency: 1.5 },
        sweep: { from: 0.5, to: 3, points: 50, spacing: "log" },
      },
    },
    {
      analysis: "transient-response",
      input: {
        system: { mass: 10, stiffness: 40000 },
        excitation: { type: "table", times: [0, "10 ms", 0.02], forces: [0, "1 kN", 0] },
      },
    },
    { analysis: "root-locus", input: { polynomial: { m: 3, c: 0, k: 27 }, vary: { parameter: "damping", from: 0, to: 40 } } },
  ],
};

/** The amplitude of each forced response in a batch's answer (null for the other items). */
export function amplitudes(answer: BatchResponse): (number | null)[] {
  return answer.results.map((result) => {
    if (result.analysis !== "forced-response" || result.status !== 200) return null;
    const body = result.body;
    // The body is the answer or a problem: the answer has `properties`, a problem `type`.
    if (!("properties" in body)) return null;
    const regime: Schemas["Regime"] = body.properties.regime;
    return regime === "undamped" ? null : (body.response?.amplitude ?? null);
  });
}

export const wrong: BatchRequest[] = [
  // @ts-expect-error an analysis that does not exist
  { items: [{ analysis: "free-respons", input: {} }] },
  // @ts-expect-error a forced response's input without its force
  { items: [{ analysis: "forced-response", input: { system: { mass: 1, stiffness: 1 } } }] },
  // @ts-expect-error an excitation type that does not exist
  { items: [{ analysis: "transient-response", input: { system: { mass: 1, stiffness: 1 }, excitation: { type: "impulse" } } }] },
  // @ts-expect-error a sweep spacing that does not exist
  { items: [{ analysis: "forced-response", input: { system: { mass: 1, stiffness: 1 }, force: { amplitude: 1 }, sweep: { from: 1, to: 2, spacing: "logarithmic" } } }] },
];
