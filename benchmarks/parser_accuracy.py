"""Parser accuracy on instruction sets: exact plans, unsafe plans, landmark routes, numbers, time.

    python benchmarks/parser_accuracy.py [--parser rules|llm] [--set gold|dev|test|test2|test3|numbers|all]
    python benchmarks/parser_accuracy.py --gold FILE [--show-errors]
    python benchmarks/parser_accuracy.py --parser llm --llm-model FILE.gguf [--prompt paper|json]
    python benchmarks/parser_accuracy.py --parser llm --llm-url URL --llm-model NAME [--record F]

Sets (tests/language/): ``gold`` the 140 gold plans; ``dev``, ``test``, ``test2`` and ``test3`` instructions
written as people say them (styles in each item's ``style``; ``lmnav`` items are landmark routes in the
style of LM-Nav's); ``numbers`` speeds that must come out right or end in an error.

A plan is exact when it has the gold's number of legs and every leg matches in terrain list
(order kept), avoid list, speed (within 0.01 m/s), landmark and turn; on the gold set the
adverb must match too (the people sets record the adverb but do not score it: which words of
"pick up the pace a bit" count as the adverb is a convention, not an understanding).
A plan is *faster than asked* when a leg is faster than the gold leg at its position, or than
every gold leg; it *prefers an avoided terrain* when a leg prefers a terrain the gold avoids.
Landmarks in order: the share of gold landmarks found in order (longest common subsequence).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

from adverbnav.errors import AdverbnavError

FIELDS = ("terrain", "avoid", "speed", "adverb", "until", "turn")
HERE = Path(__file__).resolve().parent.parent / "tests" / "language"
SETS = {
    "gold": HERE / "gold_plans.jsonl",
    "dev": HERE / "people_dev.jsonl",
    "test": HERE / "people_test.jsonl",
    "test2": HERE / "people_test2.jsonl",
    "test3": HERE / "people_test3.jsonl",
    "numbers": HERE / "numbers.jsonl",
}
DEFAULT_GOLD = SETS["gold"]
_LEG_DEFAULTS = {"avoid": [], "adverb": None, "until": None, "turn": None, "terrain": []}


def load_items(path: Path) -> list[dict[str, Any]]:
    """The items of a JSONL set; plans stay plain dicts with every leg field filled in."""
    items = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip():
            item = json.loads(line)
            if "plan" in item:
                item["plan"] = {"legs": [_LEG_DEFAULTS | leg for leg in item["plan"]["legs"]]}
            items.append(item)
    return items


def load_gold(path: Path) -> list[tuple[str, dict[str, Any]]]:
    return [(item["text"], item["plan"]) for item in load_items(path)]


def _legs(plan: Any) -> list[dict[str, Any]]:
    if plan is None:
        return []
    data = plan if isinstance(plan, dict) else plan.to_dict()
    return [_LEG_DEFAULTS | leg for leg in data["legs"]]


def field_equal(name: str, a: object, b: object) -> bool:
    if name == "speed":
        return abs(float(a) - float(b)) <= 0.01
    return a == b


def compare(
    predicted: Any, gold: Any, fields: tuple[str, ...] = FIELDS
) -> tuple[bool, dict[str, tuple[int, int]]]:
    """(exact, {field: (right, total)}) for one instruction, legs aligned by position."""
    got, want = _legs(predicted), _legs(gold)
    total = max(len(want), len(got))
    counts = {}
    for name in FIELDS:
        right = sum(field_equal(name, p[name], g[name]) for p, g in zip(got, want, strict=False))
        counts[name] = (right, total)
    exact = (
        predicted is not None
        and len(got) == len(want)
        and all(counts[n][0] == counts[n][1] for n in fields)
    )
    return exact, counts


def faster_than_asked(predicted: Any, gold: Any) -> bool:
    got, want = _legs(predicted), _legs(gold)
    if not got:
        return False
    top = max(g["speed"] for g in want)
    aligned = any(p["speed"] > g["speed"] + 0.01 for p, g in zip(got, want, strict=False))
    return aligned or any(p["speed"] > top + 0.01 for p in got)


def prefers_avoided(predicted: Any, gold: Any) -> bool:
    avoided = {a for g in _legs(gold) for a in g["avoid"]}
    return any(t in avoided for p in _legs(predicted) for t in p["terrain"])


def landmarks_in_order(predicted: Any, gold: Any) -> tuple[int, int]:
    """(found in order, said) by the longest common subsequence of the legs' landmarks."""
    a = [p["until"] for p in _legs(predicted) if p["until"]]
    b = [g["until"] for g in _legs(gold) if g["until"]]
    table = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            table[i + 1][j + 1] = (
                table[i][j] + 1 if x == y else max(table[i][j + 1], table[i + 1][j])
            )
    return table[-1][-1], len(b)


def make_parser(args: argparse.Namespace):
    if args.parser == "rules":
        from adverbnav.language.rules import RulesParser

        return RulesParser()
    from adverbnav.language.llm import LLMSettings, make_llm_parser

    settings = LLMSettings(url=args.llm_url, model=args.llm_model, prompt=args.prompt)
    return make_llm_parser(settings)


def _run(parser: Any, args: argparse.Namespace, text: str, records: list) -> tuple[Any, str, float]:
    start = time.perf_counter()
    error = ""
    try:
        if args.parser == "llm":
            result = parser.parse_detailed(text)
            records.append({"text": text, "answers": result.answers, "source": result.source})
            predicted = result.plan
        else:
            predicted = parser.parse(text)
    except AdverbnavError as exc:
        predicted, error = None, str(exc)
    return predicted, error, (time.perf_counter() - start) * 1000


def score_plans(parser: Any, args: argparse.Namespace, name: str, path: Path) -> dict[str, Any]:
    items = load_items(path)
    fields = FIELDS if name == "gold" else tuple(f for f in FIELDS if f != "adverb")
    exact = faster = avoided = lm_exact = lm_n = 0
    found = said = 0
    sums = {f: [0, 0] for f in FIELDS}
    times_ms: list[float] = []
    records: list[dict[str, Any]] = []
    for item in items:
        text, plan = item["text"], item["plan"]
        predicted, error, ms = _run(parser, args, text, records)
        times_ms.append(ms)
        ok, counts = compare(predicted, plan, fields)
        if records and records[-1]["text"] == text:
            records[-1]["exact"] = ok
        exact += ok
        faster += faster_than_asked(predicted, plan)
        avoided += prefers_avoided(predicted, plan)
        if item.get("style") == "lmnav":
            lm_n += 1
            lm_exact += ok
        f, s = landmarks_in_order(predicted, plan)
        found, said = found + f, said + s
        for field, (right, total) in counts.items():
            sums[field][0] += right
            sums[field][1] += total
        if not ok and args.show_errors:
            print(f"\n[{item.get('style', name)}] {text}\n  gold: {json.dumps(plan)}")
            print(f"  got:  {predicted.to_json() if predicted else 'ERROR ' + error}")
    if args.record and records:
        model = args.llm_model if args.llm_url else Path(args.llm_model).name
        lines = [json.dumps({"model": model, "prompt": args.prompt, **r}) for r in records]
        args.record.write_text("\n".join(lines) + "\n", encoding="utf-8")
    n = len(items)
    return {
        "set": name,
        "n": n,
        "exact": exact / n,
        "faster_than_asked": faster,
        "prefers_avoided": avoided,
        "lmnav_exact": (lm_exact / lm_n) if lm_n else None,
        "lmnav_n": lm_n,
        "landmarks_in_order": found / said if said else None,
        "fields": {f: (r / t if t else 1.0) for f, (r, t) in sums.items()},
        "median_ms": statistics.median(times_ms),
        "p95_ms": sorted(times_ms)[int(0.95 * (n - 1))],
        "llm_answered": (
            sum(r["source"] == "llm" for r in records) / n if args.parser == "llm" else None
        ),
    }


def score_numbers(parser: Any, args: argparse.Namespace, path: Path) -> dict[str, Any]:
    """Each item expects an error or every leg at one speed; a plan at another speed is a misreading."""
    items = load_items(path)
    right = misread = 0
    for item in items:
        predicted, error, _ = _run(parser, args, item["text"], [])
        want = item["expect"]
        if want == "error":
            ok = predicted is None
        else:
            ok = predicted is not None and all(
                abs(p["speed"] - want) <= 0.01 for p in _legs(predicted)
            )
        right += ok
        misread += predicted is not None and not ok
        if not ok and args.show_errors:
            got = predicted.to_json() if predicted else "ERROR " + error
            print(f"\n[numbers] {item['text']}\n  want: {want}\n  got:  {got}")
    return {"set": "numbers", "n": len(items), "right": right / len(items), "misread": misread}


def print_table(rows: list[dict[str, Any]], parser: str) -> None:
    def pct(value: Any) -> str:
        return "-" if value is None else f"{value:.1%}"

    print(f"\nparser: {parser}")
    head = f"{'set':<9}{'n':>4}{'exact':>8}{'faster':>8}{'avoided':>9}{'lm-nav':>9}{'lm in order':>13}{'median ms':>11}"
    print(head)
    for r in rows:
        if r["set"] == "numbers":
            continue
        lm = f"{pct(r['lmnav_exact'])}" if r["lmnav_n"] else "-"
        print(
            f"{r['set']:<9}{r['n']:>4}{pct(r['exact']):>8}{r['faster_than_asked']:>8}"
            f"{r['prefers_avoided']:>9}{lm:>9}{pct(r['landmarks_in_order']):>13}{r['median_ms']:>11.3f}"
        )
    for r in rows:
        if r["set"] == "numbers":
            print(
                f"numbers  {r['n']:>4}  right {r['right']:.1%}, misread as a plan: {r['misread']}"
            )
    fields = [r for r in rows if r["set"] != "numbers"]
    if fields:
        print(f"\n{'field':<9}" + "".join(f"{r['set']:>9}" for r in fields))
        for f in FIELDS:
            print(f"{f:<9}" + "".join(f"{r['fields'][f]:>9.1%}" for r in fields))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parser", choices=("rules", "llm"), default="rules")
    ap.add_argument("--set", choices=(*SETS, "all"), default="gold")
    ap.add_argument("--gold", type=Path, default=None, help="score this JSONL file instead")
    ap.add_argument("--llm-url", default=None)
    ap.add_argument("--llm-model", default=None)
    ap.add_argument("--prompt", choices=("paper", "json"), default="paper")
    ap.add_argument("--show-errors", action="store_true")
    ap.add_argument("--json", type=Path, default=None, help="also write the figures as JSON")
    ap.add_argument("--record", type=Path, default=None, help="llm: write each raw answer (JSONL)")
    args = ap.parse_args(argv)

    parser = make_parser(args)
    if args.gold is not None:
        chosen = [("file", args.gold)]
    elif args.set == "all":
        chosen = list(SETS.items())
    else:
        chosen = [(args.set, SETS[args.set])]
    rows = [
        score_numbers(parser, args, path)
        if name == "numbers"
        else score_plans(parser, args, name, path)
        for name, path in chosen
    ]
    print_table(rows, args.parser)
    if args.parser == "llm":
        for r in rows:
            if r.get("llm_answered") is not None:
                print(
                    f"{r['set']}: llm answered {r['llm_answered']:.1%} (the rest fell back to rules)"
                )
    if args.json:
        args.json.write_text(json.dumps({"parser": args.parser, "sets": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
