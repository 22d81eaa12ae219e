"""Voice while driving: a keyword channel that brakes at once, a Whisper channel for the rest.

    microphone / --say clips --chunks--> Listener --VAD--> speech runs
        --> KeywordSpotter (pocketsphinx, first part of a run) --> stop (brake now, plan kept)
        --> Whisper (worker thread, whole run) --> reread --> PlanEditor.amend
            --> new plan / resume / none

Modules: ``noise`` (engine, wind and pink noise), ``vad`` (streaming Silero VAD), ``keywords``
(safety-word spotting), ``reread`` (Whisper's near misses back to amendment phrases),
``amend`` (text heard while driving -> plan edits, with the safety check), ``redecode`` (a
first reading the editor cannot use decoded again), ``events`` (hits, utterances and log
lines as values), ``listener`` (the two channels), ``feed`` (clips at simulated times),
``drive`` (the listener inside a run: a stop brakes from the simulator substep it is heard
in), ``options`` (``--say`` / ``--listen`` to a ``VoiceConfig``, shared by ``run``, ``demo``
and ``drive``).
"""
