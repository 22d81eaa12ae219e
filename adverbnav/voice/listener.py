"""The always-on listener: a keyword channel that brakes at once, a Whisper channel for the rest.

A keyword stop that Whisper then hears as something else that changes the plan ("slower"
spotted as "stop"), or as a change with a stop at a landmark in it ("stop at the blue tent",
"take the gravel road and stop at the gate"), releases the brake; a transcript with any other
safety word in it, or one that says nothing usable, keeps the car held.
So is a keyword stop whose speech run Whisper hears as ordinary talk: a run that went on
for ``talk_s`` or longer, of four words or more, none of them a safety word ("whoever left
the gate open ..." spotted as "stop"); a stop said alone is a short run and never released so.
A bolder change (faster, or onto a terrain the plan avoids) is asked back (action ``ask``)
and applied only by a "yes" within ``confirm_s``; when the asked change was itself spotted as
a stop, the car stays held until that "yes" releases it. While the question waits, a short
reading that is neither a yes nor a change is heard again by its sound (``voice.answer``).

    audio chunks --VAD--> speech runs --(pre-roll + first search_s)--> KeywordSpotter --> stop
                                      --(whole run, on its end)----> Whisper worker thread
                                                      --> reread --> PlanEditor --> result
                          (rejected for what it heard: ``redecode``, other readings in turn)

``feed(chunk, t_end)`` takes audio as it arrives (``t_end``: stream time of the chunk's last
sample, in simulated or wall seconds) and returns at once with the keyword hits; it never waits
for Whisper. The worker transcribes each speech run in its own thread and interprets it
against the plan. ``due(t)`` hands over the results whose processing is over by stream time
``t``: in a simulation the stream clock is simulated time, so a result is applied only once
as much simulated time has passed as the transcription took on the wall clock (``due`` waits
for the worker when the simulation runs ahead of it). Every utterance is also a ``VoiceEvent``.
"""

from __future__ import annotations

import queue
import re
import threading
import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from adverbnav.errors import AdverbnavError
from adverbnav.language.speech import SAMPLE_RATE, AsrSettings, shared_transcriber
from adverbnav.voice.amend import PlanEditor
from adverbnav.voice.answer import AnswerSettings, sounds_like_yes
from adverbnav.voice.events import KeywordHit, Utterance, VoiceAction, VoiceEvent, event_dict
from adverbnav.voice.grammar import STOP_PLACE, STOP_WORDS, confirms, words
from adverbnav.voice.keywords import KeywordSettings, KeywordSpotter, pause_hiss
from adverbnav.voice.redecode import RedecodeSettings, redecode, worth_redecoding
from adverbnav.voice.reread import reread
from adverbnav.voice.vad import StreamingVad, VadSettings
from adverbnav.voice.verifier import load_verifier

__all__ = [
    "KeywordHit",
    "Listener",
    "ListenerSettings",
    "Utterance",
    "VoiceAction",
    "VoiceEvent",
    "event_dict",
]

BIAS = ("slower", "faster", "half speed", "a bit", "cancel that", "never mind", "carry on",
        "metres per second", "left road", "right road", "fork", "dirt road", "gravel road")  # fmt: skip
"""Words of spoken amendments in the plan channel's ASR settings: they make its transcriber
its own (``shared_transcriber`` keys on the settings), whose prompt the listener then sets to
``AMEND_PROMPT``."""
AMEND_PROMPT = (
    "Slower, slow down, a bit slower, half speed, go slowly, very slowly, a bit faster, speed "
    "up, two metres per second. Take the gravel road, the dirt road, the sandy road, the asphalt "
    "road, the concrete path, the grass. Get off the grass, stay off the sand, avoid the mud. "
    "Stop at the blue tent. Take the left road at the fork. New plan: follow the road until the "
    "gate. Cancel that, undo that, scratch that, never mind."
)
"""Whisper's initial prompt on the plan channel: the phrases of the amendment grammar, so a
short command is decoded toward them. No resume word and no "yes" is in it: those act
without a further check, and a prompt makes Whisper hear its words in unclear audio."""
_BARE_STOP = re.compile(rf"\b(?:{'|'.join(STOP_WORDS)})\b(?!\s+{STOP_PLACE}\b)")
"""A safety word that is not a stop at a landmark ("... and stop at the gate")."""


@dataclass(frozen=True)
class ListenerSettings:
    """How the listener splits the stream between its two channels."""

    keywords: KeywordSettings = field(default_factory=KeywordSettings)
    vad: VadSettings = field(default_factory=VadSettings)
    asr: AsrSettings = field(default_factory=lambda: AsrSettings(beam_size=1, bias_words=BIAS))
    """Whisper settings of the plan channel: greedy decoding (a change of plan is short), the
    prompt primed with the words of amendments too."""
    prompt: str = AMEND_PROMPT
    """Whisper's initial prompt on the plan channel."""
    preroll_s: float = 0.3
    """Audio before the detected speech start handed to both channels (s)."""
    max_utterance_s: float = 8.0
    """A speech run longer than this is cut and sent to Whisper (s)."""
    whisper: bool = True
    """Run the Whisper channel; off leaves the keyword channel alone (benchmarks)."""
    confirm_s: float = 10.0
    """How long after the end of a question a "yes" may confirm a bolder change (s)."""
    talk_s: float = 1.5
    """A speech run this long (s), four words or more and no safety word heard in it, is
    talk: a keyword stop spotted at its start is released."""
    redecode: RedecodeSettings | None = field(default_factory=RedecodeSettings)
    """Decode a run again when the editor rejects its first reading for what it heard, and
    act on a change enough alternative hypotheses agree on (``voice.redecode``); None: off."""
    answers: AnswerSettings | None = field(default_factory=AnswerSettings)
    """While a question waits, hear a reading that is no yes and names no change again, for
    whether it sounds like a yes (``voice.answer``); None: off."""


@dataclass
class _Job:
    samples: np.ndarray
    start: float
    end: float
    keyword: str | None
    submitted: float = field(default_factory=time.perf_counter)
    result: Utterance | None = None
    done: threading.Event = field(default_factory=threading.Event)


class Listener:
    """Always-on listener over one stream; ``feed`` audio, ``due`` results, ``close`` at the end."""

    def __init__(self, editor: PlanEditor, settings: ListenerSettings | None = None) -> None:
        self.settings = settings or ListenerSettings()
        self.editor = editor
        self.events: list[VoiceEvent] = []
        self._spotter = KeywordSpotter(self.settings.keywords)
        self._verifier = None if self.settings.keywords.max_other is None else load_verifier()
        self._vad = StreamingVad(self.settings.vad)
        keep = int((self.settings.preroll_s + self.settings.max_utterance_s + 1.0) * SAMPLE_RATE)
        self._recent: deque[np.ndarray] = deque()
        self._recent_n = 0
        self._keep = keep
        self._t = 0.0
        self._vad_zero: float | None = None
        """Stream time of the VAD's first sample (it counts samples from there)."""
        self._speech_start: float | None = None
        self._keyword: str | None = None
        self._candidate: str | None = None
        self._jobs: list[_Job] = []
        self._queue: queue.Queue[_Job | None] = queue.Queue()
        self._lock = threading.Lock()
        self._asked_at = 0.0
        self._release_on_yes = False
        self._transcriber = shared_transcriber(self.settings.asr) if self.settings.whisper else None
        if self._transcriber is not None:
            self._transcriber.prompt = self.settings.prompt  # its settings are the listener's
        self._worker = threading.Thread(target=self._work, daemon=True)
        self._worker.start()

    # -- audio thread ------------------------------------------------------------------------
    def feed(self, chunk: np.ndarray, t_end: float) -> list[KeywordHit]:
        """Take one chunk of 16 kHz float32 audio ending at stream time ``t_end`` (s)."""
        began = time.perf_counter()
        chunk = np.asarray(chunk, np.float32).reshape(-1)
        self._remember(chunk)
        self._t = t_end
        offset = t_end - chunk.size / SAMPLE_RATE
        if self._vad_zero is None:
            self._vad_zero = offset
        vad_t0 = self._vad_zero
        hits: list[KeywordHit] = []
        for edge in self._vad.feed(chunk):
            t = edge.t + vad_t0
            if edge.kind == "start":
                self._speech_start, self._keyword = t, None
                self.events.append(VoiceEvent("speech_start", t, "vad"))
                self._candidate = self._spotter.start(self._since(t - self.settings.preroll_s))
            elif self._speech_start is not None:
                if edge.kind == "end":
                    self._confirm(hits, began, ended=True)
                self._candidate = None
                self._end_run(t, submit=edge.kind == "end")
        if self._spotter.active and self._speech_start is not None:
            self._candidate = self._spotter.feed(chunk) or self._candidate
        if self._speech_start is not None:
            self._confirm(hits, began)
        if (
            self._speech_start is not None
            and t_end - self._speech_start > self.settings.max_utterance_s
        ):
            self._end_run(t_end, submit=True)
            self._speech_start = t_end
        return hits

    def _confirm(self, hits: list[KeywordHit], began: float, ended: bool = False) -> None:
        """Brake on a spotted word once it proves to be said alone: a pause, a short run that
        is not a click (``ended``: the VAD has just closed the run as speech)."""
        word, ks = self._candidate, self.settings.keywords
        if word is None or self._speech_start is None:
            return
        pause = ks.pause_for(word)
        silence = self._vad.quiet_s if self._vad.in_speech else pause
        spoken = self._t - silence - self._speech_start
        if spoken > ks.max_command_s:
            self._candidate = None
        elif (
            silence >= pause - 1e-9
            and (ended or self._speech_s() >= self.settings.vad.min_speech_s - 1e-9)
            and not self._hiss_in_pause(pause)
        ):
            self._candidate = None
            if self._verified(word, silence):
                hits.append(self._hit(word, began))

    def _verified(self, word: str, silence: float) -> bool:
        """Whether the verifier takes the spotted word for a safety word; a rejected one is
        logged (action ``none``) and does not brake."""
        ks = self.settings.keywords
        if self._verifier is None or self._speech_start is None:
            return True
        said = self._since(self._speech_start - ks.verify_lead_s, self._t - silence)
        other = self._verifier.other_probability(said)
        if other < ks.max_other:
            return True
        self.events.append(
            VoiceEvent(
                "keyword_rejected", self._t, "keyword", word, VoiceAction.NONE,
                readback=f"verifier: {other:.2f} another word",
            )
        )  # fmt: skip
        return False

    def _hiss_in_pause(self, pause: float) -> bool:
        """True when the last ``pause`` seconds hiss like the start of a next word."""
        limit = self.settings.keywords.max_pause_hiss
        if limit is None or self._speech_start is None:
            return False
        run = self._since(self._speech_start)
        split = max(run.size - int(round(pause * SAMPLE_RATE)), 0)
        return pause_hiss(run[:split], run[split:]) > limit

    def _speech_s(self) -> float:
        """How long the open speech run has had speech by the VAD's own measure (s): a run
        shorter than ``VadSettings.min_speech_s`` is a click the VAD drops, never a word."""
        if self._speech_start is None or not self._vad.in_speech:
            return 0.0
        return self._t - self._vad.silence_s - self._speech_start

    def _hit(self, word: str, began: float) -> KeywordHit:
        hit = KeywordHit(word, self._t, time.perf_counter() - began)
        self._keyword = word
        self.events.append(
            VoiceEvent(
                "keyword", self._t, "keyword", word, VoiceAction.STOP, processing_s=hit.processing_s
            )
        )
        return hit

    def _end_run(self, t: float, submit: bool) -> None:
        start = self._speech_start
        self._speech_start = None
        self._spotter.stop()
        self.events.append(VoiceEvent("speech_end", t, "vad", speech_end=t))
        if submit and start is not None and self._transcriber is not None:
            samples = self._since(start - self.settings.preroll_s, t + 0.1)
            job = _Job(samples, start, t, self._keyword)
            with self._lock:
                self._jobs.append(job)
            self._queue.put(job)

    def _remember(self, chunk: np.ndarray) -> None:
        self._recent.append(chunk)
        self._recent_n += chunk.size
        while self._recent and self._recent_n - self._recent[0].size >= self._keep:
            self._recent_n -= self._recent.popleft().size

    def _since(self, t0: float, t1: float | None = None) -> np.ndarray:
        """The remembered audio from stream time ``t0`` to ``t1`` (or now); only the chunks
        needed are joined."""
        need = int(round((self._t - t0) * SAMPLE_RATE))
        tail, n = [], 0
        for chunk in reversed(self._recent):
            if n >= need:
                break
            tail.append(chunk)
            n += chunk.size
        audio = np.concatenate(tail[::-1]) if tail else np.zeros(0, np.float32)
        first_t = self._t - audio.size / SAMPLE_RATE
        i0 = max(int(round((t0 - first_t) * SAMPLE_RATE)), 0)
        i1 = audio.size if t1 is None else min(int(round((t1 - first_t) * SAMPLE_RATE)), audio.size)
        return audio[i0:i1]

    # -- Whisper channel ---------------------------------------------------------------------
    def _work(self) -> None:
        while True:
            job = self._queue.get()
            if job is None:
                return
            job.result = self.understand(
                job.samples, job.start, job.end, job.keyword, job.submitted
            )
            job.done.set()

    def understand(
        self,
        samples: np.ndarray,
        start: float,
        end: float,
        keyword: str | None = None,
        submitted: float | None = None,
    ) -> Utterance:
        """What the Whisper channel makes of one speech run from ``start`` to ``end`` (stream
        time, s) spotted as ``keyword``: the worker's step, applied to the plan editor.
        ``submitted``: when the run was handed over (``time.perf_counter``), for the
        processing time."""
        job = _Job(samples, start, end, keyword, submitted or time.perf_counter())
        try:
            text = self._transcriber.transcribe(job.samples, "heard while driving").text
        except AdverbnavError:
            text = ""
        said = words(text)
        processing = time.perf_counter() - job.submitted
        if not said:
            return Utterance(job.start, job.end, text, None, "none", processing, job.keyword)
        heard_stop = any(w in STOP_WORDS for w in said.split())
        released = bool(job.keyword) and _BARE_STOP.search(said) is None
        first = None
        with self._lock:
            if job.start - self._asked_at > self.settings.confirm_s:
                self.editor.pending = None
        if self._heard_yes(job.samples, text, said):
            first, text = text, "yes"
        with self._lock:
            amendment = self.editor.amend(reread(text))
        again = self.settings.redecode
        if (
            again is not None
            and worth_redecoding(amendment)
            and time.perf_counter() - job.submitted <= again.start_within_s
        ):
            other = redecode(self._transcriber, job.samples, self.editor, again)
            if other is not None:  # a safety word in either reading counts, as heard
                first, text, said = text, other, words(other)
                heard_stop = heard_stop or any(w in STOP_WORDS for w in said.split())
                released = released and _BARE_STOP.search(said) is None
                with self._lock:
                    amendment = self.editor.amend(reread(text))
        if amendment.kind == "stop":
            action = VoiceAction.STOP
        elif amendment.kind == "resume":
            action = VoiceAction.RESUME
        elif amendment.proposal is not None:
            action = VoiceAction.ASK
            self._asked_at, self._release_on_yes = job.end, released
        elif amendment.applied:
            released = released or (amendment.confirmed and self._release_on_yes)
            action = VoiceAction.RELEASE if released else VoiceAction.AMEND
        elif (
            job.keyword
            and not heard_stop
            and len(said.split()) >= 4
            and job.end - job.start >= self.settings.talk_s
        ):
            action = VoiceAction.RELEASE
        else:
            action = VoiceAction.NONE
        processing = time.perf_counter() - job.submitted
        return Utterance(
            job.start, job.end, text, amendment, action, processing, job.keyword, first
        )

    def _heard_yes(self, samples: np.ndarray, text: str, said: str) -> bool:
        """Whether a reading that is no yes, heard while a question waits and naming nothing
        the editor would act on, is a yes by its sound (``voice.answer``)."""
        answers = self.settings.answers
        with self._lock:
            if answers is None or self.editor.pending is None or confirms(said):
                return False
            acted = self.editor.try_amend(reread(text))
        if acted.applied or acted.proposal is not None:
            return False
        return sounds_like_yes(self._transcriber, samples, said, answers)

    def due(self, t: float, wait: bool = True) -> list[Utterance]:
        """Results whose processing ended by stream time ``t``, in the order spoken.

        With ``wait``, a job whose end of speech plus the wall time spent on it so far has passed
        ``t`` is waited for, so the stream clock never runs ahead of the transcription.
        """
        ready: list[Utterance] = []
        with self._lock:
            jobs = list(self._jobs)
        for job in jobs:
            if not job.done.is_set():
                if not wait or job.end + (time.perf_counter() - job.submitted) >= t:
                    break
                job.done.wait()
            result = job.result
            if result is None or job.end + result.processing_s > t:
                break
            ready.append(result)
            with self._lock:
                self._jobs.remove(job)
            amendment = result.amendment
            self.events.append(
                VoiceEvent(
                    "utterance",
                    job.end + result.processing_s,
                    "whisper",
                    result.text,
                    result.action,
                    amendment.readback if amendment else "",
                    speech_end=job.end,
                    processing_s=result.processing_s,
                )
            )
        return ready

    def flush(self, t: float) -> None:
        """End a speech run still open at the end of the stream (it goes to Whisper)."""
        if self._speech_start is not None:
            self._end_run(t, submit=True)

    def pending(self) -> int:
        with self._lock:
            return len(self._jobs)

    def close(self) -> None:
        """Stop the worker thread (results not yet taken are dropped)."""
        self._queue.put(None)
        self._worker.join(timeout=30.0)
        self._spotter.stop()
