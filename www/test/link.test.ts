/** A study's link (experiment/link.ts): protocol, participant id and number, by hand. */
import { describe, expect, test } from "vitest";
import { generatedId, idFromUrl, participantNumber, protocolUrl } from "../experiment/link";

const base = new URL("http://127.0.0.1:8080/");
const page = new URL("http://127.0.0.1:8080/experiment/?protocol=paper");

describe("protocolUrl", () => {
  test("a name is a file in experiment/protocols/ next to the page", () => {
    expect(protocolUrl("paper", base, page).href).toBe("http://127.0.0.1:8080/experiment/protocols/paper.json");
    expect(protocolUrl("A_b-9", base, page).pathname).toBe("/experiment/protocols/A_b-9.json");
    expect(protocolUrl("x".repeat(64), base, page).pathname).toBe(`/experiment/protocols/${"x".repeat(64)}.json`);
  });

  test("a same-origin .json path is taken as it is", () => {
    expect(protocolUrl("/studies/s1.json", base, page).href).toBe("http://127.0.0.1:8080/studies/s1.json");
    expect(protocolUrl("../p.json", base, page).href).toBe("http://127.0.0.1:8080/p.json");
  });

  test("no protocol, another origin or not .json: an error naming it", () => {
    expect(() => protocolUrl(null, base, page)).toThrow("the link has no protocol: add ?protocol=NAME (a file in experiment/protocols/)");
    expect(() => protocolUrl("", base, page)).toThrow(/has no protocol/);
    expect(() => protocolUrl("http://evil.example/p.json", base, page)).toThrow("protocol=http://evil.example/p.json: use a protocol name, or a .json file on this server");
    expect(() => protocolUrl("/studies/s1.txt", base, page)).toThrow(/use a protocol name/);
    // 65 characters is not a name; as a path it is no .json either.
    expect(() => protocolUrl("x".repeat(65), base, page)).toThrow(/use a protocol name/);
    expect(() => protocolUrl("a.b", base, page)).toThrow(/use a protocol name/);
  });
});

describe("participant id and number", () => {
  test("the first id parameter given wins, as given (empty included)", () => {
    expect(idFromUrl(new URLSearchParams("workerId=w&PROLIFIC_PID=p"))).toBe("p");
    expect(idFromUrl(new URLSearchParams("participant=x&pid=y"))).toBe("y");
    expect(idFromUrl(new URLSearchParams("participant=x&workerId=z"))).toBe("x");
    expect(idFromUrl(new URLSearchParams("workerId=z"))).toBe("z");
    expect(idFromUrl(new URLSearchParams("pid="))).toBe("");
    expect(idFromUrl(new URLSearchParams("id=1"))).toBeNull();
  });

  test("n: a whole number ≥ 0 or absent; anything else an error", () => {
    expect(participantNumber(null)).toBeUndefined();
    expect(participantNumber("0")).toBe(0);
    expect(participantNumber("0042")).toBe(42);
    expect(participantNumber("9999999999")).toBe(9999999999);
    for (const bad of ["-1", "1.5", "", "12345678901", "1e3", " 1"]) {
      expect(() => participantNumber(bad), bad).toThrow(`n=${bad}: the participant number must be a whole number ≥ 0`);
    }
  });

  test("a generated id is g- and two hex digits a byte", () => {
    expect(generatedId(new Uint8Array([0, 1, 171, 255, 16, 2, 3, 4]))).toBe("g-0001abff10020304");
  });
});
