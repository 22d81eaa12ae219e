"""What the LLM is asked and how its answer becomes a Plan.

Two prompt styles:

``paper``  a few-shot prompt in the reference's style: the answer lists, in driving order, one
           line per leg starting with ``*`` (``* terrain: adverb``) and one line per landmark
           starting with ``#``; the i-th landmark ends the i-th leg. We add ``!`` lines for
           terrains to avoid. Adverbs become m/s through the same SpeedLexicon as the rules
           parser, so a robot's speed config applies to both.
``json``   the Plan's JSON Schema in the prompt; backends that can constrain decoding by a
           schema (llama.cpp, its server, OpenAI, vLLM) are asked to.
"""

from __future__ import annotations

import copy
import json
import re
from typing import Any

from adverbnav.errors import ConfigError, LLMError, PlanError
from adverbnav.language.adverbs import SpeedLexicon
from adverbnav.plan import Plan, normalize_phrase

__all__ = [
    "PROMPT_STYLES",
    "RETRY_PROMPT",
    "Message",
    "answer_schema",
    "messages_for",
    "parse_json_answer",
    "parse_paper_answer",
]

PROMPT_STYLES = ("paper", "json")
Message = dict[str, str]
"""One chat message: ``{"role": ..., "content": ...}``."""

# ---------------------------------------------------------------------------------------------
# Prompts

_PAPER_SYSTEM = """\
You turn a spoken driving instruction for an off-road robot into a short list.
The drive is split into legs; a landmark that the robot sees or passes ends a leg.
Answer with lines only, in driving order:
* <terrain to drive on>: <adverb or speed phrase said for that leg>
# <landmark that ends that leg>
! <terrain to stay off>
Rules:
- one * line per leg; write the terrain and adverb words as the speaker said them, without "the";
- a change of speed or terrain after a landmark starts a new * line, even on the same terrain;
- alternatives go on the same * line, most preferred first, separated by " or ";
- if a leg does not say its terrain, repeat the terrain of the leg before;
- if a leg does not say its speed, write "none" after the colon;
- one # line per landmark, in the order they are met: the first # ends the first leg;
- a landmark where the robot must stop is the last # line, with no * line after it;
- a place only driven past, with no change and no stop, is not a landmark;
- no other text."""

_PAPER_SHOTS = (
    (
        "Head along the paved track quickly. Once you pass the green container, slow down. "
        "At the wooden post, take the pebble path.",
        "* paved track: quickly\n* paved track: slow down\n* pebble path: none\n"
        "# green container\n# wooden post",
    ),
    (
        "Cruise along the forest lane until the stone wall, then speed up until the old shed.",
        "* forest lane: none\n* forest lane: speed up\n# stone wall\n# old shed",
    ),
    (
        "Ride gently on the clay road, stay off the wet sand, and stop at the metal hut.",
        "* clay road: gently\n! wet sand\n# metal hut",
    ),
    (
        "Use the cement lane, or the short grass if the lane is blocked, at 4 km/h until you "
        "see the white van, then go very fast.",
        "* cement lane or short grass: 4 km/h\n* cement lane or short grass: very fast\n# white van",
    ),
)

_JSON_SYSTEM = """\
You turn a spoken driving instruction for an off-road robot into a plan in JSON.
A plan is a list of legs in driving order. For each leg give:
terrain (preferred terrains, most preferred first, words as said, without "the"),
avoid (terrains to stay off), speed (m/s), adverb (the speed words as said, or null when the
speed is a number or carried over), until (the landmark that ends the leg, or null), turn
("left" or "right" when the speaker says which branch to take at the leg's next fork, else null).
A landmark where the robot must stop is the until of the last leg. Unsaid terrain, avoid and
speed carry over from the leg before. Speeds: very slowly 0.75, slowly 1.5, moderately 2.0,
quickly or briskly 3.0, very fast 4.0, nothing said 3.0; numbers with units as said.
Answer with the JSON object only, matching this JSON Schema:
"""

_JSON_SHOT = (
    "Head along the paved track quickly. Once you pass the green container, slow down and "
    "avoid the wet sand.",
    json.dumps(
        {
            "legs": [
                {
                    "terrain": ["paved track"],
                    "avoid": [],
                    "speed": 3.0,
                    "adverb": "quickly",
                    "until": "green container",
                    "turn": None,
                },
                {
                    "terrain": ["paved track"],
                    "avoid": ["wet sand"],
                    "speed": 1.5,
                    "adverb": "slow down",
                    "until": None,
                    "turn": None,
                },
            ]
        }
    ),
)

RETRY_PROMPT = (
    "That answer cannot be used: {error} Answer the same instruction again, in exactly the "
    "format asked for, with nothing else."
)
"""The second question after an answer that did not parse; ``{error}`` says why."""


def answer_schema() -> dict[str, Any]:
    """The Plan's JSON Schema with every leg field required.

    Constrained decoding may skip optional fields, and a model that leaves out ``terrain``
    loses the leg's terrain; requiring each field makes it write them all.
    """
    schema = copy.deepcopy(Plan.json_schema())
    schema.get("properties", {}).pop("warnings", None)  # the parser's notes, not the model's
    for definition in schema.get("$defs", {}).values():
        if definition.get("type") == "object":
            definition["required"] = list(definition.get("properties", {}))
    return schema


def messages_for(text: str, prompt: str = "paper") -> list[Message]:
    """The chat messages that ask for the plan of ``text`` in prompt style ``prompt``."""
    if prompt == "paper":
        messages = [{"role": "system", "content": _PAPER_SYSTEM}]
        for shot, answer in _PAPER_SHOTS:
            messages += [
                {"role": "user", "content": shot},
                {"role": "assistant", "content": answer},
            ]
    elif prompt == "json":
        schema = json.dumps(answer_schema(), separators=(",", ":"))
        messages = [
            {"role": "system", "content": _JSON_SYSTEM + schema},
            {"role": "user", "content": _JSON_SHOT[0]},
            {"role": "assistant", "content": _JSON_SHOT[1]},
        ]
    else:
        raise ConfigError(
            f"Unknown prompt style '{prompt}'; use one of {', '.join(PROMPT_STYLES)}."
        )
    messages.append({"role": "user", "content": " ".join(text.split())})
    return messages


# ---------------------------------------------------------------------------------------------
# Answer parsers

_NONE_WORDS = {"", "none", "null", "n/a", "na", "-", "same", "no adverb", "not said", "unknown"}
_NOT_LANDMARKS = {"stop", "stop there", "stop here", "end", "finish", "destination"}
_LINE = re.compile(r"^\s*(?:[-•]\s*)?([*#!])\s*(.*?)\s*$")
_SPLIT_ALTERNATIVES = re.compile(r"\s*(?:\bor\b|,|;|/|\|)\s*")


def _clean(phrase: str) -> str:
    phrase = phrase.strip().strip("\"'`.").strip()
    phrase = re.sub(r"^(?:terrain|landmark|avoid)\s*[:=]\s*", "", phrase, flags=re.I)
    return normalize_phrase(phrase)


def parse_paper_answer(answer: str, lexicon: SpeedLexicon | None = None) -> Plan:
    """Read a ``*`` / ``#`` / ``!`` answer (see the module docstring) into a Plan.

    Legs come from the ``*`` lines in order; the i-th ``#`` line ends the i-th leg (extra
    landmarks add legs that carry everything over); ``!`` lines add terrains to avoid to the
    leg they follow, and avoid carries over like every unsaid attribute. Raises LLMError when
    the answer holds no ``*``, ``#`` or ``!`` line. A terrain both preferred and avoided in
    a leg stays preferred; '# stop' is not a landmark (the last '#' already says where to stop).
    """
    lexicon = lexicon or SpeedLexicon()
    legs: list[dict[str, Any]] = []
    landmarks: list[str] = []
    pending_avoid: list[str] = []
    for raw in answer.replace("**", "").splitlines():
        match = _LINE.match(raw)
        if not match:
            continue
        mark, body = match.groups()
        if mark == "#":
            landmark = _clean(body)
            if landmark and landmark not in _NONE_WORDS | _NOT_LANDMARKS:
                landmarks.append(landmark)
        elif mark == "!":
            avoid = [_clean(p) for p in _SPLIT_ALTERNATIVES.split(body)]
            target = legs[-1]["avoid"] if legs else pending_avoid
            target.extend(a for a in avoid if a and a not in _NONE_WORDS and a not in target)
        else:
            terrain_text, _, adverb_text = body.rpartition(":") if ":" in body else (body, "", "")
            terrains = [_clean(p) for p in _SPLIT_ALTERNATIVES.split(terrain_text)]
            terrains = [t for t in terrains if t and t not in _NONE_WORDS]
            legs.append({"terrain": terrains, "avoid": [], "adverb_text": adverb_text.strip()})
            if pending_avoid:
                legs[-1]["avoid"].extend(pending_avoid)
                pending_avoid = []
    if not legs and not landmarks and not pending_avoid:
        raise LLMError(
            "The answer has no line starting with '*' (terrain: adverb) or '#' (landmark)."
        )
    if not legs:
        legs.append({"terrain": [], "avoid": list(pending_avoid), "adverb_text": ""})
    while len(landmarks) > len(legs):
        legs.append({"terrain": [], "avoid": [], "adverb_text": ""})
    plan_legs = []
    speed: float | None = None
    terrain: list[str] = []
    avoid: list[str] = []
    for index, leg in enumerate(legs):
        terrain = leg["terrain"] or terrain
        avoid = [a for a in leg["avoid"] or avoid if a not in terrain]
        adverb_text = " ".join(leg["adverb_text"].lower().strip(" .\"'").split())
        mention = None if adverb_text in _NONE_WORDS else lexicon.find(adverb_text, speed)
        adverb = None
        if mention is not None:
            speed, adverb = mention.speed, mention.adverb
        elif speed is None:
            speed = lexicon.config.cruise
        plan_legs.append(
            {
                "terrain": terrain,
                "avoid": avoid,
                "speed": speed,
                "adverb": adverb,
                "until": landmarks[index] if index < len(landmarks) else None,
            }
        )
    try:
        return Plan.from_dict({"legs": plan_legs})
    except PlanError as exc:
        raise LLMError(str(exc)) from None


def _json_object(answer: str) -> Any:
    text = answer.strip()
    fenced = re.search(r"```(?:json)?\s*(.*?)```", text, flags=re.S)
    if fenced:
        text = fenced.group(1).strip()
    start = min((i for i in (text.find("{"), text.find("[")) if i >= 0), default=-1)
    if start < 0:
        raise LLMError("The answer holds no JSON object.")
    try:
        value, _ = json.JSONDecoder().raw_decode(text[start:])
    except json.JSONDecodeError as exc:
        raise LLMError(
            f"The answer is not valid JSON ({exc.msg} at character {exc.pos})."
        ) from None
    return value


def parse_json_answer(answer: str, lexicon: SpeedLexicon | None = None) -> Plan:
    """Read a JSON answer into a Plan; a speed phrase the lexicon knows sets the leg's speed.

    Taking the speed from the lexicon, not from the model's number, keeps one robot's speed
    tiers in charge. Raises LLMError naming what is wrong.
    """
    lexicon = lexicon or SpeedLexicon()
    value = _json_object(answer)
    if isinstance(value, list):
        value = {"legs": value}
    if isinstance(value, dict) and "legs" not in value and isinstance(value.get("plan"), dict):
        value = value["plan"]
    if not isinstance(value, dict) or not isinstance(value.get("legs"), list):
        raise LLMError("The JSON answer has no 'legs' list.")
    speed: float | None = None
    legs = []
    for leg in value["legs"]:
        if not isinstance(leg, dict):
            raise LLMError("Each leg of the JSON answer must be an object.")
        leg = dict(leg)
        adverb = leg.get("adverb")
        mention = (
            lexicon.find(" ".join(adverb.lower().split()), speed)
            if isinstance(adverb, str)
            else None
        )
        if mention is not None:
            leg["speed"], leg["adverb"] = mention.speed, mention.adverb
        elif leg.get("speed") is None:
            leg["speed"] = speed if speed is not None else lexicon.config.cruise
        speed = leg["speed"] if isinstance(leg["speed"], int | float) else speed
        legs.append(leg)
    try:
        return Plan.from_dict({"legs": legs})
    except PlanError as exc:
        raise LLMError(str(exc)) from None
