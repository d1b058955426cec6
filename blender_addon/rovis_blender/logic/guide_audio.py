"""A guide sound for a clip: espeak-ng speaks the text in Romanian, and ffmpeg stretches it to
the animation's length, so that a rendered clip is not silent. It is a guide, not lip sync:
the animation keeps RoVis's own timing. bpy-free."""
import os
import re
import shutil
import subprocess
import wave

TAG = re.compile(r"<[^<>]*>")


def spoken_text(text):
    """The text without RoVis's markup (<vesel>, <pauză 0.5>...), for a speech synthesizer."""
    return " ".join(TAG.sub(" ", text).split())


def wav_seconds(path):
    with wave.open(path, "rb") as f:
        return f.getnframes() / f.getframerate()


def _run(command, stdin=None):
    if shutil.which(command[0]) is None:
        raise RuntimeError(f"{command[0]} is not installed (scripts/bootstrap installs it)")
    done = subprocess.run(command, capture_output=True, text=True, input=stdin if stdin is not None else "")
    if done.returncode != 0:
        raise RuntimeError(f"{command[0]} failed: {done.stderr.strip()[-300:]}")


def speak(text, path, seconds=None, voice="ro"):
    """Writes `text` spoken by espeak-ng to the WAV `path`, stretched to `seconds` if given
    (ffmpeg's atempo keeps the pitch). Returns the sound's length in seconds."""
    words = spoken_text(text)
    if not words:
        raise ValueError("there is no text to speak")
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_+-]*", voice or ""):
        raise ValueError(f"{voice!r} is not an espeak-ng voice name (ro, ro+m3, ro+f2...)")
    # The text goes on stdin and every path is absolute, so that nothing the user typed can read
    # as an option: a line "-f/etc/hostname" was spoken from that file, "-w..." hung a batch.
    path = os.path.abspath(path)
    raw = path + ".espeak.wav"
    _run(["espeak-ng", "-v", voice, "-w", raw, "--stdin"], stdin=words)
    try:
        length = wav_seconds(raw)
        if not seconds or abs(length - seconds) < 0.02:
            shutil.move(raw, path)
            return length
        tempo = length / seconds
        # atempo takes 0.5..100 per stage: chain stages for slower speech.
        stages = []
        while tempo < 0.5:
            stages.append("atempo=0.5")
            tempo /= 0.5
        stages.append(f"atempo={tempo:.6f}")
        _run(["ffmpeg", "-y", "-loglevel", "error", "-i", raw, "-filter:a", ",".join(stages), path])
        return wav_seconds(path)
    finally:
        if os.path.exists(raw):
            os.remove(raw)
