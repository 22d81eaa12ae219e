"""Spoken changes of plan while driving: text heard on the move -> a new Plan, or a reason.

    text --classify--> speed | terrain | landmark/turn | instruction | cancel | stop | resume
         --edit the plan from the current leg on--> check_amendment --> Amendment

What each kind changes (the legs already driven are never touched):

- **speed** ("slower", "a bit faster", "half speed", "go slowly", "2 m/s"): the current leg gets
  the new cap. A slower request scales the later legs by the same factor; a faster one leaves
  them as the instruction asked (so nothing later becomes faster than what was said).
- **terrain** ("take the gravel road", "get off the grass"): the current leg's preferred or
  avoided terrains. A terrain asked for again is taken off the avoid list.
- **landmark / turn** ("stop at the blue tent", "take the left road at the fork"): a stop ends
  the plan at that landmark (later legs dropped); a turn ends the current leg at the landmark
  and inserts a leg on the new terrain before the rest of the plan.
- **instruction** (terrain plus a landmark or a speed, or "new plan ..."): replaces what is
  left of the plan.
- **cancel** ("cancel that", "never mind"): back to the plan before the last amendment.

**Bolder changes are asked back, never applied on one hearing.** A change that would make the
car faster than the plan it drives now (the current leg, or the fastest leg still to come), or
prefer a terrain the plan avoids or one of the robot's hazards (water, a drop: "pull up at the
water tower" heard as "... back to the water ..."), is held as a proposal; the readback asks
("... ? Say yes.") and only a following "yes" (yes, yeah, yep, confirm, do it, correct)
applies it. Anything else
said drops it. A misheard "faster" therefore costs a question, never speed. Slower, avoiding
and stopping changes are safe and apply at once.

Anything else, or a request that contradicts itself ("faster, no, slower"), is not applied and
the Amendment says why. Every applied edit passes ``check_amendment``, which applies the
plan rules of ``language.safety`` (maximum speed, visible landmarks, avoided terrain).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

from adverbnav.errors import InstructionError
from adverbnav.language.adverbs import DEFAULT_MAX_SPEED, SpeedLexicon
from adverbnav.language.rules import RulesParser
from adverbnav.language.safety import is_landmark_phrase
from adverbnav.navigator.settings import NavigatorSettings
from adverbnav.plan import Leg, Plan
from adverbnav.voice import grammar

__all__ = ["HAZARDS", "Amendment", "PlanEditor", "bolder", "check_amendment", "is_hazard"]

HAZARDS: tuple[str, ...] = NavigatorSettings().hazards
"""The navigator's hazards (terrains it keeps away from unless a leg prefers them)."""


@dataclass(frozen=True)
class Amendment:
    """What one utterance heard while driving did to the plan."""

    text: str
    """What was heard."""
    kind: str
    """speed, terrain, landmark, instruction, cancel, stop, resume, or none."""
    applied: bool
    """True when the plan (or the stop/resume state) changed."""
    plan: Plan
    """The plan from now on (the old one when nothing was applied)."""
    leg_index: int
    """Index in ``plan`` of the leg being driven after the change."""
    readback: str
    """One sentence for the person: what changed, or why nothing did."""
    reason: str | None = None
    """Why it was not applied; None when it was."""
    proposal: Plan | None = None
    """A bolder change asked back: the plan a following "yes" applies (``applied`` is False)."""
    confirmed: bool = False
    """True when a "yes" applied a change asked back before."""


def check_amendment(
    before: Plan,
    after: Plan,
    leg_index: int,
    direction: str | None,
    max_speed: float = DEFAULT_MAX_SPEED,
) -> str | None:
    """The safety rules every amended plan must pass; a reason when it breaks one, else None.

    The plan rules of ``language.safety`` (no leg above the robot's ``max_speed``, every
    landmark a thing the robot can see, nothing preferred that is avoided); and a slower
    request may not make any leg from ``leg_index`` on faster than it was.
    """
    for i, leg in enumerate(after.legs):
        clash = {t for t in leg.terrain if any(_kind_of(t, a) for a in leg.avoid)}
        if clash:
            return f"leg {i + 1} would both prefer and avoid {', '.join(sorted(clash))}"
        if leg.speed > max_speed + 1e-9:
            return (
                f"leg {i + 1} would go {leg.speed:.2f} m/s, above the robot's maximum of "
                f"{max_speed:g} m/s"
            )
        if leg.until is not None and not is_landmark_phrase(leg.until):
            return f"'{leg.until}' is not something the robot can see, so leg {i + 1} could not end"
    if direction == "slower":
        old = before.legs[leg_index:]
        new = after.legs[leg_index:]
        for i, (a, b) in enumerate(zip(old, new, strict=False)):
            if b.speed > a.speed + 1e-9:
                return (
                    f"leg {leg_index + i + 1} would get faster ({b.speed:.2f} > {a.speed:.2f} m/s)"
                )
    return None


def _kind_of(terrain: str, general: str) -> bool:
    """Whether ``terrain`` is ``general`` or a kind of it ("asphalt road" is a road)."""
    return terrain == general or terrain.endswith(" " + general)


def is_hazard(terrain: str, hazards: tuple[str, ...] = HAZARDS) -> bool:
    """Whether ``terrain`` is one of ``hazards`` or a kind of one ("muddy water")."""
    return any(_kind_of(terrain, h) for h in hazards)


def bolder(
    before: Plan, after: Plan, leg_index: int, hazards: tuple[str, ...] = HAZARDS
) -> str | None:
    """Why ``after`` is bolder than ``before`` from ``leg_index`` on, or None when it is not.

    Bolder: the current leg faster, the fastest leg still to come faster, a terrain preferred
    that the plan still to drive avoids, or a hazard preferred (a kind of one of ``hazards``)
    that the plan still to drive did not prefer: a leg that prefers water drives into it.
    """
    old, new = before.legs[leg_index:], after.legs[leg_index:]
    if not old or not new:
        return None
    if (
        new[0].speed > old[0].speed + 1e-9
        or max(g.speed for g in new) > max(g.speed for g in old) + 1e-9
    ):
        return "it makes the car faster"
    avoided = {a for g in old for a in g.avoid}
    taken = sorted(avoided & {t for g in new for t in g.terrain})
    if taken:
        return f"it takes {', '.join(taken)}, which the plan avoids"
    preferred = {t for g in old for t in g.terrain}
    risky = sorted(
        t for t in {t for g in new for t in g.terrain} - preferred if is_hazard(t, hazards)
    )
    return f"it drives on {', '.join(risky)}, which the robot keeps away from" if risky else None


@dataclass
class PlanEditor:
    """Holds the plan being driven and applies spoken amendments to it, with an undo history."""

    plan: Plan
    leg_index: int = 0
    parser: RulesParser = field(default_factory=RulesParser)
    history: list[tuple[Plan, int]] = field(default_factory=list)
    pending: Amendment | None = None
    """A bolder change asked back and not yet confirmed."""

    def __post_init__(self) -> None:
        self.lexicon: SpeedLexicon = self.parser.lexicon
        self._asked_on = self.leg_index

    @property
    def leg(self) -> Leg:
        return self.plan.legs[self.leg_index]

    def try_amend(self, text: str) -> Amendment:
        """What ``amend(text)`` would do, on a copy: this editor is left as it is."""
        trial = copy.copy(self)
        trial.history = list(self.history)
        return trial.amend(text)

    def amend(self, text: str) -> Amendment:
        """Interpret ``text`` against the current leg; apply it when it is clear and safe."""
        said = grammar.words(text)
        if not said:
            return self._reject(text, "none", "nothing was heard")
        asked, self.pending = self.pending, None
        if grammar.confirms(said):
            return self._confirm(text, asked)
        if grammar.CANCEL.fullmatch(said):
            return self._cancel(text)
        if grammar.IGNORE.match(said):
            return self._reject(text, "cancel", "it is no clear cancel; say 'cancel that'")
        if grammar.only(said, grammar.STOP_WORDS):
            return Amendment(text, "stop", True, self.plan, self.leg_index, "Stopping.")
        if grammar.only(said, grammar.RESUME_PHRASES):
            return Amendment(text, "resume", True, self.plan, self.leg_index, "Carrying on.")
        no_faster = grammar.NOT_FASTER.search(said) is not None
        new_plan = grammar.NEW_PLAN.match(said) is not None
        said, spoken = grammar.rewrite(said), grammar.rewrite(text.lower())
        if new_plan:
            spoken = grammar.NEW_PLAN_LEAD.sub("", spoken)
        slower, faster = bool(grammar.SLOWER.search(said)), bool(grammar.FASTER.search(said))
        if slower and faster:
            return self._reject(text, "speed", "it asks both for slower and for faster")
        try:
            heard = self.parser.parse(spoken)
        except InstructionError:
            heard = None
        half = grammar.HALF.search(said) is not None
        if heard is None and not half and not no_faster and grammar.ends_in_cancel(text):
            return self._cancel(text)
        if heard is None and not half:
            why = (
                "it asks for no more speed"
                if no_faster
                else "it names no speed, terrain or landmark"
            )
            return self._reject(text, "none", why)
        strange = grammar.unknown_terrains(heard.legs) if heard is not None else []
        if strange:
            return self._reject(
                text, "terrain", f"'{strange[0]}' is no terrain the robot knows; say it again"
            )
        first = heard.legs[0] if heard else None
        has_until = heard is not None and any(leg.until for leg in heard.legs)
        has_terrain = heard is not None and any(leg.terrain or leg.avoid for leg in heard.legs)
        speed_said = half or self.lexicon.find(said, current=self.leg.speed) is not None
        if heard is not None and (
            new_plan or (first.terrain and (first.until or (speed_said and has_until)))
        ):
            return self._instruction(text, heard)
        if has_until:
            at_mark = self._landmark(text, said, heard)
            if at_mark.applied or not slower or faster:
                return at_mark
            return self._speed(text, said, half)  # "slow down at the (unclear)": slower now
        if has_terrain and not self._on_it_already(heard.legs[0]):
            return self._terrain(text, said, heard)
        if has_terrain and not (slower or faster or speed_said):
            return self._reject(text, "terrain", f"the car is on {self.leg.terrain[0]} already")
        return self._speed(text, said, half)

    def _on_it_already(self, said: Leg) -> bool:
        """True when ``said`` only names a bare "road" or "path" that the current leg's
        preferred terrain already is ("speed up the road" on the asphalt road)."""
        bare = said.terrain and all(t in ("road", "path") for t in said.terrain)
        return (
            bool(bare)
            and not said.avoid
            and all(any(now.split()[-1] == t for now in self.leg.terrain) for t in said.terrain)
        )

    # -- kinds -------------------------------------------------------------------------------
    def _speed(self, text: str, said: str, half: bool) -> Amendment:
        now = self.leg.speed
        if half:
            new = now * 0.5
        else:
            mention = self.lexicon.find(said, current=now)
            if mention is None:
                return self._reject(text, "speed", "no speed was heard in it")
            new = mention.speed
        direction = "slower" if new < now - 1e-9 else "faster" if new > now + 1e-9 else None
        if direction is None:
            return self._reject(text, "speed", f"the speed is already {now:.1f} m/s")
        factor = new / now
        legs = list(self.plan.legs)
        adverb = "half speed" if half else grammar.words(text)
        legs[self.leg_index] = self.leg.model_copy(update={"speed": new, "adverb": adverb})
        if direction == "slower":
            for i in range(self.leg_index + 1, len(legs)):
                legs[i] = legs[i].model_copy(update={"speed": legs[i].speed * factor})
        return self._apply(
            text,
            "speed",
            Plan(legs=legs),
            self.leg_index,
            direction,
            f"Speed {now:.1f} -> {new:.1f} m/s"
            + (" from now on." if direction == "slower" else " on this leg."),
        )

    def _terrain(self, text: str, said: str, heard: Plan) -> Amendment:
        said_leg = heard.legs[0]
        terrain = said_leg.terrain or [
            t for t in self.leg.terrain if not any(_kind_of(t, a) for a in said_leg.avoid)
        ]
        avoid = [a for a in self.leg.avoid if a not in said_leg.terrain] + [
            a for a in said_leg.avoid if a not in self.leg.avoid
        ]
        update: dict[str, object] = {"terrain": terrain, "avoid": avoid}
        direction = None
        if self.lexicon.find(said, current=self.leg.speed) is not None:
            update["speed"] = (
                min(said_leg.speed, self.leg.speed)
                if grammar.SLOWER.search(said)
                else said_leg.speed
            )
            update["adverb"] = said_leg.adverb
            direction = "slower" if update["speed"] < self.leg.speed else None
        legs = list(self.plan.legs)
        legs[self.leg_index] = self.leg.model_copy(update=update)
        where = " or ".join(terrain) if terrain else "any terrain"
        avoiding = f", avoiding {' and '.join(avoid)}" if avoid else ""
        unclear = bool(said_leg.terrain) and not grammar.SURFACE_VERB.search(said)
        return self._apply(
            text,
            "terrain",
            Plan(legs=legs),
            self.leg_index,
            direction,
            f"Now on {where}{avoiding}.",
            ask_why="no verb in it takes that surface" if unclear else None,
        )

    def _landmark(self, text: str, said: str, heard: Plan) -> Amendment:
        legs = list(self.plan.legs)
        leg = self.leg
        if grammar.STOP_AT.search(said) and len(heard.legs) == 1:
            mark = heard.legs[0].until
            legs = legs[: self.leg_index] + [leg.model_copy(update={"until": mark})]
            readback = f"Stopping at '{mark}'."
        elif len(heard.legs) == 2 and heard.legs[0].until and heard.legs[1].terrain:
            mark, then = heard.legs[0].until, heard.legs[1]
            turn = leg.model_copy(
                update={
                    "turn": then.turn,
                    "terrain": then.terrain,
                    "avoid": [a for a in leg.avoid if a not in then.terrain] + list(then.avoid),
                    "until": leg.until,
                }
            )
            legs = (
                legs[: self.leg_index]
                + [leg.model_copy(update={"until": mark}), turn]
                + legs[self.leg_index + 1 :]
            )
            side = f"the {then.turn} " if then.turn else ""
            readback = f"At '{mark}' take {side}{' or '.join(then.terrain)}."
        else:
            return self._reject(text, "landmark", "it is not clear what to do at the landmark")
        return self._apply(text, "landmark", Plan(legs=legs), self.leg_index, None, readback)

    def _instruction(self, text: str, heard: Plan) -> Amendment:
        legs = list(self.plan.legs[: self.leg_index]) + list(heard.legs)
        readback = (
            "New plan: " + "; ".join(leg.readback(i + 1) for i, leg in enumerate(heard.legs)) + "."
        )
        return self._apply(text, "instruction", Plan(legs=legs), self.leg_index, None, readback)

    def _cancel(self, text: str) -> Amendment:
        if not self.history:
            return self._reject(text, "cancel", "there is no amendment to cancel")
        plan, index = self.history[-1]
        index = min(index, len(plan.legs) - 1)
        why = bolder(self.plan, plan, min(self.leg_index, len(self.plan.legs) - 1))
        if why is not None:
            return self._ask(text, "cancel", plan, index, "Cancel the last change", why)
        self.history.pop()
        self.plan, self.leg_index = plan, index
        return Amendment(
            text, "cancel", True, self.plan, self.leg_index, "Cancelled the last change."
        )

    def _confirm(self, text: str, asked: Amendment | None) -> Amendment:
        """A "yes": apply the change asked back just before, if there is one."""
        if asked is None or asked.proposal is None:
            return self._reject(text, "confirm", "there is no change waiting for a yes")
        if self.leg_index != self._asked_on:
            return self._reject(
                text, "confirm", "the car has moved on to another leg; say it again"
            )
        if asked.kind == "cancel":
            self.history.pop()
        else:
            self.history.append((self.plan, self.leg_index))
        self.plan, self.leg_index = asked.proposal, asked.leg_index
        readback = "Confirmed: " + asked.readback.removesuffix(" Say yes to confirm.")
        return Amendment(
            text, asked.kind, True, self.plan, self.leg_index, readback.rstrip("?") + ".",
            confirmed=True,
        )  # fmt: skip

    def _ask(self, text: str, kind: str, plan: Plan, index: int, what: str, why: str) -> Amendment:
        """Hold a bolder change as a proposal; the readback asks for a yes."""
        readback = f"{what.rstrip('.')}? Say yes to confirm."
        self.pending = Amendment(text, kind, False, self.plan, index, readback, why, plan)
        self._asked_on = self.leg_index
        return self.pending

    # -- helpers -----------------------------------------------------------------------------
    def _apply(
        self,
        text: str,
        kind: str,
        plan: Plan,
        index: int,
        direction: str | None,
        readback: str,
        ask_why: str | None = None,
    ) -> Amendment:
        """Apply ``plan`` if it passes the checks; a bolder one, or one with ``ask_why``, is
        asked back first."""
        problem = check_amendment(self.plan, plan, index, direction, self.parser.config.max_speed)
        if problem is not None:
            return self._reject(text, kind, problem)
        why = bolder(self.plan, plan, self.leg_index) or ask_why
        if why is not None:
            return self._ask(text, kind, plan, index, readback, why)
        self.history.append((self.plan, self.leg_index))
        self.plan, self.leg_index = plan, index
        return Amendment(text, kind, True, plan, index, readback)

    def _reject(self, text: str, kind: str, reason: str) -> Amendment:
        return Amendment(
            text,
            kind,
            False,
            self.plan,
            self.leg_index,
            f"Not changed: '{text.strip()}' - {reason}.",
            reason,
        )
