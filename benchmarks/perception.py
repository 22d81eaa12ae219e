"""Perception benchmark: lseg-mini on simulated frames of seeds never used in training.

Prints tables and optionally writes JSON:
- road vs other (the reference's queries) through the eval-seg harness, with two trivial
  baselines beside the model: every non-sky pixel is road (``oracle:all-but=sky``), and
  every pixel is road;
- terrain mIoU over the ten terrain materials named by their trained names (+ ``other``);
- unseen phrasings (held-out synonyms, never shown in training) as Dice of the class against
  ``other``, with and without the WordNet-derived lexicon, beside the trained name;
- speed: ms per 320x240 frame in ONNX Runtime, and the model's load time;
- landmarks: recall when driving past landmarks from 30 m (with the true distance when the
  event fired), and false triggers per 10 minutes of driving along roads with a landmark
  query whose kind is not within 25 m.

    python benchmarks/perception.py --n 600 --seed 1000 --json perception.json --out figs/
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from adverbnav.perception.lseg_mini import DEFAULT_WEIGHTS, LSegMini, LSegMiniSettings
from adverbnav.perception.segmenter import frame_scores, register
from adverbnav.perception.synonyms import HELD_OUT_NAMES
from adverbnav.sim.classes import CLASS_IDS, GROUPS, LANDMARKS, TERRAIN_MATERIALS
from adverbnav.sim.dataset import DatasetConfig, generate_frames


class _AllRoad:
    """Baseline: the first query takes every pixel."""

    name = "all-road"

    def segment(self, image: np.ndarray, queries: list[str]) -> np.ndarray:
        out = np.zeros((len(queries), *image.shape[:2]), np.float32)
        out[0] = 1.0
        return out

    def close(self) -> None:
        pass


register("all-road", lambda _arg: _AllRoad())


def road_vs_other(weights: Path, n: int, seed: int, out: Path | None) -> dict:
    from adverbnav.eval.harness import EvalSettings, run_evaluation
    from adverbnav.eval.report import format_table, to_json, write_figure

    settings = EvalSettings(
        dataset=f"sim:{n}",
        queries="road,other",
        segmenters=(f"lseg-mini:{weights}", "oracle:all-but=sky", "all-road"),
        seed=seed,
        workers=1,
        progress=False,
    )
    result = run_evaluation(settings)
    print(format_table(result))
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        write_figure(result, out / "road_dice_by_coverage.png")
    return to_json(result)


def _frames(n: int, seed: int, per_world: int) -> list:
    """``n`` evaluation frames, ``per_world`` from each random world (few frames per world
    means many worlds: with the generator's 48, 300 frames come from only 7 worlds, and one
    world's dirt road decides that material's IoU)."""
    return list(generate_frames(n, seed, (320, 240), DatasetConfig(frames_per_world=per_world)))


def terrain_miou(seg: LSegMini, frames: list) -> dict:
    queries = [*TERRAIN_MATERIALS, "other"]
    ids = [CLASS_IDS[c] for c in TERRAIN_MATERIALS]
    inter = np.zeros(len(queries))
    union = np.zeros(len(queries))
    present = np.zeros(len(queries))
    for frame in frames:
        truth = np.full(frame.labels.shape, len(queries) - 1)
        for q, class_id in enumerate(ids):
            truth[frame.labels == class_id] = q
        pred = frame_scores(seg.segment(frame.image, queries), *frame.labels.shape).argmax(0)
        for q in range(len(queries)):
            t, p = truth == q, pred == q
            inter[q] += (t & p).sum()
            union[q] += (t | p).sum()
            present[q] += t.sum()
    total = sum(f.labels.size for f in frames)
    per_class = {
        queries[q]: float(inter[q] / union[q])
        for q in range(len(queries) - 1)
        if present[q] > 0.001 * total
    }
    result = {
        "per_class_iou": per_class,
        "miou": float(np.mean(list(per_class.values()))),
        "other_iou": float(inter[-1] / max(union[-1], 1)),
        "absent": [c for c in TERRAIN_MATERIALS if c not in per_class],
    }
    print(f"\nterrain mIoU over {len(per_class)} materials present: {result['miou']:.3f}")
    for name, iou in per_class.items():
        print(f"  {name:14s} {iou:.3f}")
    return result


def unseen_phrasings(weights: Path, frames: list, min_cover: float = 0.1) -> dict:
    plain = LSegMini(LSegMiniSettings(weights=weights, expand_synonyms=False))
    lexicon = LSegMini(LSegMiniSettings(weights=weights, expand_synonyms=True))
    table = {}
    road_ids = [CLASS_IDS[c] for c in GROUPS["road"]]
    for concept, phrases in HELD_OUT_NAMES.items():
        if concept == "road":
            ids = road_ids
        elif concept in TERRAIN_MATERIALS:
            ids = [CLASS_IDS[concept]]
        else:
            continue
        chosen = [f for f in frames if np.isin(f.labels, ids).mean() >= min_cover]
        if len(chosen) < 3:
            continue
        row = {"images": len(chosen)}
        for phrase in (concept, *phrases):
            for label, seg in (("plain", plain), ("lexicon", lexicon)):
                dice = []
                for f in chosen:
                    truth = np.isin(f.labels, ids)
                    scores = seg.segment(f.image, [phrase, "other"])
                    pred = frame_scores(scores, *f.labels.shape).argmax(0) == 0
                    dice.append(2 * (pred & truth).sum() / max(pred.sum() + truth.sum(), 1))
                row[f"{phrase}|{label}"] = float(np.mean(dice))
        table[concept] = row
    print(f"\nDice vs other on images where the class covers >= {min_cover:.0%}")
    print(f"  {'class':14s} {'phrase':18s} {'plain':>6s} {'lexicon':>8s}  (first: trained name)")
    held = []
    for concept, row in table.items():
        for phrase in (concept, *HELD_OUT_NAMES[concept]):
            a, b = row[f"{phrase}|plain"], row[f"{phrase}|lexicon"]
            print(f"  {concept:14s} {phrase:18s} {a:6.3f} {b:8.3f}")
            if phrase != concept:
                held.append((a, b))
    summary = {
        "per_class": table,
        "held_out_mean_dice_plain": float(np.mean([a for a, _ in held])) if held else None,
        "held_out_mean_dice_lexicon": float(np.mean([b for _, b in held])) if held else None,
    }
    print(
        f"  held-out phrasings, mean Dice: plain {summary['held_out_mean_dice_plain']:.3f}, "
        f"with lexicon {summary['held_out_mean_dice_lexicon']:.3f}"
    )
    return summary


def speed(seg: LSegMini, frames: list, weights: Path) -> dict:
    """Wall time per frame with 2 threads and with 1 thread (run it on an idle machine: on a
    shared one wall time includes waiting for the CPU)."""
    queries = ["asphalt road", "sandy road", "parked car", "other"]
    one = LSegMini(LSegMiniSettings(weights=weights, threads=1))
    times, single = [], []
    for model, sink in ((seg, times), (one, single)):
        model.segment(frames[0].image, queries)
        for frame in frames[:200]:
            start = time.perf_counter()
            model.segment(frame.image, queries)
            sink.append(1000 * (time.perf_counter() - start))
    code = (
        "import time, numpy as np; t = time.perf_counter();"
        "from adverbnav.perception.segmenter import create;"
        f"s = create('lseg-mini:{weights}');"
        "s.segment(np.zeros((240, 320, 3), np.uint8), ['road', 'other']);"
        "print(time.perf_counter() - t)"
    )
    loads = []
    for _ in range(3):
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        )
        loads.append(float(done.stdout.strip().splitlines()[-1]))
    result = {
        "ms_per_frame_median": float(np.median(times)),
        "ms_per_frame_p90": float(np.percentile(times, 90)),
        "ms_per_frame_1_thread_median": float(np.median(single)),
        "load_s_median": float(np.median(loads)),
    }
    print(
        f"\nspeed: {result['ms_per_frame_median']:.1f} ms median "
        f"(p90 {result['ms_per_frame_p90']:.1f}) wall per 320x240 frame, 4 queries, 2 threads; "
        f"{result['ms_per_frame_1_thread_median']:.1f} ms with 1 thread; "
        f"load + first frame {result['load_s_median']:.2f} s (median of 3 fresh processes)"
    )
    return result


def _truth_scores(labels: np.ndarray, queries: list[str]) -> np.ndarray:
    """One-hot scores of the true labels for ``queries`` (``road`` = the road group)."""
    out = np.zeros((len(queries), *labels.shape), np.float32)
    claimed = np.zeros(labels.shape, bool)
    for q, name in enumerate(queries[:-1]):
        ids = [CLASS_IDS[c] for c in GROUPS.get(name, [name])]
        out[q] = np.isin(labels, ids) & ~claimed
        claimed |= out[q] > 0
    out[-1] = ~claimed
    return out


MIN_SCORES = (0.0, 0.55, 0.65, 0.75)
"""Landmark score gates compared side by side (0 = off); the detector's default is one."""


def _blob_share(mask: np.ndarray, truly: np.ndarray) -> float:
    """Share of the largest 8-connected blob of ``mask`` that ``truly`` covers."""
    import cv2

    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    if n < 2:
        return 0.0
    blob = labels == 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    return float(truly[blob].mean())


def _landmark_queries(kind: str, query_set: str) -> tuple[list[str], int]:
    """Queries of one drive and the landmark's index among them.

    ``reference``: road, grass, LANDMARK, other (the reference's kind of label set);
    ``navigator``: what the navigator asks on a leg "drive on the road until the LANDMARK" -
    road, its hazards and obstacles (which claim rocks and cones, as they do when it drives),
    the landmark, other.
    """
    if query_set == "reference":
        return ["road", "grass", kind, "other"], 2
    from adverbnav.navigator import GENERIC_TERRAIN, OTHER, NavigatorSettings

    settings = NavigatorSettings()
    queries = [GENERIC_TERRAIN, *settings.hazards, *settings.obstacles]
    if kind not in queries:
        queries.append(kind)
    return [*queries, OTHER], queries.index(kind)


def _heights(kind: str, variants: list[tuple[float, bool, bool]]) -> list[float | None]:
    """The typical height each detector variant is told for ``kind`` (None where it is not)."""
    from adverbnav.perception.landmarks import typical_height_m

    height = typical_height_m(kind)
    return [height if with_height else None for _, with_height, _ in variants]


def _frame_checks(lookalikes, image: np.ndarray, variants: list[tuple[float, bool, bool]]) -> list:
    """Per detector variant, the look-alike check bound to this frame (None where it is off).

    Every variant sees the same class map and so the same blob: the check runs at most once
    per frame."""
    leads: list[float] = []

    def check(blob: np.ndarray) -> float:
        if not leads:
            leads.append(lookalikes(image, blob))
        return leads[0]

    return [check if with_check else None for _, _, with_check in variants]


def landmarks(
    weights: Path,
    n_passes: int,
    seed: int,
    drive_minutes: float,
    truth: bool = False,
    query_set: str = "navigator",
) -> dict:
    """Drive past landmarks (recall within 15 m) and along roads (false triggers).

    A trigger on the road drive is false when no landmark of the queried kind stands within
    25 m; it is a phantom when, besides, the kind covers fewer than 30 true pixels of the
    frame (nothing of it in view). Apart from distance, a trigger is on a wrong object when
    less than half of its blob is truly that landmark (a blue tent taken for a parked car),
    whereas a real landmark farther than 25 m whose blob's bottom edge projects too near (a
    pixel or two near the horizon is many metres) is false but not a wrong object. The same
    frames feed one detector per score gate in :data:`MIN_SCORES`, one at the default gate
    that is not told the landmark's typical height (so blobs are placed by their bottom edge
    alone, as before :func:`~adverbnav.perception.landmarks.typical_height_m`), and one at the
    default gate without the look-alike check (:class:`~adverbnav.perception.landmarks.
    LookalikeCheck`, the detector of the previous release); the variants are compared on
    identical drives, and the headline figures are the detector's defaults.

    ``truth`` replaces the segmenter by the true labels (and leaves the look-alike check out),
    to check the detector and this benchmark apart from the model. ``query_set``: see
    :func:`_landmark_queries`.
    """
    from dataclasses import replace

    from adverbnav.geometry.camera import Camera
    from adverbnav.perception.landmarks import LandmarkDetector, LandmarkSettings
    from adverbnav.perception.lookalike import LookalikeCheck
    from adverbnav.perception.postprocess import pool
    from adverbnav.sim.random_world import random_scenario
    from adverbnav.sim.render import Lighting, Renderer
    from adverbnav.sim.world import World

    default = LandmarkSettings()
    checked = not truth
    variants = [(g, True, checked) for g in sorted({*MIN_SCORES, default.min_score})]
    variants.append((default.min_score, False, checked))
    if checked:
        variants.append((default.min_score, True, False))
    headline = variants.index((default.min_score, True, checked))
    settings = [replace(default, min_score=g) for g, _, _ in variants]
    seg = LSegMini(LSegMiniSettings(weights=weights))
    camera = Camera()
    rng = np.random.default_rng(seed)
    dt, speed_mps = 0.1, 2.0
    hits = np.zeros(len(variants), int)
    fired_far = np.zeros(len(variants), int)
    estimates: list[list[tuple[float, float]]] = [[] for _ in variants]
    per_kind: dict[str, list[int]] = {k: [0, 0] for k in LANDMARKS}
    tries = 0
    world_seed = seed
    while tries < n_passes:
        world_seed += 1
        world = World(random_scenario(world_seed), max_tiles=400)
        renderer = Renderer(world, camera)
        marks = [o for o in world.objects if o.kind in LANDMARKS]
        for mark in marks[:2]:
            if tries >= n_passes:
                break
            heading = rng.uniform(-math.pi, math.pi)
            lateral = (rng.uniform(2.0, 4.0) + mark.radius) * rng.choice([-1.0, 1.0])
            ux, uy = math.cos(heading), math.sin(heading)
            px, py = mark.x - lateral * uy, mark.y + lateral * ux  # closest point of approach
            queries, index = _landmark_queries(mark.kind, query_set)
            heights = _heights(mark.kind, variants)
            lookalikes = LookalikeCheck(seg, mark.kind)
            detectors = [LandmarkDetector(s) for s in settings]
            light = Lighting.sample(rng, 1.0, 2.0, 0.0)
            event_distance: list[float | None] = [None] * len(variants)
            for step in range(int(40.0 / speed_mps / dt)):
                along = -30.0 + step * speed_mps * dt
                x, y = px + along * ux, py + along * uy
                frame = renderer.render(x, y, heading, light, rng=rng)
                scores = (
                    _truth_scores(frame.labels, queries)
                    if truth
                    else seg.segment(frame.image, queries)
                )
                pooled = pool(scores, frame_shape=frame.image.shape[:2])
                checks = _frame_checks(lookalikes, frame.image, variants)
                for g, detector in enumerate(detectors):
                    event = detector.update(
                        pooled.class_map, index, camera, pooled.confidence, heights[g], checks[g]
                    )
                    if event is not None and event_distance[g] is None:
                        event_distance[g] = math.hypot(mark.x - x, mark.y - y) - mark.radius
                        estimates[g].append((event_distance[g], event.distance_m))
                if along > 2.0:
                    break
            tries += 1
            per_kind[mark.kind][1] += 1
            for g, distance in enumerate(event_distance):
                if distance is not None:
                    hits[g] += 1
                    fired_far[g] += distance > 15.0
            per_kind[mark.kind][0] += event_distance[headline] is not None
    # false triggers: drive along roads with a query for a landmark kind that is not near
    false = np.zeros(len(variants), int)
    phantom = np.zeros(len(variants), int)
    wrong = np.zeros(len(variants), int)
    frames_driven = 0
    steps_total = int(drive_minutes * 60 / dt)
    while frames_driven < steps_total:
        world_seed += 1
        world = World(random_scenario(world_seed), max_tiles=400)
        renderer = Renderer(world, camera)
        road = max(world.roads.values(), key=lambda r: r.length)
        light = Lighting.sample(rng, 1.0, 2.0, 0.0)
        kind = str(rng.choice(LANDMARKS))
        detectors = [LandmarkDetector(s) for s in settings]
        queries, index = _landmark_queries(kind, query_set)
        heights = _heights(kind, variants)
        lookalikes = LookalikeCheck(seg, kind)
        s = 0.0
        while s < road.length and frames_driven < steps_total:
            x, y, h = road.place(s, 0.0)
            frame = renderer.render(x, y, h, light, rng=rng)
            scores = (
                _truth_scores(frame.labels, queries) if truth else seg.segment(frame.image, queries)
            )
            pooled = pool(scores, frame_shape=frame.image.shape[:2])
            checks = _frame_checks(lookalikes, frame.image, variants)
            for g, detector in enumerate(detectors):
                event = detector.update(
                    pooled.class_map, index, camera, pooled.confidence, heights[g], checks[g]
                )
                if event is not None:
                    near = [o for o in world.objects_near(x, y, 25.0) if o.kind == kind]
                    false[g] += not near
                    truly = frame.labels == CLASS_IDS[kind]
                    phantom[g] += not near and int(truly.sum()) < 30
                    wrong[g] += _blob_share(pooled.class_map == index, truly) < 0.5
            s += speed_mps * dt
            frames_driven += 1
    minutes = frames_driven * dt / 60
    table = []
    for g, (gate, with_height, with_check) in enumerate(variants):
        pairs = estimates[g]
        table.append(
            {
                "min_score": gate,
                "typical_height": with_height,
                "lookalike_check": with_check,
                "recall": float(hits[g] / max(tries, 1)),
                "fired_beyond_15m": int(fired_far[g]),
                "true_distance_at_event_median_m": (
                    float(np.median([t for t, _ in pairs])) if pairs else None
                ),
                "distance_error_median_m": (
                    float(np.median([abs(t - e) for t, e in pairs])) if pairs else None
                ),
                "false_triggers": int(false[g]),
                "false_per_10_min": float(10 * false[g] / max(minutes, 1e-9)),
                "phantom_triggers": int(phantom[g]),
                "phantom_per_10_min": float(10 * phantom[g] / max(minutes, 1e-9)),
                "wrong_object_triggers": int(wrong[g]),
                "wrong_object_per_10_min": float(10 * wrong[g] / max(minutes, 1e-9)),
            }
        )
    result = {
        "query_set": query_set,
        "queries_example": _landmark_queries("parked car", query_set)[0],
        "passes": tries,
        "minutes_driven": minutes,
        **table[headline],
        "per_kind": {k: {"hits": v[0], "passes": v[1]} for k, v in per_kind.items() if v[1]},
        "by_min_score": table,
    }
    print(
        f"\nlandmarks, {query_set} queries ({', '.join(result['queries_example'])}): "
        f"{tries} drive-bys (recall within 15 m), {minutes:.1f} min of road driving "
        "(false = no such landmark within 25 m; phantom = none in the frame at all; "
        "wrong = the blob is mostly something else)"
    )
    print(f"  {'min_score':>9s} {'height':>6s} {'check':>6s} {'recall':>7s} {'>15 m':>6s} "
          f"{'false':>6s} {'/10 min':>8s} {'phantom':>8s} {'wrong':>6s} {'/10 min':>8s}")  # fmt: skip
    for g, row in enumerate(table):
        mark = "  <- default" if g == headline else ""
        print(
            f"  {row['min_score']:9.2f} {'yes' if row['typical_height'] else 'no':>6s} "
            f"{'yes' if row['lookalike_check'] else 'no':>6s} "
            f"{row['recall']:7.3f} {row['fired_beyond_15m']:6d} "
            f"{row['false_triggers']:6d} {row['false_per_10_min']:8.2f} "
            f"{row['phantom_triggers']:8d} {row['wrong_object_triggers']:6d} "
            f"{row['wrong_object_per_10_min']:8.2f}{mark}"
        )
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=600, help="frames for the Dice/IoU parts")
    parser.add_argument(
        "--frames-per-world",
        type=int,
        default=12,
        help="terrain/unseen/speed frames drawn from each random world (default 12)",
    )
    parser.add_argument("--seed", type=int, default=1000, help="seed of the evaluation frames")
    parser.add_argument("--weights", type=Path, default=DEFAULT_WEIGHTS)
    parser.add_argument("--passes", type=int, default=48, help="landmark drive-bys")
    parser.add_argument("--drive-minutes", type=float, default=10.0, help="road driving")
    parser.add_argument(
        "--parts", default="road,terrain,unseen,speed,landmarks", help="comma-separated parts"
    )
    parser.add_argument(
        "--truth-landmarks",
        action="store_true",
        help="landmark part on the true labels instead of the model (checks the detector)",
    )
    parser.add_argument(
        "--landmark-queries",
        default="navigator,reference",
        help="landmark query sets: navigator (road, hazards, obstacles, LANDMARK, other) "
        "and/or reference (road, grass, LANDMARK, other)",
    )
    parser.add_argument("--json", type=Path, help="write all figures as JSON")
    parser.add_argument("--out", type=Path, help="folder for the road Dice-by-coverage figure")
    args = parser.parse_args(argv)
    parts = set(args.parts.split(","))
    report: dict = {
        "n": args.n,
        "seed": args.seed,
        "frames_per_world": args.frames_per_world,
        "weights": args.weights.name,
    }
    seg = LSegMini(LSegMiniSettings(weights=args.weights))
    needs_frames = parts & {"terrain", "unseen", "speed"}
    frames = _frames(args.n, args.seed, args.frames_per_world) if needs_frames else []
    if "road" in parts:
        report["road_vs_other"] = road_vs_other(args.weights, args.n, args.seed, args.out)
    if "terrain" in parts:
        report["terrain"] = terrain_miou(seg, frames)
    if "unseen" in parts:
        report["unseen"] = unseen_phrasings(args.weights, frames)
    if "speed" in parts:
        report["speed"] = speed(seg, frames, args.weights)
    if "landmarks" in parts:
        for query_set in args.landmark_queries.split(","):
            if query_set not in ("navigator", "reference"):
                parser.error(f"--landmark-queries: '{query_set}' is not navigator or reference")
            key = "landmarks" if query_set == "navigator" else f"landmarks_{query_set}"
            report[key] = landmarks(
                args.weights,
                args.passes,
                args.seed,
                args.drive_minutes,
                args.truth_landmarks,
                query_set,
            )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=1), encoding="utf-8")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
